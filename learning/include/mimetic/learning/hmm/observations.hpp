#pragma once
// Motion features (mocap::FeatureSequence, sec. 4.3) as HMM observation sequences, and the
// partial observations used to test recognition with markers missing.

#include <random>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"
#include "mimetic/learning/mocap/features.hpp"

namespace mimetic::hmm {

/// Every `decimation`-th frame of `features` (from frame 0) with its visibility mask.
/// Throws std::invalid_argument if decimation < 1.
Sequence observationsFromFeatures(const mocap::FeatureSequence& features, int decimation = 1);

/// Hides each upper-body marker (its 3 feature elements from mocap::kBaseFeatureDims on)
/// independently in each frame with probability `fraction`; the base elements stay.
Sequence hideMarkers(Sequence seq, double fraction, std::mt19937_64& rng);

}  // namespace mimetic::hmm
