#pragma once
// Lower-body balancing (sec. 3.2, after Ott et al. 2008): the legs keep both feet fixed on the
// ground, realize the base orientation and height that marker control asks for, and move the
// base horizontally so that the centre of gravity stays over its target in the support
// polygon, compensating what the upper body does. Velocity-level inverse kinematics:
//   - each sole is fixed: J_foot,leg qdot_leg + J_foot,base V_b = 0, so every leg's joint rates
//     follow from the base twist V_b = (v, w) (world frame): one leg solved directly, the other
//     from the closed kinematic loop through the ground;
//   - then COG velocity c_dot = A V_b + J_c,upper qdot_upper, with A = J_c,base - sum over legs
//     of J_c,leg J_foot,leg^-1 J_foot,base; w and v_z come from the desired base orientation
//     and height, and the horizontal v_xy is the 2x2 solve that drives c_xy to its target;
//   - a Newton step per leg on the sole pose removes integration drift (soles fixed to 1e-9).
// No stepping. Real-time safe after construction: fixed-size 6x6 algebra, no allocation.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/marker_controller.hpp"
#include "mimetic/control/robot_model.hpp"
#include "mimetic/control/se3.hpp"

namespace mimetic {

struct BalancerParams {
  double cogGain = 20.0;          ///< [1/s] COG error -> horizontal COG velocity
  double orientationGain = 20.0;  ///< [1/s] base orientation error -> angular velocity
  double heightGain = 20.0;       ///< [1/s] base height error -> vertical velocity
  double maxHeightDrop = 0.35;    ///< [m] lowest base height below the stance height
  double maxHeightRise = 0.0;     ///< [m] highest above it (straight knees are singular)
  /// [rad] largest base rotation from the stance the legs are asked for, per axis of the
  /// stance frame (roll x, pitch y, yaw z): beyond, feet cannot stay flat without stepping.
  Eigen::Vector3d maxBaseRotation = Eigen::Vector3d(0.15, 0.35, 0.4);
  Eigen::Vector2d cogOffset = Eigen::Vector2d::Zero();  ///< [m] target from the soles' midpoint
  /// [m/s] bound on the base's linear speed. At 0.5 m/s JVRC-1's COG fell 9.6 mm behind its
  /// target on one of the CMU punches; at 1.0 m/s it stays within 0.6 mm.
  double maxBaseSpeed = 1.0;
  double maxBaseAngularSpeed = 2.0;  ///< [rad/s] bound on its angular speed
  /// [rad] the base motion the upper body asks for stops this far from a leg joint's limit;
  /// the rest of the range is kept for moving the COG.
  double legLimitMargin = 0.1;
};

enum class BalanceStatus : std::uint8_t {
  Ok,
  RequestClamped,  ///< the desired base height or rotation was outside the legs' range
  LegSingular,     ///< a leg Jacobian was (nearly) singular; the tick kept the last legs
  /// the requested base rotation/height would leave a leg joint's range: only the COG was
  /// compensated this tick (base orientation and height held)
  BaseMotionDropped,
  LegLimit,  ///< even the COG step would leave a leg joint's range or lift a sole: refused
};
const char* toString(BalanceStatus s) noexcept;

/// What the upper body asks of the legs this tick.
struct BalanceRequest {
  Eigen::Matrix3d baseOrientation = Eigen::Matrix3d::Identity();  ///< desired R_b (world)
  Eigen::Vector3d baseAngularVelocity = Eigen::Vector3d::Zero();  ///< desired w (world) [rad/s]
  double baseHeight = 0.0;      ///< desired z of the base origin [m]
  double baseHeightRate = 0.0;  ///< its rate [m/s]
};

/// What marker control asks of the legs: the base orientation and height of its floating base
/// `s`, with their rates (s.xi is the base twist in the base frame).
BalanceRequest balanceRequestOf(const MarkerControlState& s) noexcept;

/// The base pose that puts the soles of configuration q on the ground (z = 0) with their
/// midpoint at the world origin, facing +x: the world frame of a standing robot. A robot
/// without both sole links (Leg::soleLink) has its base at the origin.
Pose standingBasePose(const RobotModel& model, const Eigen::VectorXd& q);

class Balancer {
 public:
  /// Configure. Throws std::invalid_argument if the model has no two 6-joint legs.
  Balancer(const RobotModel& model, const BalancerParams& params);

  /// Activate at a whole-body configuration standing on the ground: the sole poses there
  /// become the fixed contacts and the COG target is set over their midpoint.
  void reset(const Eigen::VectorXd& q, const Pose& base) noexcept;

  /// One tick: `q` holds the upper-body joints and their rates `qdot` (from marker control);
  /// the legs in q are overwritten, as is the base. Real-time safe.
  BalanceStatus update(Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                       const BalanceRequest& request, double dt) noexcept;

  const Pose& base() const noexcept { return base_; }
  const Eigen::Vector3d& cogTarget() const noexcept { return cogTarget_; }
  /// COG of the configuration after the last update [m].
  const Eigen::Vector3d& cog() const noexcept { return kin_.com; }
  const Pose& sole(Side s) const noexcept { return soles_[static_cast<std::size_t>(s)]; }
  double standingHeight() const noexcept { return standingHeight_; }
  /// The kinematics of the last update: the legs' links (legFrameLinks_) at the balanced
  /// posture; the upper body's links as they were before the step (the next update moves
  /// them with the base).
  const KinematicsData& kinematics() const noexcept { return kin_; }

 private:
  // Sum of m_i c_i over the links the leg joints move, at kin_'s poses.
  Eigen::Vector3d legMoment() const noexcept;

  /// Newton steps on the sole poses; returns the largest remaining sole error [m + rad].
  double solveLegsOnSoles(Eigen::VectorXd& q) noexcept;
  bool legsWithinLimits(const Eigen::VectorXd& q, double margin) const noexcept;

  const RobotModel& model_;
  BalancerParams params_;
  KinematicsData kin_;
  Pose base_;
  Eigen::Matrix3d stance_ = Eigen::Matrix3d::Identity();  // base orientation at reset
  std::array<Pose, 2> soles_;
  std::vector<int> legLinks_;  // the links from the base to both soles, parent-first
  // The links a leg joint moves (feet, toes, covers beyond the soles' chains too) and the
  // links from the base to them: the end of an update moves only these.
  std::vector<int> legMoved_, legFrameLinks_;
  double legMass_ = 0.0, totalMass_ = 0.0;
  // The rest of the robot turns with the base within an update: its mass moment, base frame.
  Eigen::Vector3d restMomentInBase_ = Eigen::Vector3d::Zero();
  std::array<Vector6d, 2> previousLegs_{};
  Eigen::Vector3d cogTarget_ = Eigen::Vector3d::Zero();
  double standingHeight_ = 0.0;
  Eigen::MatrixXd frameJ_;  // 6 x nv scratch
};

}  // namespace mimetic
