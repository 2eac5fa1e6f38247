#pragma once
// Calibration of the person-to-robot marker map (control/marker_retargeting.hpp) from one frame
// of the person's markers: the offline imitation calibrates on a recording's first usable frame,
// the firmware on the live frame where Imitation or Teaching begins. The robot's side (its
// markers at the home posture, their base frame and head height) is fixed, so it is computed
// once at construction; calibrate() is then real-time safe (no allocation).

#include <Eigen/Core>
#include <vector>

#include "mimetic/control/marker_retargeting.hpp"
#include "mimetic/control/robot_model.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic {

class RetargetingCalibrator {
 public:
  /// The robot at posture `q` with its base at `robotBase`. Throws std::invalid_argument if a
  /// robot marker is not in `set`. Keeps a reference to `set`. Not real-time safe.
  RetargetingCalibrator(const mocap::MarkerSet& set, const RobotModel& robot, const Pose& robotBase,
                        const Eigen::VectorXd& q);

  /// The map for the person's markers `human` (set order, NaN where missing). False when the
  /// frame has neither the pelvis nor the trunk markers for a base frame (`out` unchanged).
  /// `out.offset` must have one entry per robot marker (prepare() sizes it). Real-time safe.
  bool calibrate(const std::vector<Eigen::Vector3d>& human, MarkerRetargeting& out) const noexcept;

  /// Sizes `out` for calibrate(). Not real-time safe.
  void prepare(MarkerRetargeting& out) const;

  /// The set index of each robot marker (robot.markers order).
  const std::vector<int>& setIndex() const noexcept { return setIndex_; }

 private:
  const mocap::MarkerSet& set_;
  std::vector<int> setIndex_;
  std::vector<int> headIndex_;                // set indices of the head markers present in the set
  std::vector<bool> trunk_;                   // robot marker i gets a constant offset
  std::vector<Eigen::Vector3d> robotAtHome_;  // robot marker i at the calibration posture
  Pose robotBase0_;
  double robotHead_ = 0.0;
};

/// The person's base frame from markers in set order: the pelvis spec, else the trunk fallback.
/// False if neither is fully visible. Real-time safe.
bool personBaseFrame(const mocap::MarkerSet& set, const std::vector<Eigen::Vector3d>& p,
                     Pose& out) noexcept;

}  // namespace mimetic
