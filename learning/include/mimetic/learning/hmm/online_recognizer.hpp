#pragma once
// Online recognition (sec. 4.5, 6.2: "a series of different human motions are recognized
// successively online"): one fixed-memory forward filter per motion primitive, advanced one
// mocap frame at a time, O(N^2 + N d) per model and frame, giving the log-likelihood table of
// the whole model set at every frame without re-running a window.
//
// Score of model m at frame t:
//   - window W > 0: sum of the last W log-scales, log P(o_{t-W+1..t} | o_{1..t-W}, λ_m), the
//     predictive log-likelihood of the window given everything before it (exact, kept in a ring);
//   - window 0: exponential forgetting, s_t = f s_{t-1} + log P(o_t | o_{1..t-1}, λ_m).
// A restart probability ε mixes the initial distribution into every prediction,
// alpha_pred = (1 - ε) A^T alpha + ε pi, so a model can pick up a motion that begins while the
// filter has been tracking something else (the person chains motions without a pause).
// Partial observations as in the batch forward pass: missing dimensions are marginalized and a
// frame with nothing observed only advances the chain.
//
// Configure (constructor) allocates and may throw; reset() and update() are real-time safe:
// noexcept, no allocation, no locks. Diagonal-covariance models only (full covariances would
// need a factorization per observation pattern).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm {

struct OnlineOptions {
  int window = 60;                   ///< frames (0: exponential forgetting instead)
  double forgetting = 0.98;          ///< per-frame factor in (0, 1], used when window == 0
  double restartProbability = 1e-3;  ///< ε in [0, 1)
};

enum class OnlineStatus {
  Ok,
  NothingObserved,  ///< the frame had no observed element: only transitions applied
  NonFinite,        ///< an observed value was NaN/inf: the frame was ignored
};

class OnlineRecognizer {
 public:
  /// Validates and copies the models. Throws std::invalid_argument (naming the model) on no
  /// models, models of different dimensions, a full-covariance model, or bad options.
  OnlineRecognizer(const std::vector<GaussianHmm>& models, const OnlineOptions& options);

  /// Forgets everything: the next frame is frame 1 of every filter. Real-time safe.
  void reset() noexcept;

  /// Advances every filter by one frame. `values` has dims() elements; `mask` (dims() bytes,
  /// non-zero = observed) may be null for "all observed". Real-time safe.
  OnlineStatus update(const double* values, const std::uint8_t* mask) noexcept;

  /// Score per model (see the header comment), valid after the first update.
  const Eigen::VectorXd& scores() const noexcept { return scores_; }
  /// log P(o_t | o_1..o_{t-1}) per model for the last frame.
  const Eigen::VectorXd& lastLogScales() const noexcept { return lastLogScale_; }
  /// Filtered state distribution P(q_t | o_1..o_t) of model m.
  const Eigen::VectorXd& stateDistribution(int m) const noexcept {
    return filters_[static_cast<std::size_t>(m)].alpha;
  }
  /// Index of the highest score (-1 before the first frame).
  int best() const noexcept;
  /// Frames processed since reset.
  long frames() const noexcept { return frames_; }
  int models() const noexcept { return static_cast<int>(filters_.size()); }
  int dims() const noexcept { return dims_; }

 private:
  struct Filter {
    Eigen::MatrixXd means, invVar, logNorm;  // d x N; logNorm = log(2 pi var)
    Eigen::MatrixXd At;                      // N x N, A transposed
    Eigen::VectorXd pi, alpha, predicted, logB;
    Eigen::VectorXd ring;  // window log-scales
  };
  OnlineOptions options_;
  int dims_ = 0;
  std::vector<Filter> filters_;
  Eigen::VectorXd scores_, lastLogScale_;
  Eigen::VectorXd x0_, w_;  // the frame with missing elements zeroed, and its 0/1 mask
  Eigen::MatrixXd term_;    // d x N scratch
  long frames_ = 0;
};

}  // namespace mimetic::hmm
