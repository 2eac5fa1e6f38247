#pragma once
// Direct marker control (sec. 3.1): virtual springs between the person's markers r_d,i and the
// robot points r_i(q, h_b) act on a simulated upper body with a free-floating base,
//   (eq. 1)  dh_b/dt = h_b hat(xi)
//   (eq. 2)  M nu_dot + C nu = (tau, f),  nu = (qdot_upper, xi), M diagonal and constant
//   (eq. 3)  (tau, f) = -D nu + sum_{visible i} k_i J_i^T (r_d,i - r_i) + tau_l
// or, with hand springs (sec. 5.2, the law that replaces eq. 3 during contact), the springs of
// each hand's markers H_k summed into a wrench (F_w, T_w) about the hand frame and applied as
// J_h,k^T (delta_k F_h,k + (1 - delta_k) F_w,k, T_w,k), F_h,k = k_h (partner hand - hand),
// with D from the double-diagonalization design (damping_design.hpp), which may come from
// another thread, and tau_l the hardware-limit repulsion. Beyond the paper: each spring's pull
// saturates (a marker's at maxSpringExtension, a hand spring's at handSpringMaxExtension); during
// contact the wrist marker may also be pulled, with weight delta, to where palm-to-palm contact
// puts it (the wrist spring, so the hands meet face to face and not only at the palm point); and
// the hardware limits themselves are a hard stop (the repulsion keeps joints out of the last delta;
// the stop only catches what it cannot). The simulated q is what the joints (or the impedance
// controller, sec. 5.1) are commanded.
//
// Lifecycle: construct (configure: allocates, validates), reset (activate), update (real-time:
// noexcept, allocation-free, returns a status).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "mimetic/control/control_types.hpp"
#include "mimetic/control/damping_design.hpp"
#include "mimetic/control/joint_limit_repulsion.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/robot_model.hpp"

