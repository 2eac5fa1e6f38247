#pragma once
// Continuous HMMs with Gaussian emissions (diagonal or full covariance): the motion primitives of
// the mimesis model (sec. 4.1, 4.3, 4.5; Rabiner 1989).
//   - topology as structure: an allowed-transition mask fixed at initialization; every entry of A
//     outside it is exactly 0 and stays so through EM (EM only rescales allowed entries);
//   - the forward log-likelihood log P(O|λ) (eq. 5) with scaling, backward pass, posteriors;
//   - partial observations (Lee & Nakamura 2005): per-element observation mask, missing
//     dimensions marginalized (diagonal: dropped from the log-density sum; full: the observed
//     sub-vector under the observed sub-covariance); a frame with nothing observed has emission 1
//     and contributes only its transition;
//   - Baum-Welch over several (masked) sequences, initialized by uniform segmentation; Viterbi;
//     recognition as the argmax of log P(O|λ) over a model set.
// None of these functions is real-time safe: they allocate their work matrices per call.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace mimetic::hmm {

/// Which transitions a model may have (the allowed-transition mask).
enum class Topology {
  LeftToRight,  ///< i -> i, i -> i+1; starts in state 0; the last state absorbs
  Periodic,     ///< Fig. 5 as PAPER-NOTES reads it: i -> i, i -> i+1, last -> first; any start
  Ergodic,      ///< every transition, any start
};

const char* topologyName(Topology t) noexcept;

/// Emission covariance of every state.
enum class Covariance {
  Diagonal,  ///< independent dimensions: `variances` only
  Full,      ///< `covariances` (symmetric positive definite); `variances` is their diagonal
};

const char* covarianceName(Covariance c) noexcept;

/// Allowed-transition mask of a topology with `states` states (N x N; (i, j) allows i -> j).
Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> allowedTransitions(Topology t, int states);
/// Allowed initial states (N).
Eigen::Matrix<bool, Eigen::Dynamic, 1> allowedStarts(Topology t, int states);

/// A trained model: plain data, immutable once trained (pass it by const reference).
struct GaussianHmm {
  Topology topology = Topology::LeftToRight;
  Covariance covariance = Covariance::Diagonal;
  Eigen::VectorXd pi;         ///< N, initial state probabilities
  Eigen::MatrixXd A;          ///< N x N, A(i, j) = P(q_{t+1} = j | q_t = i), rows sum to 1
  Eigen::MatrixXd means;      ///< d x N, column j is state j's mean (feature units)
  Eigen::MatrixXd variances;  ///< d x N, diagonal covariances (feature units squared), > 0
  /// Full only: N matrices d x d (feature units squared); their diagonals equal `variances`.
  std::vector<Eigen::MatrixXd> covariances;

  int states() const noexcept { return static_cast<int>(pi.size()); }
  int dims() const noexcept { return static_cast<int>(means.rows()); }
};

/// Throws std::invalid_argument naming the problem when sizes disagree, a probability is
/// negative or non-finite, a row or pi does not sum to 1 (1e-9), a transition or start outside
/// the topology is non-zero, a variance is not > 0, or (full) a covariance is not symmetric
/// positive definite or its diagonal differs from `variances`.
void validate(const GaussianHmm& model);

/// One observation sequence. `values` is d x T; `mask` is d x T column-major (element (k, t) at
/// t * d + k), non-zero where observed; an empty mask means everything is observed. Values at
/// missing elements are never read (they may be NaN).
struct Sequence {
  Eigen::MatrixXd values;
  std::vector<std::uint8_t> mask;

  int frames() const noexcept { return static_cast<int>(values.cols()); }
  int dims() const noexcept { return static_cast<int>(values.rows()); }
  bool observed(int dim, int frame) const noexcept {
    return mask.empty() || mask[static_cast<std::size_t>(frame) * static_cast<std::size_t>(dims()) +
                                static_cast<std::size_t>(dim)] != 0;
  }
};

/// log b_j(o_t) for every state and frame (N x T), missing dimensions marginalized; 0 for a
/// frame with nothing observed. Throws std::invalid_argument on a size mismatch.
Eigen::MatrixXd emissionLogDensities(const GaussianHmm& model, const Sequence& seq);

/// Scaled forward variables: alpha.col(t) = P(q_t = . | o_1..o_t) (sums to 1) and
/// logScale(t) = log P(o_t | o_1..o_{t-1}), so logLikelihood = sum(logScale). Computed in log
/// space, so a state path far behind (alpha below 1e-308, shown as 0) is still carried.
struct ForwardResult {
  Eigen::MatrixXd alpha;       ///< N x T
  Eigen::VectorXd logScale;    ///< T
  double logLikelihood = 0.0;  ///< log P(O|λ) (eq. 5); -inf if O is impossible under λ
};

/// Forward algorithm with scaling (Rabiner 1989, eq. 91-92). T = 0 gives log-likelihood 0.
ForwardResult forward(const GaussianHmm& model, const Sequence& seq);
/// log P(O|λ) (eq. 5).
double logLikelihood(const GaussianHmm& model, const Sequence& seq);

