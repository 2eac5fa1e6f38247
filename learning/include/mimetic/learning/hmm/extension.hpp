#pragma once
// Adding output elements to a trained motion primitive (sec. 4.4, step 4): after interaction
// learning, the expected hand distances become extra output dimensions of the robot's motion
// primitive. The trained model is left as it is: each training sequence is aligned to the states
// by Viterbi on the original dimensions, and only the new dimensions' means and variances are
// estimated from the frames aligned to each state.

#include <Eigen/Core>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm {

struct ExtensionOptions {
  double varianceFloor = 1e-6;  ///< absolute floor on the new variances (their units squared)
};

/// Returns `model` with `added[i].dims()` more dimensions appended after the existing ones.
/// `original[i]` and `added[i]` are the same frames of sequence i: the original dimensions (used
/// for the Viterbi alignment) and the new ones (masks allowed in both). pi, A, the old means,
/// variances and (full) covariances are copied bit for bit; a full model gets the new block on the
/// diagonal with zero cross-covariance. A state no observed new element was aligned to takes the
/// mean and variance over all observed new elements. Throws std::invalid_argument on no
/// sequences, mismatched frames or dimensions, or a new dimension never observed.
GaussianHmm addOutputDimensions(const GaussianHmm& model, const std::vector<Sequence>& original,
                                const std::vector<Sequence>& added,
                                const ExtensionOptions& options = {});

}  // namespace mimetic::hmm