namespace mimetic {

struct MarkerControllerParams {
  double dampingRatio = 0.7;           ///< zeta_d of the damping design (sec. 3.1)
  double floorOmega = 3.0;             ///< [rad/s] damping floor for unconstrained directions
  double limitZeta = 0.7;              ///< zeta of the Hunt-Crossley repulsion
  double limitStiffnessFactor = 25.0;  ///< k_l,i = factor * K_ii (home, all markers visible)
  double minLimitStiffness = 500.0;    ///< [Nm/rad] floor of k_l
  /// [m] a spring's force stops growing beyond this extension: an unreachable, detached or
  /// mislabelled marker pulls no harder than a marker this far away.
  double maxSpringExtension = 0.5;
  double velocityLimitScale = 1.0;      ///< fraction of the URDF joint velocity limits
  double maxBaseLinearVelocity = 1.5;   ///< [m/s] bound on |v| of the simulated base
  double maxBaseAngularVelocity = 3.0;  ///< [rad/s] bound on |w|
  /// [N/m] stiffness of the hand spring of sec. 5.2; 0 takes the sum of the stiffnesses of the
  /// hand's markers (the set H), so the hand is held as firmly as its markers held it.
  double handSpringStiffness = 0.0;
  /// [m] the hand spring's pull stops growing beyond this extension, like the markers' springs
  /// at maxSpringExtension. A stiff hand spring stretched towards a palm out of reach (arm
  /// straight, a high ten above the robot's head) pushes the hand along the arm, where only
  /// the wrist can give: the wrist swung between its joint limits at 8 Hz, the palm 6-9 cm
  /// short and moving, and the partner's palm chased it. The contact experiment's value is in
  /// contactMarkerControl (learning/contact/high_five.hpp).
  double handSpringMaxExtension = 0.5;
  /// Beyond the paper: the hand spring also damps the hand's velocity relative to the partner's
  /// hand (ratio of critical, for the hand's effective mass in the simulated dynamics), so the
  /// hands meet at matched speed instead of colliding. 0 turns it off.
  double handSpringDampingRatio = 1.0;
  /// [1/s] the approach guard (HandSpringCommand::guard): the hand's closing speed on the
  /// partner's hand is bounded by this times the distance left to the stop distance. 15 1/s:
  /// palms with a 4 cm contact radius and the stop 1 cm inside it meet at 0.15 m/s. Measured
  /// over 3 x 200 randomized high fives (test_high_five): 10, 15 and 30 1/s all touch in
  /// 600 of 600, with median peak forces 6.0, 6.8 and 6.9 N and maxima 37, 32.5 and 25 N.
  double guardGain = 15.0;
  /// [m] beyond this distance from the partner's hand the guard is silent (its bound would
  /// exceed any hand speed: 15 1/s x 0.2 m = 3 m/s).
  double guardRange = 0.2;
  /// [N/m] stiffness of the wrist spring (HandSpringCommand::wristTarget), weighted by delta
  /// like the hand spring: it re-aims the wrist marker's spring, during contact, at where
  /// palm-to-palm contact puts the wrist. 0 turns it off. The contact experiment uses 8000 N/m
  /// (contactMarkerControl in learning/contact/high_five.hpp, measured there: 200 of 200
  /// randomized high fives with the wrist markers <= 0.16 m apart, 172 without). Integrated
  /// explicitly: measured settled at 8000 N/m (test_hand_spring).
  double wristSpringStiffness = 0.0;
};

/// The weight delta_k of the hand spring (sec. 5.2) from the expected distance d_r,k between
/// the robot's hand and the partner's corresponding hand: 1 below dMin, 0 above dFree, linear
/// in between (the paper's 0.20 m and 0.35 m).
double handSpringWeight(double expectedDistance, double dMin = 0.20, double dFree = 0.35) noexcept;

/// What the contact reshaping asks of one robot hand this tick.
struct HandSpringCommand {
  double delta = 0.0;                                        ///< delta_k in [0, 1]
  Eigen::Vector3d target = Eigen::Vector3d::Zero();          ///< the partner's hand, world [m]
  Eigen::Vector3d targetVelocity = Eigen::Vector3d::Zero();  ///< its velocity [m/s]
  bool valid = false;  ///< the target was measured; otherwise the hand follows its markers
  /// Beyond the paper, the approach guard (MarkerControllerParams::guardGain): when set, the
  /// hand closes on `partner` (the partner's hand, world [m], moving at `partnerVelocity`
  /// [m/s]) no faster than guardGain * (distance - stopDistance), whatever delta: so it meets
  /// the partner's hand slowly and backs away from it rather than run into it.
  bool guard = false;
  Eigen::Vector3d partner = Eigen::Vector3d::Zero();
  Eigen::Vector3d partnerVelocity = Eigen::Vector3d::Zero();
  double stopDistance = 0.0;  ///< [m] hand-to-partner distance at which closing must stop
  /// Beyond the paper, the wrist spring (MarkerControllerParams::wristSpringStiffness): when
  /// set (and the hand spring is on), the hand's wrist marker (Hand::wristMarker) is also
  /// pulled, with weight delta, towards `wristTarget` (world [m]): where the wrist must be for
  /// the palms to meet face to face. The hand spring alone places the palm point only; the
  /// hand's orientation is left to the marker springs of the reference.
  bool wristValid = false;
  Eigen::Vector3d wristTarget = Eigen::Vector3d::Zero();
};

enum class ControlStatus : std::uint8_t {
  Ok,
  NoMarkers,        ///< no visible marker: holding the posture, damped
  VelocityLimited,  ///< a joint or the base hit its velocity bound this tick
  BadTarget,        ///< a visible target was non-finite; it was ignored
};
const char* toString(ControlStatus s) noexcept;

/// The simulated upper body: q and qdot have all nq coordinates (legs untouched here).
struct MarkerControlState {
  Eigen::VectorXd q;
  Eigen::VectorXd qdot;
  Pose base;
  Vector6d xi = Vector6d::Zero();  ///< body twist of the base (v, w)
};

/// K = sum over visible markers of k_i J_i^T J_i on the controlled columns (upper-body
/// coordinates, then the base twist), from `kin` after computeMarkerJacobians.
void markerStiffness(const RobotModel& model, const KinematicsData& kin,
                     std::span<const int> columns, std::span<const std::uint8_t> visible,
                     ControlMatrix& K) noexcept;

class MarkerController {
 public:
  /// Configure: selects the upper-body coordinates, builds M, the limit repulsions and a
  /// first damping matrix at the home posture (clamped into the free range).
  /// Throws std::invalid_argument if the robot does not fit kMaxControlDofs.
  MarkerController(const RobotModel& model, const MarkerControllerParams& params);

