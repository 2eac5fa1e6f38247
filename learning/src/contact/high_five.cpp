#include "mimetic/learning/contact/high_five.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "mimetic/control/balancer.hpp"
#include "mimetic/control/damping_design.hpp"
#include "mimetic/control/external_torque.hpp"
#include "mimetic/control/hand_approach.hpp"
#include "mimetic/control/impedance.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/learning/imitation/imitation.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic {
namespace {

constexpr double kDt = 0.002;
constexpr int kDampingPeriod = 25;  // the 50 ms thread
constexpr double kEngageSeconds = 1.0;

/// The palm centre of a person's right or left hand from the set's wrist and hand markers.
Eigen::Vector3d personPalm(const mocap::MarkerSequence& seq, const mocap::MarkerSet& set, int frame,
                           bool right) {
  const char* a = right ? "r_wrist_a" : "l_wrist_a";
  const char* b = right ? "r_wrist_b" : "l_wrist_b";
  const char* h = right ? "r_hand" : "l_hand";
  const Eigen::Vector3d wrist =
      0.5 * (seq.position(frame, set.index(a)) + seq.position(frame, set.index(b)));
  return wrist + 0.6 * (seq.position(frame, set.index(h)) - wrist);
}

/// Linear interpolation of a marker between frames at time t [s] (clamped to the clip).
Eigen::Vector3d interpolate(const mocap::MarkerSequence& seq, int marker, double t) {
  const double f = std::clamp(t * seq.rateHz, 0.0, static_cast<double>(seq.frameCount() - 1));
  const int f0 = static_cast<int>(std::floor(f));
  const int f1 = std::min(f0 + 1, seq.frameCount() - 1);
  const double u = f - f0;
  return (1.0 - u) * seq.position(f0, marker) + u * seq.position(f1, marker);
}

/// Palm of the person at time t, interpolated.
Eigen::Vector3d palmAt(const mocap::MarkerSequence& seq, const mocap::MarkerSet& set, double t,
                       bool right) {
  const char* a = right ? "r_wrist_a" : "l_wrist_a";
  const char* b = right ? "r_wrist_b" : "l_wrist_b";
  const char* h = right ? "r_hand" : "l_hand";
  const Eigen::Vector3d wrist =
      0.5 * (interpolate(seq, set.index(a), t) + interpolate(seq, set.index(b), t));
  return wrist + 0.6 * (interpolate(seq, set.index(h), t) - wrist);
}

mocap::MarkerSequence transformed(const mocap::MarkerSequence& seq, const Pose& T) {
  mocap::MarkerSequence out = seq;
  for (Eigen::Index c = 0; c < out.positions.cols(); ++c) {
    out.positions.col(c) = T * Eigen::Vector3d(seq.positions.col(c));
  }
  return out;
}

/// The partner's wrist marker `wrist` turned half a turn about the axis through `contact` along
/// the unit finger direction `fingers`: R v = 2 (f.v) f - v for v = wrist - contact.
Eigen::Vector3d palmToPalmWrist(const Eigen::Vector3d& wrist, const Eigen::Vector3d& fingers,
                                const Eigen::Vector3d& contact) {
  const Eigen::Vector3d v = wrist - contact;
  return contact + 2.0 * fingers.dot(v) * fingers - v;
}

int peakFrame(const std::vector<Eigen::Vector3d>& palm, int from) {
  int best = from;
  for (int f = from; f < static_cast<int>(palm.size()); ++f) {
    if (palm[static_cast<std::size_t>(f)].z() > palm[static_cast<std::size_t>(best)].z()) best = f;
  }
  return best;
}

}  // namespace

