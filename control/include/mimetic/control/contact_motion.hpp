#pragma once
// The robot's motion with compliant contact, one 2 ms tick at a time (secs. 3.1, 5.1, 5.2):
// marker control of the reference targets with the hand springs of contact reshaping (delta
// from the expected hand distance d_r), the wrist F/T readings turned into external joint
// torques, and the joint impedance (eqs. 6-8) whose output q_c is what the drives are sent.
//
// Per hand, the reshaping (beyond the paper where marked in marker_controller.hpp): the hand
// spring's goal is the robot's palm pressed `preload` into the partner's, from the side the
// robot's hand was on when the spring engaged; HandApproach closes the gap no faster than the
// contact allows; the approach guard stops the hand at the palm (or `releaseClearance` outside
// it once delta is 0); the wrist spring turns the hand palm to palm. Allocation-free after
// construction; the damping matrix comes from outside (the 50 ms thread, marker_damping.hpp).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "mimetic/control/external_torque.hpp"
#include "mimetic/control/hand_approach.hpp"
#include "mimetic/control/impedance.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/marker_controller.hpp"

namespace mimetic {

struct ContactMotionParams {
  double contactRadius = 0.04;       ///< [m] palm points closer than this touch (two palms)
  double preload = 0.01;             ///< [m] the hand spring aims this far into the partner's palm
  double dMin = 0.20, dFree = 0.35;  ///< the delta ramp of sec. 5.2 [m]
  bool approachGuard = true;         ///< see HandSpringCommand::guard
  double releaseClearance = 0.02;    ///< [m] guard stop outside the palm when delta = 0
  bool wristSpring = true;           ///< see HandSpringCommand::wristTarget
  /// [m] how far the marker controller's base may stray from the real base (when known, see
  /// ContactInputs::realBase), horizontally and vertically. Reaching for a palm out of reach,
  /// it rose 0.6 m unbounded (the legs cannot raise it) and walked 0.25 m off. Measured over
  /// 3 x 17-minute experiments: 0.03 m vertically and 0.3 m horizontally lose no contact;
  /// 0.15 m horizontally lost 5 of 338, 0.05 m 5 of 340.
  double baseReachHorizontal = 0.3;
  double baseReachVertical = 0.03;
  HandApproachParams approach;
  MarkerControllerParams control;
  ExternalTorqueParams externalTorque;
};

/// The partner's hand that one robot hand is to meet, as the motion capture sees it (world).
struct PartnerHand {
  bool valid = false;
  Eigen::Vector3d palm = Eigen::Vector3d::Zero();      ///< palm centre [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d wristA = Eigen::Vector3d::Zero();    ///< the partner's wrist markers [m]
  Eigen::Vector3d wristB = Eigen::Vector3d::Zero();
};

/// One tick's inputs besides the marker targets. Indexed by Side.
struct ContactInputs {
  std::array<PartnerHand, 2> partner{};
  /// d_r per hand [m] (the primitive's expected hand distance); +inf: no contact intended.
  std::array<double, 2> expectedDistance{1e9, 1e9};
  bool reshape = true;  ///< hand springs on (sec. 5.2) or plain marker following
  /// The soft joint impedance of sec. 5.1 (q_c yields to the wrists' external torques), or none:
  /// q_c = q, stiff marker following where no contact is meant (Imitation). The estimate of
  /// the external wrench is kept up to date either way.
  bool compliant = true;
  std::array<WristWrench, 2> measured{};  ///< wrist F/T readings, sensor frame (biased)
  /// Where the robot's base really is (world), when known. The marker controller's floating
  /// base moves (rises, turns) to reach its targets, and the legs realize only part of that
  /// motion; the joints place the hand relative to the base. So the partner's hand is met
  /// where it is relative to the real base: the virtual robot aims at that point seen from its
  /// own base. Without it, the partner's hand is taken where the motion capture saw it.
  bool haveRealBase = false;
  Pose realBase;
};

class ContactMotionController {
 public:
  /// Configures every part for `robot` (kept by reference). Throws std::invalid_argument as the
  /// parts do (too many controlled coordinates, bad joint indices).
  ContactMotionController(const RobotModel& robot, const ContactMotionParams& params);

  /// Activate at posture (q, base) at rest: q_c = q, no contact history. Real-time safe.
  void reset(const Eigen::VectorXd& q, const Pose& base) noexcept;
  /// One tick over dt [s]: `targets` 3 x markers (world), `visible` per marker. Real-time safe.
  ControlStatus step(const Eigen::Ref<const Eigen::Matrix3Xd>& targets,
                     std::span<const std::uint8_t> visible, const ContactInputs& in,
                     double dt) noexcept;

  /// q_c [rad], all nq coordinates (upper body from the impedance, the rest from the markers).
  const Eigen::VectorXd& commanded() const noexcept { return qc_; }
  const Eigen::VectorXd& commandedRate() const noexcept { return qcdot_; }
  /// The marker controller's virtual robot (q, base): the equilibrium of the impedance.
  const MarkerControlState& equilibrium() const noexcept { return markers_.state(); }
  MarkerController& markerController() noexcept { return markers_; }
  const MarkerController& markerController() const noexcept { return markers_; }
  const ExternalTorqueEstimator& externalTorque() const noexcept { return estimator_; }
  ExternalTorqueEstimator& externalTorque() noexcept { return estimator_; }
  /// delta_k of the last tick, per hand.
  double delta(Side side) const noexcept { return delta_[static_cast<std::size_t>(side)]; }
  const ContactMotionParams& params() const noexcept { return params_; }

 private:
  void reshapeHand(Side side, const ContactInputs& in, double dt) noexcept;
  // The partner's hand `p` seen from the virtual robot (see ContactInputs::realBase).
  PartnerHand partnerSeenByTheVirtualRobot(const PartnerHand& p,
                                           const ContactInputs& in) const noexcept;

  const RobotModel& robot_;
  ContactMotionParams params_;
  MarkerController markers_;
  JointImpedanceController impedance_;
  ExternalTorqueEstimator estimator_;
  KinematicsData kin_;           // at (equilibrium base, q_c): where the touching hand is
  std::vector<int> handChains_;  // the links kin_ updates: from the base to both palms
  std::array<HandApproach, 2> approach_;
  std::array<Eigen::Vector3d, 2> approachSide_;
  std::array<HandSpringCommand, 2> hands_{};
  std::array<double, 2> delta_{0.0, 0.0};
  Eigen::VectorXd qc_, qcdot_, tau_;
};

}  // namespace mimetic
