#pragma once
// A recording of labelled 3-D markers, as every reader returns it and every consumer (marker
// mapping, features, the UDP replayer, the imitation tool) takes it. Positions are normalized
// to metres in a Z-up lab frame; what the file held (units, up axis) is recorded alongside.
// Not used on the real-time path (it allocates); the stream receiver has its own fixed frame.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mimetic::mocap {

enum class SourceFormat { C3D, TRC, AMC, Synthetic };
const char* toString(SourceFormat f) noexcept;

/// What the reader did to bring the file into metres, Z-up.
struct Normalization {
  std::string originalUnits = "m";  ///< as the file declares it: "mm", "m", "in", ...
  double toMetres = 1.0;            ///< factor applied to the file's coordinates
  char originalUp = 'Z';            ///< the file's vertical axis: 'Z' or 'Y'
  /// Rotation applied after scaling: x_zup = axes * x_file. For Y-up files it is the cyclic
  /// permutation (x, y, z) -> (z, x, y) (the CMU AMC/C3D relation).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

struct MarkerSequence {
  std::string sourceFile;
  SourceFormat format = SourceFormat::C3D;
  double rateHz = 0.0;              ///< frames per second
  std::vector<std::string> labels;  ///< as in the file (subject prefixes kept), one per marker
  Normalization normalization;

  /// positions.col(frame * markerCount() + marker), metres, Z-up lab frame.
  Eigen::Matrix3Xd positions;
  /// visible[frame * markerCount() + marker]: 1 if the sample is valid (not occluded).
  /// Invisible samples hold NaN in `positions`, never a made-up value.
  std::vector<std::uint8_t> visible;

  int firstFrame = 1;      ///< the file's number of its first frame (C3D header word 4)
  int declaredFrames = 0;  ///< frames the header announces
  bool truncated = false;  ///< the file held fewer frames than declared (see note)
  std::string note;        ///< what the reader reports about the file (e.g. truncation)

  int markerCount() const noexcept { return static_cast<int>(labels.size()); }
  int frameCount() const noexcept {
    return labels.empty() ? 0 : static_cast<int>(visible.size() / labels.size());
  }
  double durationSeconds() const noexcept { return rateHz > 0.0 ? frameCount() / rateHz : 0.0; }
  Eigen::Vector3d position(int frame, int marker) const noexcept {
    return positions.col(static_cast<Eigen::Index>(frame) * markerCount() + marker);
  }
  bool isVisible(int frame, int marker) const noexcept {
    return visible[static_cast<std::size_t>(frame) * labels.size() +
                   static_cast<std::size_t>(marker)] != 0;
  }
  /// The marker at fractional frame `frameTime` (seconds times rateHz), linear between the two
  /// frames around it: a body moves between samples. Clamped to the first and last frames;
  /// where the later sample is hidden, the earlier frame's value (NaN if that one is hidden).
  /// Needs at least one frame.
  Eigen::Vector3d positionBetween(double frameTime, int marker) const noexcept;
  /// Fraction of (frame, marker) samples that are visible.
  double validFraction() const noexcept;
  /// Index of a label, exact match; -1 if absent.
  int labelIndex(std::string_view label) const noexcept;

  /// Keeps only the first `frames` frames (no-op if it holds fewer).
  void keepFirstFrames(int frames);
  /// Allocates frames x markers, all invisible (NaN).
  void resize(int frames, int markers);
  /// Sets one sample visible at `p` (metres, Z-up).
  void set(int frame, int marker, const Eigen::Vector3d& p) noexcept;
};

}  // namespace mimetic::mocap
