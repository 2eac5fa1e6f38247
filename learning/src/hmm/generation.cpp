#include "mimetic/learning/hmm/generation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mimetic::hmm {
namespace {

using Index = Eigen::Index;

/// One walk through the chain: the state of each segment and its length in frames.
struct Walk {
  std::vector<int> states;
  Eigen::VectorXd frames;  // > 0, may be fractional (expected durations)
};

/// Knots of a piecewise-linear trajectory: the segment centres (in frames from the start) and the
/// mean emitted there. A periodic model closes the loop: the last mean blends into the first,
/// so the generated period ends where the next one starts.
struct Knots {
  std::vector<double> time;
  std::vector<int> state;
};

Knots knotsOf(const Walk& walk, bool periodic) {
  Knots k;
  double start = 0.0;
  for (std::size_t s = 0; s < walk.states.size(); ++s) {
    const double len = walk.frames(static_cast<Index>(s));
    k.time.push_back(start + 0.5 * len);
    k.state.push_back(walk.states[s]);
    start += len;
  }
  if (periodic && !walk.states.empty()) {
    const double total = start;
    k.time.insert(k.time.begin(), k.time.back() - total);
    k.state.insert(k.state.begin(), k.state.back());
    k.time.push_back(k.time[1] + total);
    k.state.push_back(walk.states.front());
  }
  return k;
}

/// Adds `weight` times the interpolated mean at `frames` output frames spanning the walk to `out`.
void accumulate(const GaussianHmm& model, const Walk& walk, double weight, Eigen::MatrixXd& out) {
  const Knots k = knotsOf(walk, model.topology == Topology::Periodic);
  const double total = walk.frames.sum();
  const Index frames = out.cols();
  std::size_t seg = 0;
  for (Index f = 0; f < frames; ++f) {
    const double t = (static_cast<double>(f) + 0.5) * total / static_cast<double>(frames);
    while (seg + 1 < k.time.size() && k.time[seg + 1] < t) ++seg;
    const std::size_t next = std::min(seg + 1, k.time.size() - 1);
    const double span = k.time[next] - k.time[seg];
    const double u = span > 0.0 ? std::clamp((t - k.time[seg]) / span, 0.0, 1.0) : 0.0;
    out.col(f) +=
        weight * ((1.0 - u) * model.means.col(k.state[seg]) + u * model.means.col(k.state[next]));
  }
}

}  // namespace

std::vector<int> generationChain(const GaussianHmm& model) {
  const int n = model.states();
  std::vector<int> chain;
  if (model.topology != Topology::Ergodic) {
    for (int j = 0; j < n; ++j) chain.push_back(j);
    return chain;
  }
  std::vector<bool> visited(static_cast<std::size_t>(n), false);
  Index current = 0;
  model.pi.maxCoeff(&current);
  for (int step = 0; step < n; ++step) {
    chain.push_back(static_cast<int>(current));
    visited[static_cast<std::size_t>(current)] = true;
    Index best = -1;
    for (Index j = 0; j < n; ++j) {
      if (visited[static_cast<std::size_t>(j)]) continue;
      if (best < 0 || model.A(current, j) > model.A(current, best)) best = j;
    }
    if (best < 0) break;
    current = best;
  }
  return chain;
}

Eigen::VectorXd expectedDurations(const GaussianHmm& model, double maxFrames) {
  const Index n = model.states();
  Eigen::VectorXd d(n);
  double sum = 0.0;
  int counted = 0;
  for (Index j = 0; j < n; ++j) {
    const double stay = model.A(j, j);
    d(j) = stay < 1.0 ? std::min(1.0 / (1.0 - stay), maxFrames) : -1.0;
    if (d(j) > 0.0) {
      sum += d(j);
      ++counted;
    }
  }
  // An absorbing state (the last of a left-to-right chain) has no expected duration of its own;
  // it gets the mean of the others, so a performance ends neither abruptly nor never.
  const double fallback = counted > 0 ? sum / counted : maxFrames;
  for (Index j = 0; j < n; ++j) {
    if (d(j) < 0.0) d(j) = fallback;
  }
  return d;
}

Eigen::MatrixXd generateExpectedDuration(const GaussianHmm& model, int frames) {
  validate(model);
  if (frames < 0) throw std::invalid_argument("hmm: generation frames must be >= 0");
  const Eigen::VectorXd durations = expectedDurations(model);
  Walk walk;
  walk.states = generationChain(model);
  walk.frames.resize(static_cast<Index>(walk.states.size()));
  for (std::size_t s = 0; s < walk.states.size(); ++s) {
    walk.frames(static_cast<Index>(s)) = durations(walk.states[s]);
  }
  const Index out = frames > 0 ? frames : std::max<Index>(1, std::lround(walk.frames.sum()));
  Eigen::MatrixXd trajectory = Eigen::MatrixXd::Zero(model.dims(), out);
  accumulate(model, walk, 1.0, trajectory);
  return trajectory;
}

Eigen::MatrixXd generateMonteCarlo(const GaussianHmm& model, const MonteCarloOptions& options,
                                   std::mt19937_64& rng) {
  validate(model);
  if (options.samples < 1) throw std::invalid_argument("hmm: Monte Carlo needs samples >= 1");
  if (options.frames < 0) throw std::invalid_argument("hmm: generation frames must be >= 0");
  if (options.maxStateFrames < 1) throw std::invalid_argument("hmm: maxStateFrames must be >= 1");
  const std::vector<int> chain = generationChain(model);
  const Eigen::VectorXd expected = expectedDurations(model);
  // Stage 1 (footnote 8): state transitions, i.e. a geometric duration per visited state.
  std::vector<Walk> walks(static_cast<std::size_t>(options.samples));
  double meanLength = 0.0;
  for (Walk& w : walks) {
    w.states = chain;
    w.frames.resize(static_cast<Index>(chain.size()));
    for (std::size_t s = 0; s < chain.size(); ++s) {
      const int j = chain[s];
      // An absorbing state leaves with the rate its expected duration implies.
      const double leave = model.A(j, j) < 1.0 ? 1.0 - model.A(j, j) : 1.0 / expected(j);
      std::geometric_distribution<int> extra(std::clamp(leave, 1e-12, 1.0));
      w.frames(static_cast<Index>(s)) =
          static_cast<double>(std::min(1 + extra(rng), options.maxStateFrames));
    }
    meanLength += w.frames.sum() / options.samples;
  }
  // Stage 2: the output of each state is its mean (the expectation of b_j); every sample is
  // time-normalized to the same length and the samples are averaged.
  const Index out =
      options.frames > 0 ? options.frames : std::max<Index>(1, std::lround(meanLength));
  Eigen::MatrixXd trajectory = Eigen::MatrixXd::Zero(model.dims(), out);
  for (const Walk& w : walks) accumulate(model, w, 1.0 / options.samples, trajectory);
  return trajectory;
}

void normalizeBaseQuaternions(Eigen::MatrixXd& features) {
  if (features.rows() < 7) return;
  for (Index c = 0; c < features.cols(); ++c) {
    const double norm = features.col(c).segment<4>(3).norm();
    if (norm > 0.0) features.col(c).segment<4>(3) /= norm;
  }
}

}  // namespace mimetic::hmm
