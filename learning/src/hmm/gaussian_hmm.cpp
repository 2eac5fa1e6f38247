#include "mimetic/learning/hmm/gaussian_hmm.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "chain.hpp"
#include "full_covariance.hpp"

namespace mimetic::hmm {
namespace {

using Index = Eigen::Index;
using BoolMatrix = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>;
using BoolVector = Eigen::Matrix<bool, Eigen::Dynamic, 1>;

const double kLog2Pi = std::log(2.0 * std::numbers::pi);

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("hmm: " + what);
}

void checkSequence(const GaussianHmm& model, const Sequence& seq) {
  require(seq.dims() == model.dims(), "sequence has " + std::to_string(seq.dims()) +
                                          " dimensions, the model " + std::to_string(model.dims()));
  require(seq.mask.empty() || seq.mask.size() == static_cast<std::size_t>(seq.values.size()),
          "sequence mask has " + std::to_string(seq.mask.size()) + " elements, expected " +
              std::to_string(seq.values.size()) + " (d x T) or none");
}

/// Centred observed values, (x - centre) with missing elements set to 0 (x0), and the 0/1
/// weights (w), both d x T. Missing elements (maybe NaN) are never read.
void centredMaskedValues(const Sequence& seq, const Eigen::VectorXd& centre, Eigen::MatrixXd& x0,
                         Eigen::MatrixXd& w) {
  if (seq.mask.empty()) {
    x0 = seq.values.colwise() - centre;
    w.setOnes(seq.values.rows(), seq.values.cols());
    return;
  }
  const Eigen::Map<const Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>> m(
      seq.mask.data(), seq.values.rows(), seq.values.cols());
  w = (m.array() != 0).cast<double>().matrix();
  x0 = (m.array() != 0).select(seq.values.colwise() - centre, 0.0);
}

/// d x T work matrices reused by every call on this thread. A 67-D, 200-frame temporary is
/// about 100 KB: allocated per call, the allocator handed it back to the kernel and faulted it in
/// again each time (measured: half the time of a forward pass).
struct Scratch {
  Eigen::MatrixXd x0, w, x2;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

const char* topologyName(Topology t) noexcept {
  switch (t) {
    case Topology::LeftToRight:
      return "left_to_right";
    case Topology::Periodic:
      return "periodic";
    case Topology::Ergodic:
      return "ergodic";
  }
  return "?";
}

const char* covarianceName(Covariance c) noexcept {
  return c == Covariance::Full ? "full" : "diagonal";
}

BoolMatrix allowedTransitions(Topology t, int states) {
  require(states >= 1, "a model needs at least one state");
  const Index n = states;
  BoolMatrix m = BoolMatrix::Constant(n, n, false);
  switch (t) {
    case Topology::Ergodic:
      m.setConstant(true);
      break;
    case Topology::LeftToRight:
      for (Index i = 0; i < n; ++i) {
        m(i, i) = true;
        if (i + 1 < n) m(i, i + 1) = true;
      }
      break;
    case Topology::Periodic:  // (Fig. 5) a cyclic left-to-right chain
      for (Index i = 0; i < n; ++i) {
        m(i, i) = true;
        m(i, (i + 1) % n) = true;
      }
      break;
  }
  return m;
}

BoolVector allowedStarts(Topology t, int states) {
  require(states >= 1, "a model needs at least one state");
  BoolVector s = BoolVector::Constant(states, t != Topology::LeftToRight);
  s(0) = true;
  return s;
}

void validate(const GaussianHmm& model) {
  const Index n = model.pi.size();
  require(n >= 1, "the model has no states");
  require(model.A.rows() == n && model.A.cols() == n, "A must be N x N");
  require(model.means.cols() == n && model.variances.cols() == n &&
              model.variances.rows() == model.means.rows(),
          "means and variances must both be d x N");
  require(model.means.rows() >= 1, "the model has no dimensions");
  const BoolMatrix allowed = allowedTransitions(model.topology, static_cast<int>(n));
  const BoolVector starts = allowedStarts(model.topology, static_cast<int>(n));
  for (Index i = 0; i < n; ++i) {
    const double p = model.pi(i);
    require(std::isfinite(p) && p >= 0.0, "pi(" + std::to_string(i) + ") is not a probability");
    require(starts(i) || p == 0.0, "pi(" + std::to_string(i) + ") outside the topology");
    for (Index j = 0; j < n; ++j) {
      const double a = model.A(i, j);
      require(std::isfinite(a) && a >= 0.0,
              "A(" + std::to_string(i) + ", " + std::to_string(j) + ") is not a probability");
      require(allowed(i, j) || a == 0.0, "A(" + std::to_string(i) + ", " + std::to_string(j) +
                                             ") is outside the " + topologyName(model.topology) +
                                             " topology");
    }
    require(std::abs(model.A.row(i).sum() - 1.0) < 1e-9,
            "row " + std::to_string(i) + " of A does not sum to 1");
  }
  require(std::abs(model.pi.sum() - 1.0) < 1e-9, "pi does not sum to 1");
  require(model.means.allFinite(), "a mean is not finite");
  require(model.variances.allFinite() && (model.variances.array() > 0.0).all(),
          "a variance is not > 0");
  if (model.covariance == Covariance::Full) {
    full::validateCovariances(model);
  } else {
    require(model.covariances.empty(), "a diagonal model carries full covariances");
  }
}

Eigen::MatrixXd emissionLogDensities(const GaussianHmm& model, const Sequence& seq) {
  checkSequence(model, seq);
  if (model.covariance == Covariance::Full) return full::emissionLogDensities(model, seq);
  // log b_j(o_t) = -1/2 sum_k w_kt [log(2 pi var_kj) + (x_kt - mu_kj)^2 / var_kj], expanded into
  // three matrix products over the observed elements (w = 1 observed, 0 missing: missing
  // dimensions drop out, i.e. are marginalized). Values and means are centred on the mean of the
  // state means first, which keeps the expansion's cancellation at rounding level.
  const Eigen::VectorXd centre = model.means.rowwise().mean();
  const Eigen::ArrayXXd invVar = model.variances.array().inverse();
  const Eigen::ArrayXXd mu = model.means.array().colwise() - centre.array();
  Scratch& s = scratch();
  centredMaskedValues(seq, centre, s.x0, s.w);
  s.x2 = s.x0.cwiseAbs2();
  const Eigen::MatrixXd constant =
      (mu.square() * invVar + model.variances.array().log() + kLog2Pi).matrix();
  const Eigen::MatrixXd linear = -2.0 * (mu * invVar).matrix();
  Eigen::MatrixXd out(model.states(), seq.frames());
  out.noalias() = constant.transpose() * s.w;
  out.noalias() += invVar.matrix().transpose() * s.x2;
  out.noalias() += linear.transpose() * s.x0;
  out *= -0.5;
  return out;
}

ForwardResult forward(const GaussianHmm& model, const Sequence& seq) {
  return chain::forward(model.pi, model.A, emissionLogDensities(model, seq));
}

double logLikelihood(const GaussianHmm& model, const Sequence& seq) {
  return forward(model, seq).logLikelihood;
}

Posteriors posteriors(const GaussianHmm& model, const Sequence& seq) {
  const Eigen::MatrixXd logB = emissionLogDensities(model, seq);
  return chain::posteriors(model.pi, model.A, logB);
}

ViterbiResult viterbi(const GaussianHmm& model, const Sequence& seq) {
  return chain::viterbi(model.pi, model.A, emissionLogDensities(model, seq));
}

namespace {

void checkTraining(const std::vector<Sequence>& sequences, const TrainOptions& o) {
  require(!sequences.empty(), "training needs at least one sequence");
  require(o.states >= 1, "states must be >= 1");
  require(o.maxIterations >= 0, "maxIterations must be >= 0");
  require(o.tolerance >= 0.0, "tolerance must be >= 0");
  require(o.varianceFloor > 0.0 && std::isfinite(o.varianceFloor), "varianceFloor must be > 0");
  require(o.relativeVarianceFloor >= 0.0, "relativeVarianceFloor must be >= 0");
  require(o.initialTransitionPseudoCount > 0.0, "initialTransitionPseudoCount must be > 0");
  const int d = sequences.front().dims();
  require(d >= 1, "sequences have no dimensions");
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const Sequence& q = sequences[s];
    require(q.dims() == d, "sequence " + std::to_string(s) + " has " + std::to_string(q.dims()) +
                               " dimensions, sequence 0 has " + std::to_string(d));
    require(q.mask.empty() || q.mask.size() == static_cast<std::size_t>(q.values.size()),
            "sequence " + std::to_string(s) + ": mask size is not d x T");
  }
}

/// Sufficient statistics of the emissions, with the data centred per dimension (`centre`) so the
/// variance S2/S0 - mean^2 does not cancel catastrophically on offset features.
struct EmissionStats {
  Eigen::MatrixXd s0, s1, s2;  // d x N: sum w g, sum w g x, sum w g x^2
  void reset(Index d, Index n) {
    s0.setZero(d, n);
    s1.setZero(d, n);
    s2.setZero(d, n);
  }
  void add(const Sequence& seq, const Eigen::VectorXd& centre, const Eigen::MatrixXd& gamma) {
    Scratch& s = scratch();
    centredMaskedValues(seq, centre, s.x0, s.w);  // missing elements are exactly 0
    s.x2 = s.x0.cwiseAbs2();
    s0.noalias() += s.w * gamma.transpose();
    s1.noalias() += s.x0 * gamma.transpose();
    s2.noalias() += s.x2 * gamma.transpose();
  }
};

struct GlobalStats {
  Eigen::VectorXd centre, variance, floor;  // d
};

GlobalStats globalStats(const std::vector<Sequence>& sequences, const TrainOptions& o) {
  const Index d = sequences.front().dims();
  Eigen::VectorXd count = Eigen::VectorXd::Zero(d), sum = Eigen::VectorXd::Zero(d);
  Scratch& s = scratch();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(d);
  for (const Sequence& q : sequences) {
    centredMaskedValues(q, zero, s.x0, s.w);
    count += s.w.rowwise().sum();
    sum += s.x0.rowwise().sum();
  }
  for (Index k = 0; k < d; ++k) {
    require(count(k) > 0.0, "dimension " + std::to_string(k) + " is never observed");
  }
  GlobalStats g;
  g.centre = sum.cwiseQuotient(count);
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(d);
  for (const Sequence& q : sequences) {
    centredMaskedValues(q, g.centre, s.x0, s.w);
    sq += s.x0.cwiseAbs2().rowwise().sum();
  }
  g.variance = sq.cwiseQuotient(count);
  g.floor = (g.variance * o.relativeVarianceFloor).cwiseMax(o.varianceFloor);
  g.variance = g.variance.cwiseMax(g.floor);
  return g;
}

/// M-step for the emissions; a (dimension, state) with no weight keeps `fallbackMean/Var`.
void emissionMStep(const EmissionStats& st, const GlobalStats& g, const Eigen::MatrixXd& oldMeans,
                   const Eigen::MatrixXd& oldVars, Eigen::MatrixXd& means, Eigen::MatrixXd& vars) {
  const Index d = st.s0.rows(), n = st.s0.cols();
  means.resize(d, n);
  vars.resize(d, n);
  for (Index j = 0; j < n; ++j) {
    for (Index k = 0; k < d; ++k) {
      const double w = st.s0(k, j);
      if (w > 1e-300) {
        const double mu = st.s1(k, j) / w;
        means(k, j) = mu + g.centre(k);
        vars(k, j) = std::max(st.s2(k, j) / w - mu * mu, g.floor(k));
      } else {
        means(k, j) = oldMeans(k, j);
        vars(k, j) = std::max(oldVars(k, j), g.floor(k));
      }
    }
  }
}

/// Full covariances from the second moments; `model.variances` (the diagonal M-step) is the
/// fallback for a state without fully observed frames and is then replaced by the diagonals.
void setFullCovariances(const full::SecondMoments& moments, const GlobalStats& g,
                        GaussianHmm& model) {
  model.covariances = full::covarianceMStep(moments, g.floor, model.variances);
  for (std::size_t j = 0; j < model.covariances.size(); ++j) {  // pi may not be set yet
    model.variances.col(static_cast<Index>(j)) = model.covariances[j].diagonal();
  }
}

}  // namespace

GaussianHmm initializeUniform(const std::vector<Sequence>& sequences, const TrainOptions& o) {
  checkTraining(sequences, o);
  const Index n = o.states, d = sequences.front().dims();
  const GlobalStats g = globalStats(sequences, o);
  const BoolMatrix allowed = allowedTransitions(o.topology, o.states);
  const BoolVector starts = allowedStarts(o.topology, o.states);

  EmissionStats st;
  st.reset(d, n);
  full::SecondMoments moments;
  if (o.covariance == Covariance::Full) moments.reset(d, n);
  Eigen::MatrixXd transitions = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd first = Eigen::VectorXd::Zero(n);
  for (const Sequence& q : sequences) {
    const Index t = q.frames();
    if (t == 0) continue;
    Eigen::MatrixXd hard = Eigen::MatrixXd::Zero(n, t);
    Index prev = -1;
    for (Index c = 0; c < t; ++c) {
      const Index state = std::min<Index>(n - 1, c * n / t);
      hard(state, c) = 1.0;
      if (prev >= 0) transitions(prev, state) += 1.0;
      prev = state;
    }
    first(0) += 1.0;
    st.add(q, g.centre, hard);
    if (o.covariance == Covariance::Full) moments.add(q, g.centre, hard);
  }
  GaussianHmm m;
  m.topology = o.topology;
  m.covariance = o.covariance;
  const Eigen::MatrixXd globalMeans = g.centre.replicate(1, n);
  const Eigen::MatrixXd globalVars = g.variance.replicate(1, n);
  emissionMStep(st, g, globalMeans, globalVars, m.means, m.variances);
  if (o.covariance == Covariance::Full) setFullCovariances(moments, g, m);
  // With fewer frames than states a segment step can skip a state; counts only on allowed
  // entries.
  transitions = transitions.cwiseProduct(allowed.cast<double>());
  transitions += o.initialTransitionPseudoCount * allowed.cast<double>();
  m.A = chain::normalizeRows(transitions, allowed, Eigen::MatrixXd::Identity(n, n));
  Eigen::VectorXd pi = first + o.initialTransitionPseudoCount * starts.cast<double>();
  pi = pi.cwiseProduct(starts.cast<double>());
  m.pi = pi / pi.sum();
  return m;
}

GaussianHmm baumWelch(const GaussianHmm& initial, const std::vector<Sequence>& sequences,
                      const TrainOptions& options, TrainReport* report) {
  checkTraining(sequences, options);
  validate(initial);
  require(initial.dims() == sequences.front().dims(),
          "the initial model and the sequences differ in dimensions");
  const Index n = initial.states(), d = initial.dims();
  const GlobalStats g = globalStats(sequences, options);
  const BoolMatrix allowed = allowedTransitions(initial.topology, initial.states());
  const BoolVector starts = allowedStarts(initial.topology, initial.states());

  TrainReport local;
  TrainReport& rep = report != nullptr ? *report : local;
  rep = TrainReport{};
  GaussianHmm model = initial, best;
  EmissionStats st;
  full::SecondMoments moments;
  const bool fullCov = initial.covariance == Covariance::Full;
  for (int iter = 0;; ++iter) {
    // E-step on λ_iter.
    st.reset(d, n);
    if (fullCov) moments.reset(d, n);
    Eigen::MatrixXd xi = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd first = Eigen::VectorXd::Zero(n);
    double total = 0.0;
    for (const Sequence& q : sequences) {
      if (q.frames() == 0) continue;
      const Posteriors p = posteriors(model, q);
      total += p.fwd.logLikelihood;
      xi += p.xiSum;
      first += p.gamma.col(0);
      st.add(q, g.centre, p.gamma);
      if (fullCov) moments.add(q, g.centre, p.gamma);
    }
    // The M-step is the exact (floored) maximizer, so EM gains at every step up to rounding;
    // the best model seen is what is returned.
    bool isBest = false;
    const bool converged = chain::recordIteration(rep, iter, total, options.tolerance, isBest);
    if (isBest) best = model;
    if (converged) break;
    if (iter == options.maxIterations) break;
    // M-step: λ_{iter+1}. Entries outside the topology get no count and stay exactly 0.
    GaussianHmm next;
    next.topology = model.topology;
    next.covariance = model.covariance;
    next.A = chain::normalizeRows(xi, allowed, model.A);
    Eigen::VectorXd pi = first.cwiseProduct(starts.cast<double>());
    next.pi = pi.sum() > 0.0 ? Eigen::VectorXd(pi / pi.sum()) : model.pi;
    emissionMStep(st, g, model.means, model.variances, next.means, next.variances);
    if (fullCov) setFullCovariances(moments, g, next);
    model = std::move(next);
    rep.iterations = iter + 1;
  }
  return best;
}

GaussianHmm train(const std::vector<Sequence>& sequences, const TrainOptions& options,
                  TrainReport* report) {
  return baumWelch(initializeUniform(sequences, options), sequences, options, report);
}

Recognition recognize(const std::vector<GaussianHmm>& models, const Sequence& seq) {
  Recognition r;
  r.logLikelihoods.resize(static_cast<Index>(models.size()));
  for (std::size_t m = 0; m < models.size(); ++m) {
    const double l = logLikelihood(models[m], seq);
    r.logLikelihoods(static_cast<Index>(m)) = l;
    if (r.best < 0 || l > r.logLikelihoods(r.best)) r.best = static_cast<int>(m);
  }
  return r;
}

Sample sample(const GaussianHmm& model, int frames, std::mt19937_64& rng) {
  require(frames >= 0, "frames must be >= 0");
  const Index n = model.states(), d = model.dims();
  Sample s;
  s.sequence.values.resize(d, frames);
  s.states.resize(static_cast<std::size_t>(frames));
  std::normal_distribution<double> normal(0.0, 1.0);
  auto draw = [&](const Eigen::VectorXd& p) {
    std::discrete_distribution<int> dist(p.data(), p.data() + n);
    return dist(rng);
  };
  std::vector<Eigen::MatrixXd> factors;  // full: x = mu + L z with S = L L^T
  for (const Eigen::MatrixXd& cov : model.covariances) {
    factors.emplace_back(Eigen::LLT<Eigen::MatrixXd>(cov).matrixL());
  }
  Eigen::VectorXd z(d);
  int state = 0;
  for (int c = 0; c < frames; ++c) {
    state = c == 0 ? draw(model.pi) : draw(model.A.row(state).transpose());
    s.states[static_cast<std::size_t>(c)] = state;
    for (Index k = 0; k < d; ++k) z(k) = normal(rng);
    if (model.covariance == Covariance::Full) {
      s.sequence.values.col(c) =
          model.means.col(state) + factors[static_cast<std::size_t>(state)] * z;
    } else {
      s.sequence.values.col(c) =
          model.means.col(state) + model.variances.col(state).cwiseSqrt().cwiseProduct(z);
    }
  }
  return s;
}

}  // namespace mimetic::hmm
