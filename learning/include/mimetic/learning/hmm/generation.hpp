#pragma once
// Motion generation from a motion-primitive HMM (sec. 4.5, footnote 8): the robot performs a
// primitive by following the feature trajectory the model expects.
//   - Monte Carlo: sample state sequences through the model's chain, emit each state's mean for
//     its sampled duration, normalize every sample to the same length and average them;
//   - expected duration: every state of the chain lasts its expected duration 1 / (1 - a_jj)
//     frames; the means are joined by linear interpolation between state centres, a deterministic
//     and smooth trajectory.
// Both walk the chain once from its first state: for left-to-right and periodic models that is
// one performance (one period); an ergodic model is walked along its most likely successors.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm {

/// The order in which generation visits states: 0, 1, ..., N-1 for left-to-right and periodic
/// models; for an ergodic model, from the most likely start, each next state the most likely
/// unvisited successor (ties to the lowest index).
std::vector<int> generationChain(const GaussianHmm& model);

/// Expected duration of each state in frames, 1 / (1 - a_jj) (a_jj = 1 gives `maxFrames`).
Eigen::VectorXd expectedDurations(const GaussianHmm& model, double maxFrames = 1e4);

/// Deterministic generation: d x frames, the chain's means at their expected-duration centres,
/// linearly interpolated. `frames` = 0 uses the rounded total expected duration. Quaternion
/// elements are not renormalized here (see normalizeBaseQuaternions).
Eigen::MatrixXd generateExpectedDuration(const GaussianHmm& model, int frames = 0);

struct MonteCarloOptions {
  int samples = 100;  ///< sampled state sequences averaged
  int frames = 0;     ///< output length; 0 uses the rounded mean sampled length
  /// Cap on one state's sampled duration (frames), so a near-absorbing state cannot stall.
  int maxStateFrames = 10000;
};

/// Monte Carlo generation: d x frames; each sample walks the chain with geometric durations
/// (parameter 1 - a_jj, at least one frame), emits the means, is resampled to `frames` by linear
/// interpolation in normalized time, and the samples are averaged.
Eigen::MatrixXd generateMonteCarlo(const GaussianHmm& model, const MonteCarloOptions& options,
                                   std::mt19937_64& rng);

/// Renormalizes the base-orientation quaternion elements [3..6] of each column of a 67-D feature
/// trajectory (averaging leaves them slightly short of unit length). No-op for fewer dimensions.
void normalizeBaseQuaternions(Eigen::MatrixXd& features);

}  // namespace mimetic::hmm