  /// Activate at a posture, at rest.
  void reset(const Eigen::VectorXd& q, const Pose& base) noexcept;

  /// Accepts a damping matrix designed elsewhere (same dimension); the last valid one is kept.
  bool setDamping(const DampingMatrix& d) noexcept;

  /// One step of eqs. 1-3 over dt [s]. `targets` is 3 x markers (world, metres), `visible`
  /// has one entry per marker. Real-time safe.
  ControlStatus update(const Eigen::Ref<const Eigen::Matrix3Xd>& targets,
                       std::span<const std::uint8_t> visible, double dt) noexcept;
  /// The same with the hand springs of sec. 5.2: `hands` is indexed by Side (empty: none).
  ControlStatus update(const Eigen::Ref<const Eigen::Matrix3Xd>& targets,
                       std::span<const std::uint8_t> visible, double dt,
                       std::span<const HandSpringCommand> hands) noexcept;

  const MarkerControlState& state() const noexcept { return state_; }
  const KinematicsData& kinematics() const noexcept { return kin_; }
  const DampingMatrix& damping() const noexcept { return damping_; }
  /// Controlled columns: upper-body coordinate indices, then nq..nq+5 for the base.
  std::span<const int> columns() const noexcept { return columns_; }
  int dofs() const noexcept { return static_cast<int>(columns_.size()); }
  const ControlVector& inertia() const noexcept { return mass_; }
  const std::vector<JointLimitRepulsion>& limits() const noexcept { return limits_; }
  const RobotModel& model() const noexcept { return model_; }
  const MarkerControllerParams& params() const noexcept { return params_; }
  /// The operator's gains (the firmware's `gains set`), between ticks. A hand spring stiffness
  /// <= 0 takes the sum of the hand markers' stiffnesses, as at construction. Real-time safe.
  void setHandSpringStiffness(double k) noexcept;
  void setWristSpringStiffness(double k) noexcept { params_.wristSpringStiffness = k; }
  /// The hand spring's stiffness of hand `side` (0 right, 1 left) [N/m].
  double handSpringStiffness(int side) const noexcept {
    return handStiffness_[static_cast<std::size_t>(side)];
  }
  /// The generalized force of the last update (eq. 3 incl. damping and limits).
  const ControlVector& force() const noexcept { return force_; }
  /// Beyond the paper: keeps the simulated base within `reach` [m] of `real` (world), between
  /// ticks: beyond, it is put back on that bound and its velocity away from `real` is stopped.
  /// The legs turn and lower a standing robot's base but cannot raise it past straight knees
  /// or move it off the COG over the feet; a simulated base that goes there to reach an
  /// unreachable target takes the robot's posture with it. Real-time safe.
  void keepBaseNear(const Eigen::Vector3d& real, const Eigen::Vector3d& reach) noexcept;

 private:
  const RobotModel& model_;
  MarkerControllerParams params_;
  std::vector<int> columns_;
  int upper_ = 0;
  ControlVector mass_;
  std::vector<JointLimitRepulsion> limits_;
  std::vector<double> velocityLimit_;
  KinematicsData kin_;
  MarkerControlState state_;
  ControlVector nu_;
  ControlVector force_;
  DampingMatrix damping_;
  std::vector<int> handOf_;  // per marker: the Side whose set H it belongs to, or -1
  std::array<double, 2> handStiffness_{};
  Eigen::MatrixXd handJ_;        // 6 x nv scratch
  Eigen::VectorXd generalized_;  // nv scratch: the springs' sum J_i^T f_i on every column
};

}  // namespace mimetic
