#include "mimetic/learning/hmm/discrete_hmm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "chain.hpp"

namespace mimetic::hmm {
namespace {

using Index = Eigen::Index;
using BoolMatrix = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>;
using BoolVector = Eigen::Matrix<bool, Eigen::Dynamic, 1>;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("discrete hmm: " + what);
}

bool isProbability(double p) {
  return std::isfinite(p) && p >= 0.0;
}

/// Checks a sequence's shape and symbols against alphabet sizes `k` (one per stream).
void checkSymbols(const DiscreteSequence& seq, const std::vector<int>& k, const std::string& name) {
  require(seq.streams() == static_cast<int>(k.size()),
          name + " has " + std::to_string(seq.streams()) + " streams, expected " +
              std::to_string(k.size()));
  for (Index t = 0; t < seq.symbols.cols(); ++t) {
    for (Index s = 0; s < seq.symbols.rows(); ++s) {
      const int v = seq.symbols(s, t);
      require(v == DiscreteSequence::kMissing || (v >= 0 && v < k[static_cast<std::size_t>(s)]),
              name + ": symbol " + std::to_string(v) + " of stream " + std::to_string(s) +
                  " at frame " + std::to_string(t) + " is outside [0, " +
                  std::to_string(k[static_cast<std::size_t>(s)]) + ") and not missing (-1)");
    }
  }
}

std::vector<int> alphabetSizes(const DiscreteHmm& model) {
  std::vector<int> k;
  k.reserve(model.emissions.size());
  for (const Eigen::MatrixXd& e : model.emissions) k.push_back(static_cast<int>(e.rows()));
  return k;
}

/// Normalizes each column of `counts`; a column with no mass keeps `fallback`'s column.
Eigen::MatrixXd normalizeColumns(const Eigen::MatrixXd& counts, const Eigen::MatrixXd& fallback) {
  Eigen::MatrixXd b = counts;
  for (Index j = 0; j < counts.cols(); ++j) {
    const double s = counts.col(j).sum();
    if (s > 0.0) {
      b.col(j) /= s;
    } else {
      b.col(j) = fallback.col(j);
    }
  }
  return b;
}

/// Adds each frame's state weights (gamma, N x T) to the row of the observed symbol, per stream.
void addEmissionCounts(const DiscreteSequence& seq, const Eigen::MatrixXd& gamma,
                       std::vector<Eigen::MatrixXd>& counts) {
  for (Index t = 0; t < seq.symbols.cols(); ++t) {
    for (Index s = 0; s < seq.symbols.rows(); ++s) {
      const int v = seq.symbols(s, t);
      if (v != DiscreteSequence::kMissing) {
        counts[static_cast<std::size_t>(s)].row(v) += gamma.col(t).transpose();
      }
    }
  }
}

}  // namespace

void validate(const DiscreteHmm& model) {
  const Index n = model.pi.size();
  require(n >= 1, "the model has no states");
  require(model.A.rows() == n && model.A.cols() == n, "A must be N x N");
  require(!model.emissions.empty(), "the model has no emission streams");
  const BoolMatrix allowed = allowedTransitions(model.topology, static_cast<int>(n));
  const BoolVector starts = allowedStarts(model.topology, static_cast<int>(n));
  for (Index i = 0; i < n; ++i) {
    const std::string si = std::to_string(i);
    require(isProbability(model.pi(i)), "pi(" + si + ") is not a probability");
    require(
        starts(i) || model.pi(i) == 0.0,
        "pi(" + si + ") is outside the " + std::string(topologyName(model.topology)) + " topology");
    for (Index j = 0; j < n; ++j) {
      const std::string ij = "A(" + si + ", " + std::to_string(j) + ")";
      require(isProbability(model.A(i, j)), ij + " is not a probability");
      require(allowed(i, j) || model.A(i, j) == 0.0,
              ij + " is outside the " + std::string(topologyName(model.topology)) + " topology");
    }
    require(std::abs(model.A.row(i).sum() - 1.0) < 1e-9, "row " + si + " of A does not sum to 1");
  }
  require(std::abs(model.pi.sum() - 1.0) < 1e-9, "pi does not sum to 1");
  for (std::size_t s = 0; s < model.emissions.size(); ++s) {
    const Eigen::MatrixXd& e = model.emissions[s];
    const std::string ss = "emission matrix of stream " + std::to_string(s);
    require(e.rows() >= 1, ss + " has no symbols");
    require(e.cols() == n, ss + " has " + std::to_string(e.cols()) +
                               " columns, expected N = " + std::to_string(n));
    require(e.unaryExpr([](double p) { return isProbability(p) ? 0.0 : 1.0; }).sum() == 0.0,
            ss + " holds an entry that is not a probability");
    for (Index j = 0; j < n; ++j) {
      require(std::abs(e.col(j).sum() - 1.0) < 1e-9,
              ss + ": column " + std::to_string(j) + " does not sum to 1");
    }
  }
}

