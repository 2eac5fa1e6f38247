#include "mimetic/learning/mocap/marker_sequence.hpp"

#include <algorithm>
#include <limits>

namespace mimetic::mocap {

const char* toString(SourceFormat f) noexcept {
  switch (f) {
    case SourceFormat::C3D:
      return "C3D";
    case SourceFormat::TRC:
      return "TRC";
    case SourceFormat::AMC:
      return "ASF/AMC";
    case SourceFormat::Synthetic:
      return "synthetic";
  }
  return "unknown";
}

double MarkerSequence::validFraction() const noexcept {
  if (visible.empty()) return 0.0;
  std::size_t n = 0;
  for (std::uint8_t v : visible) n += v;
  return static_cast<double>(n) / static_cast<double>(visible.size());
}

Eigen::Vector3d MarkerSequence::positionBetween(double frameTime, int marker) const noexcept {
  const int last = frameCount() - 1;
  const double t = std::clamp(frameTime, 0.0, static_cast<double>(last));
  const int f = std::min(static_cast<int>(t), last);
  const double between = t - f;
  if (f == last || between <= 0.0 || !isVisible(f + 1, marker)) return position(f, marker);
  return (1.0 - between) * position(f, marker) + between * position(f + 1, marker);
}

int MarkerSequence::labelIndex(std::string_view label) const noexcept {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == label) return static_cast<int>(i);
  }
  return -1;
}

void MarkerSequence::resize(int frames, int markers) {
  labels.resize(static_cast<std::size_t>(markers));
  const auto n = static_cast<Eigen::Index>(frames) * markers;
  positions.setConstant(3, n, std::numeric_limits<double>::quiet_NaN());
  visible.assign(static_cast<std::size_t>(n), 0);
}

void MarkerSequence::keepFirstFrames(int frames) {
  if (frames < 0 || frames >= frameCount()) return;
  positions.conservativeResize(3, static_cast<Eigen::Index>(frames) * markerCount());
  visible.resize(static_cast<std::size_t>(frames) * labels.size());
}

void MarkerSequence::set(int frame, int marker, const Eigen::Vector3d& p) noexcept {
  const auto i = static_cast<Eigen::Index>(frame) * markerCount() + marker;
  positions.col(i) = p;
  visible[static_cast<std::size_t>(i)] = 1;
}

}  // namespace mimetic::mocap