HighFiveSession::HighFiveSession(const RobotModel& robot, const mocap::MarkerSet& set,
                                 const HighFiveSetup& setup)
    : robot_(robot), set_(set), setup_(setup) {
  for (const MarkerPoint& m : robot.markers) {
    const int k = set.index(m.name);
    if (k < 0) throw std::invalid_argument("robot marker '" + m.name + "' is not in the set");
    setIndex_.push_back(k);
  }
  q0_ = robot.home.size() == robot.nq() ? robot.home : Eigen::VectorXd::Zero(robot.nq());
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
  const int robotPeak = peakFrame(robotPalm, static_cast<int>(kEngageSeconds * rate_));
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
  const int partnerPeak = peakFrame(otherPalm, 0);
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

  MarkerController control(robot, setup_.control);
  control.reset(q0_, base0_);
  JointImpedanceController impedance(robot, robot.upperBody);
  ExternalTorqueEstimator estimator(robot, {});
  KinematicsData kin(robot), designKin(robot);
  forwardKinematics(robot, kin, base0_, q0_);
  computeMarkerPositions(robot, kin);
  const Eigen::Matrix3Xd homeMarkers = kin.markerPosition;
  DampingDesigner designer;
  DampingMatrix damping;
  ControlMatrix K;
  Eigen::Matrix3Xd targets = homeMarkers;
  std::vector<std::uint8_t> visible(static_cast<std::size_t>(nm), 1);
  Eigen::VectorXd qc = q0_, qcdot = Eigen::VectorXd::Zero(robot.nq()), tau = qcdot;
  const Hand& right = robot.hands[0];
  const Hand& left = robot.hands[1];
  double previousDistance = 1e9, previousDelta = 0.0;
  HandApproach approach(setup_.approach);
  Eigen::Vector3d approachSide = -Eigen::Vector3d::UnitX();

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
    if (tick % kDampingPeriod == 0) {
      const MarkerControlState& s = control.state();
      forwardKinematics(robot, designKin, s.base, s.q);
      computeMarkerJacobians(robot, designKin);
      markerStiffness(robot, designKin, control.columns(), visible, K);
      if (designer.design(K, control.inertia(), 0.7, 3.0, damping)) control.setDamping(damping);
    }

    // The partner (actual place and timing) and the reshaping of sec. 5.2.
    const double partnerTime = trial.partnerSpeed * (t + partnerShift_);
    Eigen::Vector3d partnerPalm = Eigen::Vector3d::Constant(1e3), partnerLeft = partnerPalm;
    Eigen::Vector3d partnerWrist = partnerPalm;
    if (withPartner) {
      partnerPalm = palmAt(partner_, set_, partnerTime, true) + trial.partnerOffset;
      partnerLeft = palmAt(partner_, set_, partnerTime, false) + trial.partnerOffset;
      partnerWrist =
          interpolate(partner_, set_.index("r_wrist_a"), partnerTime) + trial.partnerOffset;
    }
    const double expected = expectedDistance(t);
    const double delta =
        trial.reshape && withPartner ? handSpringWeight(expected, setup_.dMin, setup_.dFree) : 0.0;
    std::array<HandSpringCommand, 2> hands{};
    hands[0].delta = delta;
    hands[0].valid = withPartner;
    Eigen::Vector3d partnerVelocity = Eigen::Vector3d::Zero();
    if (withPartner) {
      const double h = 0.005;  // [s] the partner's palm velocity, central difference
      partnerVelocity = trial.partnerSpeed *
                        (palmAt(partner_, set_, partnerTime + h, true) -
                         palmAt(partner_, set_, partnerTime - h, true)) /
                        (2.0 * h);
    }
    if (withPartner && trial.reshape && setup_.approachGuard) {
      // The approach guard of the marker controller: the hand closes on the partner's palm no
      // faster than the guard gain times the distance left to the stop distance, which is the
      // goal's (preload into the palm) while delta = 1 and `releaseClearance` outside the
      // palm when delta = 0, so the hand also backs away from a partner's hand that sweeps
      // into it when the contact is over.
      hands[0].guard = true;
      hands[0].partner = partnerPalm;
      hands[0].partnerVelocity = partnerVelocity;
      hands[0].stopDistance =
          setup_.contactRadius - delta * setup_.preload + (1.0 - delta) * setup_.releaseClearance;
    }
    if (withPartner && delta > 0.0) {
      // The goal: the robot's palm pressed `preload` into the partner's, from the side the robot's
      // hand (q_c) was on when the spring engaged. Fixed for the approach, so the spring never
      // pulls the hand around or through the partner's palm.
      forwardKinematics(robot, kin, control.state().base, qc);
      const Eigen::Vector3d hand = kin.linkPose[static_cast<std::size_t>(right.link)].p;
      if (!approach.active()) {
        approach.reset(hand);
        const Eigen::Vector3d from = hand - partnerPalm;
        approachSide = from.norm() > 1e-6 ? Eigen::Vector3d(from.normalized())
                                          : Eigen::Vector3d(-Eigen::Vector3d::UnitX());
      }
      const Eigen::Vector3d goal =
          partnerPalm + (setup_.contactRadius - setup_.preload) * approachSide;
      // The wrist sensor's estimate of how hard the palms press (last tick).
      const double pressing =
          std::max(0.0, estimator.externalWrench(Side::Right).head<3>().dot(approachSide));
      hands[0].target = approach.update(goal, partnerVelocity, pressing, kDt);
      hands[0].targetVelocity = approach.velocity();
      if (setup_.wristSpring) {
        // Where palm-to-palm contact puts the robot's wrist marker: two right hands meet
        // palm to palm when one is the other turned half a turn about the finger axis through
        // the contact point (palms opposite, fingers alike, thumbs opposite), so the partner's
        // wrist marker turned so. The partner's finger axis: its wrist markers' midpoint to
        // its palm.
        const Eigen::Vector3d wristB =
            interpolate(partner_, set_.index("r_wrist_b"), partnerTime) + trial.partnerOffset;
        const Eigen::Vector3d fingers = partnerPalm - 0.5 * (partnerWrist + wristB);
        if (fingers.norm() > 1e-6) {
          hands[0].wristValid = true;
          hands[0].wristTarget =
              palmToPalmWrist(partnerWrist, fingers.normalized(),
                              partnerPalm + 0.5 * setup_.contactRadius * approachSide);
        }
      }
    } else {
      approach.deactivate();
    }
    control.update(targets, visible, kDt, hands);
    const MarkerControlState& s = control.state();

    // The robot that touches is q_c: its palm against the partner's.
    forwardKinematics(robot, kin, s.base, qc);
    computeMarkerPositions(robot, kin);
    const Eigen::Vector3d palm = kin.linkPose[static_cast<std::size_t>(right.link)].p;
    const Eigen::Vector3d leftPalm = kin.linkPose[static_cast<std::size_t>(left.link)].p;
    const Eigen::Vector3d away = palm - partnerPalm;
    const double distance = away.norm();
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    if (withPartner && distance < setup_.contactRadius && distance > 1e-9) {
      const double penetration = setup_.contactRadius - distance;
      const double rate = std::max(0.0, (previousDistance - distance) / kDt);
      force = trial.contactStiffness * penetration * (1.0 + trial.contactDamping * rate) *
              (away / distance);  // Hunt-Crossley (Marhefka & Orin 1999)
      out.touched = true;
    }
    previousDistance = distance;
    // The right wrist sensor reads its hand's weight and the contact; the left only the weight.
    std::array<WristWrench, 2> measured{};
    for (int side = 0; side < 2; ++side) {
      const Hand& h = robot.hands[static_cast<std::size_t>(side)];
      const Pose& sensor = kin.linkPose[static_cast<std::size_t>(h.sensorLink)];
      const Eigen::Vector3d weight = h.massBeyondSensor * Eigen::Vector3d(0, 0, -9.81);
      WristWrench& w = measured[static_cast<std::size_t>(side)];
      w.force = sensor.R.transpose() * weight;
      w.torque = h.cogBeyondSensor.cross(w.force);
      if (side == 0) {
        w.force += sensor.R.transpose() * force;
        w.torque += sensor.R.transpose() * (palm - sensor.p).cross(force);
      }
    }
    estimator.update(measured, qc, s.base, kDt, tau);
    impedance.update(s.q, s.qdot, tau, kDt, qc, qcdot);

    // What the experiment reports.
    const double wrist = (kin.markerPosition.col(right.wristMarker) - partnerWrist).norm();
    out.closestWristDistance = std::min(out.closestWristDistance, wrist);
    out.closestPalmDistance = std::min(out.closestPalmDistance, distance);
    out.peakForce = std::max(out.peakForce, force.norm());
    out.withinForceLimit = out.peakForce < setup_.forceLimit;
    out.maxDelta = std::max(out.maxDelta, delta);
    out.maxDeltaStep = std::max(out.maxDeltaStep, std::abs(delta - previousDelta));
    previousDelta = delta;
    for (int j : robot.upperBody) {
      const double lim = robot.coordinates[static_cast<std::size_t>(j)].velocity;
      if (lim > 0.0)
        out.worstVelocityRatio = std::max(out.worstVelocityRatio, std::abs(qcdot[j]) / lim);
    }
    out.finite = out.finite && qc.allFinite() && s.base.p.allFinite();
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
      sample.partnerPalm = partnerPalm;
      out.samples.push_back(sample);
    }
  }
  return out;
}

}  // namespace mimetic
