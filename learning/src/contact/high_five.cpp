#include "mimetic/learning/contact/high_five.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "mimetic/control/balancer.hpp"
#include "mimetic/control/contact_motion.hpp"
#include "mimetic/control/damping_design.hpp"
#include "mimetic/control/external_torque.hpp"
#include "mimetic/control/hand_approach.hpp"
#include "mimetic/control/impedance.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/marker_damping.hpp"
#include "mimetic/learning/imitation/imitation.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"
#include "person_geometry.hpp"

namespace mimetic {
namespace {

using contact_detail::interpolate;
using contact_detail::palmAt;
using contact_detail::personPalm;
using contact_detail::transformed;

constexpr double kDt = 0.002;
constexpr int kDampingPeriod = 25;  // the 50 ms thread
constexpr double kEngageSeconds = 1.0;

}  // namespace

HighFiveSession::HighFiveSession(const RobotModel& robot, const mocap::MarkerSet& set,
                                 const HighFiveSetup& setup)
    : robot_(robot), set_(set), setup_(setup) {
  for (const MarkerPoint& m : robot.markers) {
    const int k = set.index(m.name);
    if (k < 0) throw std::invalid_argument("robot marker '" + m.name + "' is not in the set");
    setIndex_.push_back(k);
  }
  q0_ = robot.homePosture();
  base0_ = standingBasePose(robot, q0_);

  // The robot's reference: a synthetic demonstration, retargeted (sec. 3.1).
  const mocap::MarkerSequence demo = mocap::synthesize(
      mocap::randomSubject(mocap::Motion::RightHandHighFive, setup.robotDemonstrationSeed), set);
  rate_ = demo.rateHz;
  const MarkerRetargeting map = calibrateRetargeting(demo, set, robot, base0_, q0_, 0);
  const int nm = static_cast<int>(robot.markers.size());
  reference_.rateHz = demo.rateHz;
  for (const MarkerPoint& m : robot.markers) reference_.labels.push_back(m.name);
  reference_.resize(demo.frameCount(), nm);
  for (int f = 0; f < demo.frameCount(); ++f) {
    for (int i = 0; i < nm; ++i) {
      const int k = setIndex_[static_cast<std::size_t>(i)];
      if (demo.isVisible(f, k)) {
        reference_.set(f, i, map.target(static_cast<std::size_t>(i), demo.position(f, k)));
      }
    }
  }
  duration_ = demo.durationSeconds();

  // Where the robot's palm goes when it only follows its markers: one run without a partner.
  HighFiveTrial free;
  free.reshape = false;
  free.recordSamples = true;
  partner_ = mocap::MarkerSequence{};  // no partner yet: run() skips contact
  const HighFiveResult alone = run(free);
  std::vector<Eigen::Vector3d> robotPalm;
  for (int f = 0; f < demo.frameCount(); ++f) {
    const auto tick =
        std::min(alone.samples.size() - 1, static_cast<std::size_t>(std::lround(f / rate_ / kDt)));
    robotPalm.push_back(alone.samples[tick].robotPalm);
  }
  const int robotPeak =
      contact_detail::highestFrame(robotPalm, static_cast<int>(kEngageSeconds * rate_));
  contactTime_ = robotPeak / rate_;

  // The nominal partner: another synthetic person turned to face the robot and placed so that
  // its palm touches the robot's at the high five.
  // The partner's hand is a physical body: no marker noise, occlusion or label swap on it.
  mocap::SynthesisOptions partnerOptions =
      mocap::randomSubject(mocap::Motion::RightHandHighFive, setup.partnerSeed);
  partnerOptions.variation.noise = 0.0;
  partnerOptions.variation.occlusionRate = 0.0;
  partnerOptions.variation.labelSwapProbability = 0.0;
  const mocap::MarkerSequence other = mocap::synthesize(partnerOptions, set);
  std::vector<Eigen::Vector3d> otherPalm;
  otherPalm.reserve(static_cast<std::size_t>(other.frameCount()));
  for (int f = 0; f < other.frameCount(); ++f) otherPalm.push_back(personPalm(other, set, f, true));
  const int partnerPeak = contact_detail::highestFrame(otherPalm, 0);
  Pose turn;
  turn.R = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d meet = robotPalm[static_cast<std::size_t>(robotPeak)] +
                               setup.contactRadius * Eigen::Vector3d::UnitX();
  turn.p = meet - turn.R * otherPalm[static_cast<std::size_t>(partnerPeak)];
  partner_ = transformed(other, turn);
  // Time shift so that the partner's peak is at the robot's: partner time = t + shift.
  const double shift = partnerPeak / other.rateHz - contactTime_;
  partnerShift_ = shift;
  for (int f = 0; f < demo.frameCount(); ++f) {
    const double t = f / rate_;
    const Eigen::Vector3d p = palmAt(partner_, set, t + shift, true);
    expected_.push_back((robotPalm[static_cast<std::size_t>(f)] - p).norm());
  }
}

double HighFiveSession::expectedDistance(double t) const noexcept {
  if (expected_.empty()) return std::numeric_limits<double>::infinity();
  const double f = std::clamp(t * rate_, 0.0, static_cast<double>(expected_.size() - 1));
  const auto f0 = static_cast<std::size_t>(std::floor(f));
  const std::size_t f1 = std::min(f0 + 1, expected_.size() - 1);
  const double u = f - static_cast<double>(f0);
  return (1.0 - u) * expected_[f0] + u * expected_[f1];  // the primitive's output, interpolated
}

HighFiveResult HighFiveSession::run(const HighFiveTrial& trial) const {
  const RobotModel& robot = robot_;
  const int nm = static_cast<int>(robot.markers.size());
  const bool withPartner = partner_.frameCount() > 0;
  HighFiveResult out;

  ContactMotionParams params;
  params.contactRadius = setup_.contactRadius;
  params.preload = setup_.preload;
  params.dMin = setup_.dMin;
  params.dFree = setup_.dFree;
  params.approachGuard = setup_.approachGuard;
  params.releaseClearance = setup_.releaseClearance;
  params.wristSpring = setup_.wristSpring;
  params.approach = setup_.approach;
  params.control = setup_.control;
  ContactMotionController controller(robot, params);
  controller.reset(q0_, base0_);
  MarkerDampingDesign damping(controller.markerController());
  DampingMatrix designed;
  KinematicsData kin(robot);
  forwardKinematics(robot, kin, base0_, q0_);
  computeMarkerPositions(robot, kin);
  const Eigen::Matrix3Xd homeMarkers = kin.markerPosition;
  Eigen::Matrix3Xd targets = homeMarkers;
  std::vector<std::uint8_t> visible(static_cast<std::size_t>(nm), 1);
  const Hand& right = robot.hands[0];
  const Hand& left = robot.hands[1];
  double previousDistance = 1e9, previousDelta = 0.0;
  ContactInputs in;
  in.reshape = trial.reshape;

  const int ticks = static_cast<int>(duration_ / kDt);
  for (int tick = 0; tick < ticks; ++tick) {
    const double t = tick * kDt;
    // Targets: the reference, blended in from the home markers over the first second.
    const int f = std::min(reference_.frameCount() - 1, static_cast<int>(t * rate_));
    const double e = std::clamp(t / kEngageSeconds, 0.0, 1.0);
    const double blend = e * e * (3.0 - 2.0 * e);
    for (int i = 0; i < nm; ++i) {
      const bool vis = reference_.isVisible(f, i);
      visible[static_cast<std::size_t>(i)] = vis ? 1 : 0;
      if (vis) {
        targets.col(i) =
            homeMarkers.col(i) + blend * (reference_.position(f, i) - homeMarkers.col(i));
      }
    }
    if (tick % kDampingPeriod == 0) {  // the 50 ms thread
      const MarkerControlState& s = controller.equilibrium();
      if (damping.design(s.q, s.base, visible, 0.7, 3.0, static_cast<std::uint64_t>(tick),
                         designed)) {
        controller.markerController().setDamping(designed);
      }
    }

    // The partner (actual place and timing): its right palm is what the robot's right meets.
    const double partnerTime = trial.partnerSpeed * (t + partnerShift_);
    PartnerHand& partner = in.partner[0];
    partner.valid = withPartner;
    Eigen::Vector3d partnerLeft = Eigen::Vector3d::Constant(1e3);
    if (withPartner) {
      partner.palm = palmAt(partner_, set_, partnerTime, true) + trial.partnerOffset;
      partnerLeft = palmAt(partner_, set_, partnerTime, false) + trial.partnerOffset;
      partner.wristA =
          interpolate(partner_, set_.index("r_wrist_a"), partnerTime) + trial.partnerOffset;
      partner.wristB =
          interpolate(partner_, set_.index("r_wrist_b"), partnerTime) + trial.partnerOffset;
      const double h = 0.005;  // [s] the partner's palm velocity, central difference
      partner.velocity = trial.partnerSpeed *
                         (palmAt(partner_, set_, partnerTime + h, true) -
                          palmAt(partner_, set_, partnerTime - h, true)) /
                         (2.0 * h);
    } else {
      partner.palm = partner.wristA = partner.wristB = Eigen::Vector3d::Constant(1e3);
    }
    const double expected = expectedDistance(t);
    in.expectedDistance[0] = expected;

    // The simulated world: the robot that touches is q_c, its palm against the partner's
    // (Hunt-Crossley, Marhefka & Orin 1999); the right wrist sensor reads its hand's weight and
    // the contact, the left only the weight.
    forwardKinematics(robot, kin, controller.equilibrium().base, controller.commanded());
    computeMarkerPositions(robot, kin);
    const Eigen::Vector3d palm = kin.linkPose[static_cast<std::size_t>(right.link)].p;
    const Eigen::Vector3d leftPalm = kin.linkPose[static_cast<std::size_t>(left.link)].p;
    const Eigen::Vector3d away = palm - partner.palm;
    const double distance = away.norm();
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    if (withPartner && distance < setup_.contactRadius && distance > 1e-9) {
      const double penetration = setup_.contactRadius - distance;
      const double rate = std::max(0.0, (previousDistance - distance) / kDt);
      force = trial.contactStiffness * penetration * (1.0 + trial.contactDamping * rate) *
              (away / distance);
      out.touched = true;
    }
    previousDistance = distance;
    for (int side = 0; side < 2; ++side) {
      const Hand& h = robot.hands[static_cast<std::size_t>(side)];
      const Pose& sensor = kin.linkPose[static_cast<std::size_t>(h.sensorLink)];
      const Eigen::Vector3d weight = h.massBeyondSensor * Eigen::Vector3d(0, 0, -9.81);
      WristWrench& w = in.measured[static_cast<std::size_t>(side)];
      w.force = sensor.R.transpose() * weight;
      w.torque = h.cogBeyondSensor.cross(w.force);
      if (side == 0) {
        w.force += sensor.R.transpose() * force;
        w.torque += sensor.R.transpose() * (palm - sensor.p).cross(force);
      }
    }
    controller.step(targets, visible, in, kDt);
    const double delta = controller.delta(Side::Right);

    // What the experiment reports.
    const double wrist = (kin.markerPosition.col(right.wristMarker) - partner.wristA).norm();
    out.closestWristDistance = std::min(out.closestWristDistance, wrist);
    out.closestPalmDistance = std::min(out.closestPalmDistance, distance);
    out.peakForce = std::max(out.peakForce, force.norm());
    out.withinForceLimit = out.peakForce < setup_.forceLimit;
    out.maxDelta = std::max(out.maxDelta, delta);
    out.maxDeltaStep = std::max(out.maxDeltaStep, std::abs(delta - previousDelta));
    previousDelta = delta;
    const Eigen::VectorXd& qcdot = controller.commandedRate();
    for (int j : robot.upperBody) {
      const double lim = robot.coordinates[static_cast<std::size_t>(j)].velocity;
      if (lim > 0.0)
        out.worstVelocityRatio = std::max(out.worstVelocityRatio, std::abs(qcdot[j]) / lim);
    }
    out.finite = out.finite && controller.commanded().allFinite() &&
                 controller.equilibrium().base.p.allFinite();
    if (trial.recordSamples) {
      HighFiveSample sample;
      sample.t = t;
      sample.delta = delta;
      sample.expectedDistance = expected;
      sample.distance = distance;
      sample.leftDistance = (leftPalm - partnerLeft).norm();
      sample.wristDistance = wrist;
      sample.force = force.norm();
      sample.robotPalm = palm;
      sample.partnerPalm = partner.palm;
      out.samples.push_back(sample);
    }
  }
  return out;
}

}  // namespace mimetic