/// Scaled backward variables with the forward pass's scales; gamma = state posteriors.
struct Posteriors {
  ForwardResult fwd;
  /// N x T, scaled: beta_t(i) = P(o_{t+1}..o_T | q_t = i, λ) / P(o_{t+1}..o_T | o_1..o_t, λ).
  /// Computed in log space and exponentiated: +inf where a state the forward pass finds
  /// (nearly) impossible would explain the rest far better; use gamma and xiSum.
  Eigen::MatrixXd beta;
  Eigen::MatrixXd gamma;  ///< N x T, P(q_t = j | O, λ), columns sum to 1
  /// N x N, sum over t of P(q_t = i, q_{t+1} = j | O, λ)
  Eigen::MatrixXd xiSum;
};

/// Forward-backward. Throws std::domain_error when O is impossible under λ (log P = -inf).
Posteriors posteriors(const GaussianHmm& model, const Sequence& seq);

/// Most likely state path (Viterbi, in log space) and its joint log-probability log P(O, Q|λ).
struct ViterbiResult {
  std::vector<int> path;
  double logProbability = 0.0;
};
ViterbiResult viterbi(const GaussianHmm& model, const Sequence& seq);

struct TrainOptions {
  int states = 20;
  Topology topology = Topology::Periodic;
  Covariance covariance = Covariance::Diagonal;
  int maxIterations = 100;  ///< M-steps at most
  double tolerance = 1e-4;  ///< stop when (L_i - L_{i-1}) < tolerance * |L_{i-1}|
  /// Absolute floor on every variance (feature units squared). Full covariances get the floor
  /// added where their diagonal falls below it, which keeps them positive definite.
  double varianceFloor = 1e-6;
  /// Additional floor per dimension: this fraction of the dimension's variance over all
  /// training data (0 disables it).
  double relativeVarianceFloor = 1e-3;
  /// Pseudo-count added to each allowed transition at initialization, so allowed transitions the
  /// uniform segmentation never shows (last -> first, ergodic jumps) start non-zero.
  double initialTransitionPseudoCount = 0.5;
};

struct TrainReport {
  /// log P(O|λ_i) summed over the sequences for each evaluated model λ_0 (the initial one) ...
  /// λ_k (the last one); k = iterations. The returned model is λ_best.
  std::vector<double> logLikelihood;
  int iterations = 0;  ///< M-steps done
  /// Stopped because a step gained less than tolerance * |L| (a loss included), not at the
  /// iteration limit.
  bool converged = false;
  /// Index in logLikelihood of the returned model: the first with the largest log-likelihood.
  /// EM gains at every step, so this is the last one unless a step lost (then the one before).
  int best = 0;
  /// Some step lowered the summed log-likelihood. The M-step is the exact maximizer, so only
  /// rounding can do this (largestDecrease then ~1e-12 of |L|); training stops at it.
  bool decreased = false;
  double largestDecrease = 0.0;  ///< the largest L_{i-1} - L_i seen (0 if none) [nats]

  /// log P(O|λ_best), the returned model's summed log-likelihood (0 if nothing was evaluated).
  double bestLogLikelihood() const noexcept {
    return logLikelihood.empty() ? 0.0 : logLikelihood[static_cast<std::size_t>(best)];
  }
};

/// Uniform segmentation: frame t of a sequence of length T belongs to state floor(t N / T);
/// segmental means and variances over the observed elements (floored), transition counts from the
/// segmentation plus the pseudo-count on allowed entries, pi from the first frames (plus the
/// pseudo-count on allowed starts). A state or dimension without observations takes the
/// dimension's global mean and variance. Throws std::invalid_argument on no sequences, mixed
/// dimensions, bad options or a dimension never observed.
GaussianHmm initializeUniform(const std::vector<Sequence>& sequences, const TrainOptions& options);

/// Baum-Welch (EM, forward-backward in log space) from `initial` over all sequences; the
/// topology mask is kept, the variance floor applied (max(estimate, floor) per dimension, with
/// the floor fixed from the training data: the exact constrained maximizer, so EM stays
/// monotone). Never decreases the summed log-likelihood from one step to the next (up to
/// rounding, reported in `report`), stops at the first step that gains less than the tolerance,
/// and returns the best model evaluated (report->best). Throws std::domain_error if a sequence is
/// impossible under a model.
GaussianHmm baumWelch(const GaussianHmm& initial, const std::vector<Sequence>& sequences,
                      const TrainOptions& options, TrainReport* report = nullptr);

/// initializeUniform followed by baumWelch.
GaussianHmm train(const std::vector<Sequence>& sequences, const TrainOptions& options,
                  TrainReport* report = nullptr);

/// Recognition (sec. 4.1): log P(O|λ_m) for each model and the argmax.
struct Recognition {
  Eigen::VectorXd logLikelihoods;  ///< one per model, in the order given
  int best = -1;                   ///< index of the largest; -1 if there are no models
};
Recognition recognize(const std::vector<GaussianHmm>& models, const Sequence& seq);

/// Samples a state path and observations (fully observed) of length `frames`.
struct Sample {
  std::vector<int> states;
  Sequence sequence;
};
Sample sample(const GaussianHmm& model, int frames, std::mt19937_64& rng);

}  // namespace mimetic::hmm
