#pragma once
// The contact experiment of sec. 6.4 (Figs. 20-23), offline: the robot performs a Right Hand High
// Five against a simulated partner whose hand is not where it was when the motion was learned.
// Per 2 ms tick: marker control of the robot's reference motion (sec. 3.1) with the hand springs
// of sec. 5.2 (delta from the expected hand distance d_r), the partner's palm as a stiff contact
// body, the wrist F/T reading it produces, the external joint torques (sec. 5.1) and the joint
// impedance (eqs. 6-8) whose output q_c is the robot that touches.
//
// The robot's reference is a synthetic person's high five retargeted to the robot; "where the
// motion was learned" is a nominal partner (another synthetic person, facing the robot) placed so
// that its right palm meets the robot's at the moment of the high five. The expected distance
// d_r(t) is the robot-to-nominal-partner palm distance: what sec. 4.4 step 4 adds to the motion
// primitive. A trial moves the partner and changes its timing. Not real-time code: it builds and
// runs a whole session.

#include <Eigen/Core>
#include <vector>

#include "mimetic/control/hand_approach.hpp"
#include "mimetic/control/marker_controller.hpp"
#include "mimetic/control/robot_model.hpp"
#include "mimetic/learning/mocap/marker_sequence.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic {

/// Marker control for contact: the hand spring 16 times the hand markers' 3000 N/m. The rest
/// of the body's markers (about 24000 N/m on the trunk) hold the shoulder where the reference
/// puts it, so how far the hand reaches past the stretched arm is set by this ratio. Measured
/// over the 200 randomized trials of the test (partner +-15 cm, timing +-20 %), with the
/// implicit hand spring and the approach guard: 24000 N/m touches in 198 (197 and 198 with
/// two other seeds), 36000 and 48000 in 200 of 200 for all three seeds; peak forces the same
/// within 1 N. (An earlier, explicit hand spring rang at the Nyquist rate above 12000 N/m.)
///
/// The wrist spring (HighFiveSetup::wristSpring) 8000 N/m: the hand spring places the palm point
/// only, and with the partner up to 15 cm farther than where the motion was learned the
/// stretched arm met the partner's hand at an angle, the wrist markers (on the forearm, behind
/// the palm) up to 0.184 m apart with the palms touching. Measured over the same 200 trials
/// (seed 2010; worst of seeds 1-3 in brackets), wrist markers <= 0.16 m apart in: 172 (170)
/// without, 198 (198) at 2000 N/m, 200 (198) at 5000, 200 (200) at 6000 and 8000; their
/// largest closest distance 0.184, 0.162, 0.150 (0.162), 0.147 (0.159), 0.140 (0.154) m; the
/// largest peak force 12.5, 13.5, 15.6, 15.6, 20.7 (20.5) N; at 10000 N/m 0.132 m and 25.4 N.
///
/// The simulated base turns at most 0.5 rad/s (the marker controller's default is 3): the
/// legs turn the real base after it, and reaching for a palm it swung the pelvis 0.4 rad in
/// 0.24 s, sweeping the robot's own hand into the partner's at 0.6 m/s. Measured over the
/// 3 x 17-minute interaction experiments (mimetic experiment interaction, seeds 1-3): answers
/// whose world contact force exceeded 50 N, 17 at 3 rad/s; on seed 1 7 at 3, 1 at 1.0, 1 at
/// 0.75 and 0 at 0.5 (palms touched 110, 110, 110, 108).
///
/// The hand spring's pull saturates at 1.5 cm (720 N at 48000 N/m; handSpringMaxExtension):
/// unbounded, a palm out of the straight arm's reach swung the wrist between its limits. On the
/// same 3 x 17-minute experiments, palms touched of the 368 cooperative answers / answers over
/// 50 N: 350 / 5 unbounded, 353 / 0 at 1 cm, 362 / 0 at 1.25 cm, 367 / 0 at 1.5 cm, 366 / 1
/// at 1.75 cm, 365 / 3 at 2 cm and 355 / 6 at 5 cm.
inline MarkerControllerParams contactMarkerControl() {
  MarkerControllerParams p;
  p.handSpringStiffness = 48000.0;
  p.handSpringMaxExtension = 0.015;
  p.wristSpringStiffness = 8000.0;
  p.maxBaseAngularVelocity = 0.5;
  return p;
}

