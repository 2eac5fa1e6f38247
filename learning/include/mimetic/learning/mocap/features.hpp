#pragma once
// The human base frame and the paper's 67-D motion feature (sec. 4.3, sec. 6.2):
//   [0..2]  base position relative to the initial base pose, in the initial base frame [m]
//   [3..6]  base orientation relative to the initial one, unit quaternion (w, x, y, z),
//           sign kept continuous from frame to frame
//   [7..66] the upper-body markers in the current base frame, marker k at 7 + 3k [m]
// with a per-element visibility mask: a missing marker stays missing (never zero-filled); a
// frame whose base cannot be fitted has every element missing.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mimetic/control/horn.hpp"
#include "mimetic/control/se3.hpp"
#include "mimetic/learning/mocap/marker_sequence.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::mocap {

constexpr int kBaseFeatureDims = 7;

/// The rigid model of the base markers: their coordinates in the anatomical base frame.
struct BaseFrameModel {
  std::vector<int> markers;             ///< set indices
  std::vector<Eigen::Vector3d> points;  ///< in the base frame [m]
  bool fallback = false;                ///< built from the trunk markers, not the pelvis
  int referenceFrame = -1;              ///< frame it was built from
};

/// Builds the base-frame model from the first frame where all markers of the spec (pelvis,
/// else the fallback) are visible. `seq` must be in set order (applyMapping). Returns a model
/// with referenceFrame -1 when no frame qualifies.
BaseFrameModel buildBaseFrameModel(const MarkerSequence& seq, const MarkerSet& set);

/// The anatomical frame of `spec` from positions of all set markers (world, metres).
Pose anatomicalFrame(const BaseFrameSpec& spec, const std::vector<Eigen::Vector3d>& positions);

struct FeatureSequence {
  double rateHz = 0.0;
  int dims = 0;                    ///< 7 + 3 * upper-body markers (67 for the paper's set)
  Eigen::MatrixXd values;          ///< dims x frames; missing elements are NaN
  std::vector<std::uint8_t> mask;  ///< dims x frames, column-major like values
  std::vector<Pose> basePose;      ///< world pose of the base at each frame
  std::vector<std::uint8_t> baseValid;
  BaseFrameModel baseModel;
  int frames() const noexcept { return static_cast<int>(values.cols()); }
  bool observed(int dim, int frame) const noexcept {
    return mask[static_cast<std::size_t>(frame) * static_cast<std::size_t>(dims) +
                static_cast<std::size_t>(dim)] != 0;
  }
};

/// The feature offset of upper-body marker `id`'s x coordinate (y, z follow). Throws
/// std::invalid_argument, naming the set and the marker, when it is not an upper-body marker.
int upperBodyFeatureOffset(const MarkerSet& set, const char* id);

/// Extracts the features of a recording in set order (applyMapping).
FeatureSequence extractFeatures(const MarkerSequence& seq, const MarkerSet& set);

/// The same features one live frame at a time, for online recognition (the symbolic layer of
/// the firmware): the base-frame model comes from the first frame where all its markers are
/// visible; the first fitted frame is the initial pose the base motion is measured from
/// (footnote 11), until reanchor() makes the next fitted frame the initial pose again.
/// Construction allocates, and so does the one update() that builds the base-frame model; after
/// that update() and reanchor() are real-time safe.
class OnlineFeatureExtractor {
 public:
  explicit OnlineFeatureExtractor(const MarkerSet& set);
  /// One frame in set order: `positions` and `visible` have markerCount() entries (world [m]).
  /// Writes dims() values (NaN where missing) and mask bytes (1 = observed). Returns false when
  /// the base could not be fitted (the frame's features are all missing).
  bool update(const Eigen::Vector3d* positions, const std::uint8_t* visible, double* values,
              std::uint8_t* mask) noexcept;
  /// Measure the base motion from the next fitted frame on (call when the person is at rest:
  /// the training performances start at rest, each from its own initial pose).
  void reanchor() noexcept { haveInitial_ = false; }
  int dims() const noexcept { return dims_; }
  int markerCount() const noexcept { return static_cast<int>(set_.markers.size()); }
  bool hasBaseModel() const noexcept { return model_.referenceFrame >= 0; }
  /// The base's world pose at the last fitted frame.
  const Pose& base() const noexcept { return base_; }

 private:
  const MarkerSet& set_;
  int dims_ = 0;
  BaseFrameModel model_;
  std::vector<Eigen::Vector3d> measured_;
  std::vector<double> weights_;
  bool haveInitial_ = false;
  Pose initialInverse_, base_;
  Eigen::Vector4d previousQ_{1.0, 0.0, 0.0, 0.0};
  long frames_ = 0;
};

/// The inverse of extractFeatures, for generated motion: a marker recording in set order from a
/// feature trajectory (dims x frames, every element used; 7 + 3 * upper-body markers rows). The
/// base pose of frame t is `initialBase` times the relative pose of features [0..6] (the
/// quaternion renormalized); upper-body markers are placed from their base-frame coordinates and
/// the base markers from `baseModel.points`. Markers of the set that are neither stay invisible.
/// Throws std::invalid_argument on a row count that does not match the set or a base model that
/// does not belong to it.
MarkerSequence markersFromFeatures(const Eigen::MatrixXd& features, const MarkerSet& set,
                                   const BaseFrameModel& baseModel, const Pose& initialBase,
                                   double rateHz);

/// Flips q to the hemisphere of `previous` (q and -q are the same rotation).
Eigen::Vector4d continuousQuaternion(const Eigen::Vector4d& q, const Eigen::Vector4d& previous);

}  // namespace mimetic::mocap
