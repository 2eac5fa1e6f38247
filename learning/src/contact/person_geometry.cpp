#include "person_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace mimetic::contact_detail {

namespace {

const char* wristA(bool right) {
  return right ? "r_wrist_a" : "l_wrist_a";
}
const char* wristB(bool right) {
  return right ? "r_wrist_b" : "l_wrist_b";
}
const char* handMarker(bool right) {
  return right ? "r_hand" : "l_hand";
}

}  // namespace

Eigen::Vector3d personPalm(const mocap::MarkerSequence& seq, const mocap::MarkerSet& set, int frame,
                           bool right) {
  const Eigen::Vector3d wrist = 0.5 * (seq.position(frame, set.index(wristA(right))) +
                                       seq.position(frame, set.index(wristB(right))));
  return wrist + 0.6 * (seq.position(frame, set.index(handMarker(right))) - wrist);
}

Eigen::Vector3d interpolate(const mocap::MarkerSequence& seq, int marker, double t) {
  const double f = std::clamp(t * seq.rateHz, 0.0, static_cast<double>(seq.frameCount() - 1));
  const int f0 = static_cast<int>(std::floor(f));
  const int f1 = std::min(f0 + 1, seq.frameCount() - 1);
  const double u = f - f0;
  return (1.0 - u) * seq.position(f0, marker) + u * seq.position(f1, marker);
}

Eigen::Vector3d palmAt(const mocap::MarkerSequence& seq, const mocap::MarkerSet& set, double t,
                       bool right) {
  const Eigen::Vector3d wrist = 0.5 * (interpolate(seq, set.index(wristA(right)), t) +
                                       interpolate(seq, set.index(wristB(right)), t));
  return wrist + 0.6 * (interpolate(seq, set.index(handMarker(right)), t) - wrist);
}

mocap::MarkerSequence transformed(const mocap::MarkerSequence& seq, const Pose& T) {
  mocap::MarkerSequence out = seq;
  for (Eigen::Index c = 0; c < out.positions.cols(); ++c) {
    out.positions.col(c) = T * Eigen::Vector3d(seq.positions.col(c));
  }
  return out;
}

int highestFrame(const std::vector<Eigen::Vector3d>& path, int from) {
  int best = from;
  for (int f = from; f < static_cast<int>(path.size()); ++f) {
    if (path[static_cast<std::size_t>(f)].z() > path[static_cast<std::size_t>(best)].z()) best = f;
  }
  return best;
}

}  // namespace mimetic::contact_detail
