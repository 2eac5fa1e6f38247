#pragma once
// "Clip -> feature sequence" for the HMM tools: a recording spec with an optional frame range,
// read, mapped onto the marker set, cut, and turned into the 67-D motion feature (sec. 4.3)
// with its visibility mask as an hmm::Sequence.
#include <string>

#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/recording.hpp"

namespace mimetic::cli {

/// A recording spec readRecording accepts, optionally with "@FIRST:LAST" (0-based, inclusive).
struct ClipSpec {
  std::string recording;
  int first = 0;
  int last = -1;  ///< -1: to the end
};

/// Splits "mocap/x.c3d@1200:1620". A suffix that is not "@digits:digits" stays part of the
/// recording name. Throws std::invalid_argument on FIRST > LAST.
ClipSpec parseClipSpec(const std::string& clip);

/// Reads the clip, maps it onto `set`, keeps the frame range and extracts the features.
/// Throws (naming the clip) when it cannot be read, the range lies outside the recording, or no
/// frame shows the base markers (no base frame, so no features).
mocap::FeatureSequence clipFeatures(const std::string& clip, const mocap::MarkerSet& set,
                                    const mocap::RecordingOptions& options = {});

}  // namespace mimetic::cli