Eigen::MatrixXd emissionLogProbabilities(const DiscreteHmm& model, const DiscreteSequence& seq) {
  checkSymbols(seq, alphabetSizes(model), "sequence");
  std::vector<Eigen::MatrixXd> logE;
  logE.reserve(model.emissions.size());
  for (const Eigen::MatrixXd& e : model.emissions) logE.push_back(chain::logOrMinusInf(e));
  // Streams are independent given the state: log-factors add; a missing stream adds log 1 = 0.
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(model.states(), seq.frames());
  for (Index t = 0; t < seq.symbols.cols(); ++t) {
    for (Index s = 0; s < seq.symbols.rows(); ++s) {
      const int v = seq.symbols(s, t);
      if (v != DiscreteSequence::kMissing) {
        out.col(t) += logE[static_cast<std::size_t>(s)].row(v).transpose();
      }
    }
  }
  return out;
}

ForwardResult forward(const DiscreteHmm& model, const DiscreteSequence& seq) {
  return chain::forward(model.pi, model.A, emissionLogProbabilities(model, seq));
}

double logLikelihood(const DiscreteHmm& model, const DiscreteSequence& seq) {
  return forward(model, seq).logLikelihood;
}

Posteriors posteriors(const DiscreteHmm& model, const DiscreteSequence& seq) {
  const Eigen::MatrixXd logB = emissionLogProbabilities(model, seq);
  return chain::posteriors(model.pi, model.A, logB);
}

ViterbiResult viterbi(const DiscreteHmm& model, const DiscreteSequence& seq) {
  return chain::viterbi(model.pi, model.A, emissionLogProbabilities(model, seq));
}

DiscreteHmm initializeUniform(const std::vector<DiscreteSequence>& sequences,
                              const DiscreteTrainOptions& o) {
  require(!sequences.empty(), "training needs at least one sequence");
  require(o.states >= 1, "states must be >= 1");
  require(!o.symbolsPerStream.empty(), "symbolsPerStream is empty (no streams)");
  for (std::size_t s = 0; s < o.symbolsPerStream.size(); ++s) {
    require(o.symbolsPerStream[s] >= 1, "symbolsPerStream[" + std::to_string(s) + "] must be >= 1");
  }
  require(std::isfinite(o.emissionPseudoCount) && o.emissionPseudoCount >= 0.0,
          "emissionPseudoCount must be finite and >= 0");
  require(std::isfinite(o.initialTransitionPseudoCount) && o.initialTransitionPseudoCount > 0.0,
          "initialTransitionPseudoCount must be finite and > 0");
  for (std::size_t q = 0; q < sequences.size(); ++q) {
    checkSymbols(sequences[q], o.symbolsPerStream, "sequence " + std::to_string(q));
  }
  const Index n = o.states;
  const BoolMatrix allowed = allowedTransitions(o.topology, o.states);
  const BoolVector starts = allowedStarts(o.topology, o.states);

  std::vector<Eigen::MatrixXd> counts;
  for (const int k : o.symbolsPerStream) counts.emplace_back(Eigen::MatrixXd::Zero(k, n));
  Eigen::MatrixXd transitions = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd first = Eigen::VectorXd::Zero(n);
  for (const DiscreteSequence& q : sequences) {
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
    addEmissionCounts(q, hard, counts);
  }
  DiscreteHmm m;
  m.topology = o.topology;
  for (Eigen::MatrixXd& c : counts) {
    c.array() += o.emissionPseudoCount;
    const Eigen::MatrixXd uniform =
        Eigen::MatrixXd::Constant(c.rows(), c.cols(), 1.0 / static_cast<double>(c.rows()));
    m.emissions.push_back(normalizeColumns(c, uniform));
  }
  // With fewer frames than states a segment step can skip a state: counts only on allowed
  // entries.
  const Eigen::MatrixXd mask = allowed.cast<double>();
  transitions = transitions.cwiseProduct(mask) + o.initialTransitionPseudoCount * mask;
  m.A = chain::normalizeRows(transitions, allowed, Eigen::MatrixXd::Identity(n, n));
  const Eigen::VectorXd startMask = starts.cast<double>();
  const Eigen::VectorXd pi =
      (first + o.initialTransitionPseudoCount * startMask).cwiseProduct(startMask);
  m.pi = pi / pi.sum();
  return m;
}

