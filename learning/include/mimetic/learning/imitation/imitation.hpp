#pragma once
// Offline imitation by direct marker control (sec. 3): a recording drives the marker controller
// at 2 ms, with the damping redesigned every 50 ms as the firmware's slow thread does, and the
// balancer realizes the base with the legs (sec. 3.2). This is what `mimetic imitate` runs, and
// "learning by imitation" (sec. 4.3): only motions the robot can follow become training data.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mimetic/control/marker_controller.hpp"
#include "mimetic/control/marker_retargeting.hpp"
#include "mimetic/control/robot_model.hpp"
#include "mimetic/learning/mocap/marker_sequence.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic {

struct ImitationOptions {
  double dt = 0.002;            ///< control period [s]
  int dampingPeriodTicks = 25;  ///< damping design every 25 ticks = 50 ms (sec. 6)
  double dropout = 0.0;         ///< fraction of marker samples hidden at random (robustness)
  unsigned seed = 1;            ///< for the dropout
  bool balance = true;          ///< run the lower-body balancer
  /// [s] engagement: the targets blend from the robot's own home markers to the person's over
  /// this time (the recording may start in a T-pose, the robot stands with its arms down);
  /// statistics start after it.
  double engageSeconds = 1.0;
  MarkerControllerParams control;
};

/// The state at one mocap frame.
struct ImitationSample {
  double time = 0.0;               ///< [s]
  Eigen::Matrix3Xd target;         ///< r_d,i per robot marker (NaN when not visible)
  Eigen::Matrix3Xd robot;          ///< r_i of the balanced whole robot
  Eigen::VectorXd q;               ///< all coordinates
  Eigen::Vector3d cog, cogTarget;  ///< [m]
  double soleDrift = 0.0;          ///< max distance of a sole from its start [m]
};

struct ImitationResult {
  std::vector<ImitationSample> samples;
  MarkerRetargeting retargeting;
  std::vector<std::string> markerNames;
  std::vector<double> markerRms;    ///< per robot marker, over visible samples [m]
  std::vector<double> jointMargin;  ///< per upper-body joint: closest distance to a limit [rad]
  double worstCogDeviation = 0.0;   ///< horizontal, [m]
  double worstSoleDrift = 0.0;      ///< [m]
  bool finite = true;               ///< no NaN anywhere in the robot state
  int ticks = 0;
  int velocityLimitedTicks = 0;
  int noMarkerTicks = 0;
  int balanceClampedTicks = 0;      ///< base height/rotation beyond the legs' range
  int balanceBaseDroppedTicks = 0;  ///< base motion held at a leg limit, COG still compensated
  int balanceRefusedTicks = 0;      ///< leg limit or singularity: the legs kept their stance
};

/// Calibrates the person-to-robot map at `frame` of `seq` (marker-set order): base frames from
/// the pelvis markers (or the trunk fallback) of the person and of the robot's home posture, and
/// the scale from the trunk height (head markers over the base).
MarkerRetargeting calibrateRetargeting(const mocap::MarkerSequence& seq,
                                       const mocap::MarkerSet& set, const RobotModel& robot,
                                       const Pose& robotBase, const Eigen::VectorXd& q, int frame);

/// Runs the imitation. `seq` must be in marker-set order (mocap::applyMapping); robot markers
/// are matched to set markers by name. Throws std::invalid_argument if a robot marker has no
/// counterpart in the set.
ImitationResult imitate(const RobotModel& robot, const mocap::MarkerSequence& seq,
                        const mocap::MarkerSet& set, const ImitationOptions& options);

}  // namespace mimetic
