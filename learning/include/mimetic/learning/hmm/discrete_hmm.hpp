#pragma once
// Discrete multi-stream HMMs: the interaction primitives of the mimesis model (sec. 4.2, 4.4).
// The observation at each step is a tuple of categorical symbols, one per "stream" (robot motion
// label, partner motion label, hand-correspondence type); the streams are conditionally
// independent given the state, so b_j(o_t) = prod_s b_j^s(o_t^s). At recognition time some
// streams may be missing (the robot's own label is not known yet): a missing stream is
// marginalized, i.e. its factor is 1, and a frame with every stream missing contributes only its
// transition.
//   - the same topologies, Markov-chain recursions and result types as gaussian_hmm.hpp (the
//     forward/backward/Viterbi code is shared);
//   - Baum-Welch over several sequences, initialized by uniform segmentation; recognition as the
//     argmax of log P(O|λ) over a model set; sampling.
// None of these functions is real-time safe: they allocate their work matrices per call.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm {

/// A trained discrete model: plain data, immutable once trained (pass it by const reference).
/// Entries of A and pi outside the topology's mask are exactly 0 and stay so through EM.
struct DiscreteHmm {
  Topology topology = Topology::LeftToRight;
  Eigen::VectorXd pi;  ///< N, initial state probabilities
  Eigen::MatrixXd A;   ///< N x N, A(i, j) = P(q_{t+1} = j | q_t = i), rows sum to 1
  /// One matrix per stream s, K_s x N: emissions[s](k, j) = P(o^s = k | q = j); columns sum to 1.
  std::vector<Eigen::MatrixXd> emissions;

  int states() const noexcept { return static_cast<int>(pi.size()); }
  int streams() const noexcept { return static_cast<int>(emissions.size()); }
  /// K_s, the alphabet size of stream `s` (0 <= s < streams(), unchecked).
  int symbols(int s) const noexcept {
    return static_cast<int>(emissions[static_cast<std::size_t>(s)].rows());
  }
};

/// The symbol matrix type of a discrete sequence (streams x T).
using SymbolMatrix = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic>;

/// One observation sequence: symbols(s, t) in [0, K_s) is stream s's symbol at frame t, or
/// kMissing when that stream is not observed there.
struct DiscreteSequence {
  static constexpr int kMissing = -1;
  SymbolMatrix symbols;

  int frames() const noexcept { return static_cast<int>(symbols.cols()); }
  int streams() const noexcept { return static_cast<int>(symbols.rows()); }
};

/// Throws std::invalid_argument naming the problem when the model has no states or no streams,
/// sizes disagree (A not N x N, an emission matrix without N columns or without symbols), a
/// probability is negative or non-finite, pi, a row of A or an emission column does not sum to 1
/// (1e-9), or a transition or start outside the topology is non-zero.
void validate(const DiscreteHmm& model);

/// log b_j(o_t) for every state and frame (N x T): the sum over the observed streams of
/// log P(o^s_t | j), missing streams marginalized (0 for a frame with nothing observed); -inf
/// where a state cannot emit the symbol. Throws std::invalid_argument when the sequence's stream
/// count differs from the model's or a symbol is neither kMissing nor in [0, K_s).
Eigen::MatrixXd emissionLogProbabilities(const DiscreteHmm& model, const DiscreteSequence& seq);

/// Scaled forward pass (Rabiner 1989, eq. 91-92); T = 0 gives log-likelihood 0, an impossible
/// sequence -inf. Throws as emissionLogProbabilities.
ForwardResult forward(const DiscreteHmm& model, const DiscreteSequence& seq);
/// log P(O|λ) (eq. 5). Throws as emissionLogProbabilities.
double logLikelihood(const DiscreteHmm& model, const DiscreteSequence& seq);
/// Forward-backward. Throws as emissionLogProbabilities, and std::domain_error when O is
/// impossible under λ.
Posteriors posteriors(const DiscreteHmm& model, const DiscreteSequence& seq);
/// Most likely state path and log P(O, Q|λ). Throws as emissionLogProbabilities.
ViterbiResult viterbi(const DiscreteHmm& model, const DiscreteSequence& seq);

struct DiscreteTrainOptions {
  int states = 10;
  Topology topology = Topology::LeftToRight;
  int maxIterations = 100;  ///< M-steps at most
  double tolerance = 1e-4;  ///< stop when (L_i - L_{i-1}) < tolerance * |L_{i-1}|
  /// Pseudo-count added to every (symbol, state) count at initialization, so a symbol the
  /// segmentation never shows in a state starts with a non-zero probability (0: pure counts).
  /// Baum-Welch itself is pure maximum likelihood (no pseudo-count), hence monotone.
  double emissionPseudoCount = 0.5;
  /// Pseudo-count added to each allowed transition and start at initialization (> 0).
  double initialTransitionPseudoCount = 0.5;
  /// K_s of each stream (the alphabet sizes); its length is the number of streams.
  std::vector<int> symbolsPerStream;
};

/// Uniform segmentation: frame t of a sequence of length T belongs to state floor(t N / T);
/// emission counts of the observed symbols per state plus `emissionPseudoCount` (a state whose
/// column has no mass at all gets the uniform distribution), transition counts from the
/// segmentation plus the pseudo-count on allowed entries, pi from the first frames plus the
/// pseudo-count on allowed starts. Throws std::invalid_argument on no sequences, bad options
/// (states < 1, empty symbolsPerStream, a K_s < 1, a negative or non-finite pseudo-count,
/// initialTransitionPseudoCount not > 0), or a sequence whose streams or symbols do not match
/// symbolsPerStream.
DiscreteHmm initializeUniform(const std::vector<DiscreteSequence>& sequences,
                              const DiscreteTrainOptions& options);

/// Baum-Welch (EM, forward-backward in log space) from `initial` over all sequences; uses
/// options.maxIterations and options.tolerance only (the model fixes states, topology and
/// alphabets). The topology mask is kept; a state or stream without posterior mass keeps its
/// previous parameters. Never decreases the summed log-likelihood (up to rounding) and returns
/// the best model evaluated. `report` (if given) is filled as for GaussianHmm.
/// Throws std::invalid_argument on an invalid model, no sequences, a mismatched sequence or
/// negative maxIterations/tolerance; std::domain_error if a sequence is impossible under a model.
DiscreteHmm baumWelch(const DiscreteHmm& initial, const std::vector<DiscreteSequence>& sequences,
                      const DiscreteTrainOptions& options, TrainReport* report = nullptr);

/// initializeUniform followed by baumWelch. Throws as both.
DiscreteHmm train(const std::vector<DiscreteSequence>& sequences,
                  const DiscreteTrainOptions& options, TrainReport* report = nullptr);

/// Recognition (sec. 4.4): log P(O|λ_m) for each model and the argmax. Throws as
/// emissionLogProbabilities.
Recognition recognize(const std::vector<DiscreteHmm>& models, const DiscreteSequence& seq);

/// A sampled state path and its (fully observed) symbols.
struct DiscreteSample {
  std::vector<int> states;
  DiscreteSequence sequence;
};
/// Samples `frames` steps. Throws std::invalid_argument when frames < 0.
DiscreteSample sample(const DiscreteHmm& model, int frames, std::mt19937_64& rng);

}  // namespace mimetic::hmm
