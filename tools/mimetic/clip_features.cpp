#include "clip_features.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace mimetic::cli {

namespace {

bool allDigits(const std::string& s) {
  return !s.empty() && s.size() < 10 &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

/// Frames [first, last] of `seq` (both in range).
mocap::MarkerSequence cut(const mocap::MarkerSequence& seq, int first, int last) {
  mocap::MarkerSequence out = seq;
  const int markers = seq.markerCount();
  out.resize(last - first + 1, markers);
  for (int f = first; f <= last; ++f) {
    for (int k = 0; k < markers; ++k) {
      if (seq.isVisible(f, k)) out.set(f - first, k, seq.position(f, k));
    }
  }
  out.firstFrame = seq.firstFrame + first;
  out.declaredFrames = last - first + 1;
  return out;
}

}  // namespace

ClipSpec parseClipSpec(const std::string& clip) {
  ClipSpec spec{clip, 0, -1};
  const std::size_t at = clip.rfind('@');
  if (at == std::string::npos) return spec;
  const std::size_t colon = clip.find(':', at);
  if (colon == std::string::npos) return spec;
  const std::string a = clip.substr(at + 1, colon - at - 1), b = clip.substr(colon + 1);
  if (!allDigits(a) || !allDigits(b)) return spec;
  spec.recording = clip.substr(0, at);
  spec.first = std::stoi(a);
  spec.last = std::stoi(b);
  if (spec.first > spec.last) {
    throw std::invalid_argument(clip + ": frame range " + a + ":" + b + " has FIRST > LAST");
  }
  return spec;
}

mocap::FeatureSequence clipFeatures(const std::string& clip, const mocap::MarkerSet& set,
                                    const mocap::RecordingOptions& options) {
  const ClipSpec spec = parseClipSpec(clip);
  const mocap::MarkerSequence raw = mocap::readRecording(spec.recording, set, options);
  mocap::MarkerSequence seq = mocap::applyMapping(raw, set, mocap::mapLabels(set, raw.labels));
  if (seq.frameCount() == 0) throw std::invalid_argument(clip + ": the recording has no frames");
  if (spec.last >= 0) {
    if (spec.last >= seq.frameCount()) {
      throw std::invalid_argument(
          clip + ": frame range " + std::to_string(spec.first) + ":" + std::to_string(spec.last) +
          " is outside the recording (frames 0:" + std::to_string(seq.frameCount() - 1) + ")");
    }
    seq = cut(seq, spec.first, spec.last);
  }
  mocap::FeatureSequence f = mocap::extractFeatures(seq, set);
  if (f.baseModel.referenceFrame < 0) {
    throw std::invalid_argument(clip + ": no frame shows all base markers of marker set " +
                                set.name + ", so it has no motion features");
  }
  return f;
}

}  // namespace mimetic::cli