DiscreteHmm baumWelch(const DiscreteHmm& initial, const std::vector<DiscreteSequence>& sequences,
                      const DiscreteTrainOptions& options, TrainReport* report) {
  validate(initial);
  require(!sequences.empty(), "training needs at least one sequence");
  require(options.maxIterations >= 0, "maxIterations must be >= 0");
  require(std::isfinite(options.tolerance) && options.tolerance >= 0.0,
          "tolerance must be finite and >= 0");
  const std::vector<int> k = alphabetSizes(initial);
  for (std::size_t q = 0; q < sequences.size(); ++q) {
    checkSymbols(sequences[q], k, "sequence " + std::to_string(q));
  }
  const Index n = initial.states();
  const BoolMatrix allowed = allowedTransitions(initial.topology, initial.states());
  const BoolVector starts = allowedStarts(initial.topology, initial.states());

  TrainReport local;
  TrainReport& rep = report != nullptr ? *report : local;
  rep = TrainReport{};
  DiscreteHmm model = initial, best;
  std::vector<Eigen::MatrixXd> counts(k.size());
  for (int iter = 0;; ++iter) {
    // E-step on λ_iter.
    for (std::size_t s = 0; s < k.size(); ++s) counts[s].setZero(k[s], n);
    Eigen::MatrixXd xi = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd first = Eigen::VectorXd::Zero(n);
    double total = 0.0;
    for (const DiscreteSequence& q : sequences) {
      if (q.frames() == 0) continue;
      const Posteriors p = posteriors(model, q);
      total += p.fwd.logLikelihood;
      xi += p.xiSum;
      first += p.gamma.col(0);
      addEmissionCounts(q, p.gamma, counts);
    }
    // The M-step is the exact (floored) maximizer, so EM gains at every step up to rounding;
    // the best model seen is what is returned.
    bool isBest = false;
    const bool converged = chain::recordIteration(rep, iter, total, options.tolerance, isBest);
    if (isBest) best = model;
    if (converged) break;
    if (iter == options.maxIterations) break;
    // M-step: λ_{iter+1}. Entries outside the topology get no count and stay exactly 0.
    DiscreteHmm next;
    next.topology = model.topology;
    next.A = chain::normalizeRows(xi, allowed, model.A);
    const Eigen::VectorXd pi = first.cwiseProduct(starts.cast<double>());
    next.pi = pi.sum() > 0.0 ? Eigen::VectorXd(pi / pi.sum()) : model.pi;
    for (std::size_t s = 0; s < k.size(); ++s) {
      next.emissions.push_back(normalizeColumns(counts[s], model.emissions[s]));
    }
    model = std::move(next);
    rep.iterations = iter + 1;
  }
  return best;
}

DiscreteHmm train(const std::vector<DiscreteSequence>& sequences,
                  const DiscreteTrainOptions& options, TrainReport* report) {
  return baumWelch(initializeUniform(sequences, options), sequences, options, report);
}

Recognition recognize(const std::vector<DiscreteHmm>& models, const DiscreteSequence& seq) {
  Recognition r;
  r.logLikelihoods.resize(static_cast<Index>(models.size()));
  for (std::size_t m = 0; m < models.size(); ++m) {
    const double l = logLikelihood(models[m], seq);
    r.logLikelihoods(static_cast<Index>(m)) = l;
    if (r.best < 0 || l > r.logLikelihoods(r.best)) r.best = static_cast<int>(m);
  }
  return r;
}

DiscreteSample sample(const DiscreteHmm& model, int frames, std::mt19937_64& rng) {
  require(frames >= 0, "frames must be >= 0");
  DiscreteSample out;
  out.sequence.symbols.resize(model.streams(), frames);
  out.states.resize(static_cast<std::size_t>(frames));
  auto draw = [&rng](const auto& p) {
    std::discrete_distribution<int> dist(p.begin(), p.end());
    return dist(rng);
  };
  int state = 0;
  for (int c = 0; c < frames; ++c) {
    state = c == 0 ? draw(model.pi) : draw(model.A.row(state));
    out.states[static_cast<std::size_t>(c)] = state;
    for (int s = 0; s < model.streams(); ++s) {
      out.sequence.symbols(s, c) = draw(model.emissions[static_cast<std::size_t>(s)].col(state));
    }
  }
  return out;
}

}  // namespace mimetic::hmm