struct HighFiveSetup {
  unsigned robotDemonstrationSeed = 1;  ///< the synthetic person the robot's motion comes from
  unsigned partnerSeed = 2;             ///< the synthetic partner
  double contactRadius = 0.04;       ///< [m] palm points closer than this are in contact (2 palms)
  double preload = 0.01;             ///< [m] the hand spring aims this far into the partner's palm
  double dMin = 0.20, dFree = 0.35;  ///< the delta ramp of sec. 5.2 [m]
  /// [N] the safety limit on the contact force (issue 5: default 50 N, well under the
  /// ISO/TS 15066 values for the hand); HighFiveResult::withinForceLimit compares with it.
  double forceLimit = 50.0;
  /// Reshaping trials use the marker controller's approach guard (HandSpringCommand::guard)
  /// towards the partner's palm; off, the hand spring alone brings the hand in (measured on
  /// the test's 200 trials: peak force up to 108 N without, 12.5 N with).
  bool approachGuard = true;
  /// [m] where the guard stops the hand when delta = 0 (no contact intended): this far
  /// outside the contact radius; blended to `preload` inside it as delta rises. Measured, the
  /// largest peak force over 3 x 200 trials: 44 N at 0, 38 N at 0.01 m, 32.5 N at 0.02 m.
  double releaseClearance = 0.02;
  /// Reshaping trials also pull the robot's wrist marker (MarkerControllerParams::
  /// wristSpringStiffness, HandSpringCommand::wristTarget) to where palm-to-palm contact puts
  /// it: the partner's wrist marker turned half a turn about the partner's finger axis through
  /// the contact point, so the hands meet face to face rather than at an angle.
  bool wristSpring = true;
  HandApproachParams approach;  ///< how the hand spring's attachment closes the gap
  MarkerControllerParams control = contactMarkerControl();  ///< including the hand spring
};

struct HighFiveTrial {
  Eigen::Vector3d partnerOffset = Eigen::Vector3d::Zero();  ///< [m] from the nominal place
  double partnerSpeed = 1.0;         ///< the partner's time runs this much faster (timing +-20 %)
  bool reshape = true;               ///< hand springs on (sec. 5.2) or plain marker following
  double contactStiffness = 2000.0;  ///< [N/m] the partner's palm
  double contactDamping = 0.5;       ///< Hunt-Crossley factor [s/m]
  bool recordSamples = false;        ///< keep the time series (for plots)
};

struct HighFiveSample {
  double t = 0.0, delta = 0.0, expectedDistance = 0.0, distance = 0.0, wristDistance = 0.0;
  double leftDistance = 0.0;  ///< robot left palm to the partner's left palm [m]
  double force = 0.0;         ///< contact force magnitude [N]
  Eigen::Vector3d robotPalm = Eigen::Vector3d::Zero(), partnerPalm = Eigen::Vector3d::Zero();
};

struct HighFiveResult {
  double closestWristDistance = 1e9;  ///< robot r_wrist_a to the partner's r_wrist_a [m]
  double closestPalmDistance = 1e9;   ///< palm points [m]
  double peakForce = 0.0;             ///< [N]
  bool withinForceLimit = true;       ///< peakForce < HighFiveSetup::forceLimit
  bool touched = false;               ///< the palms were in contact at some tick
  double maxDelta = 0.0;
  double maxDeltaStep = 0.0;        ///< largest change of delta in one tick
  double worstVelocityRatio = 0.0;  ///< max over ticks and joints |qc_dot| / limit
  bool finite = true;
  std::vector<HighFiveSample> samples;
};

/// Everything a trial needs, computed once: the retargeted reference, the robot's reference palm
/// path, the nominal partner and the expected distance.
class HighFiveSession {
 public:
  /// Throws std::invalid_argument if the robot has no marker of the set or the reference never
  /// raises the hand.
  HighFiveSession(const RobotModel& robot, const mocap::MarkerSet& set,
                  const HighFiveSetup& setup = {});
  HighFiveResult run(const HighFiveTrial& trial) const;

  double contactTime() const noexcept { return contactTime_; }  ///< [s] the nominal high five
  const HighFiveSetup& setup() const noexcept { return setup_; }
  double duration() const noexcept { return duration_; }
  /// The expected distance d_r at time t (right hand) [m].
  double expectedDistance(double t) const noexcept;

 private:
  const RobotModel& robot_;
  const mocap::MarkerSet& set_;
  HighFiveSetup setup_;
  std::vector<int> setIndex_;
  mocap::MarkerSequence reference_;  // robot targets per frame, robot world (retargeted)
  mocap::MarkerSequence partner_;    // the partner at the nominal place, robot world
  std::vector<double> expected_;     // d_r per reference frame
  Eigen::VectorXd q0_;
  Pose base0_;
  double contactTime_ = 0.0, duration_ = 0.0, rate_ = 100.0;
  double partnerShift_ = 0.0;  // partner clip time = robot time + shift (nominal)
};

}  // namespace mimetic
