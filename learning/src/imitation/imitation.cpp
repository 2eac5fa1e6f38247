#include "mimetic/learning/imitation/imitation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "mimetic/control/balancer.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/marker_damping.hpp"
#include "mimetic/learning/imitation/retargeting_calibration.hpp"
#include "mimetic/learning/mocap/features.hpp"

namespace mimetic {

namespace {

// Positions of every set marker at `frame` (NaN if missing).
std::vector<Eigen::Vector3d> setPositions(const mocap::MarkerSequence& seq, int frame) {
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(seq.markerCount()));
  for (int k = 0; k < seq.markerCount(); ++k)
    p[static_cast<std::size_t>(k)] = seq.position(frame, k);
  return p;
}

// The map calibrated at `frame` of `seq`; throws if that frame has no base markers.
MarkerRetargeting calibrateAt(const RetargetingCalibrator& calibrator,
                              const mocap::MarkerSequence& seq, int frame) {
  MarkerRetargeting r;
  calibrator.prepare(r);
  if (!calibrator.calibrate(setPositions(seq, frame), r)) {
    throw std::invalid_argument("frame " + std::to_string(frame) + " of " + seq.sourceFile +
                                " has neither the pelvis nor the trunk markers for a base frame");
  }
  return r;
}

}  // namespace

MarkerRetargeting calibrateRetargeting(const mocap::MarkerSequence& seq,
                                       const mocap::MarkerSet& set, const RobotModel& robot,
                                       const Pose& robotBase, const Eigen::VectorXd& q, int frame) {
  return calibrateAt(RetargetingCalibrator(set, robot, robotBase, q), seq, frame);
}

ImitationResult imitate(const RobotModel& robot, const mocap::MarkerSequence& seq,
                        const mocap::MarkerSet& set, const ImitationOptions& options) {
  ImitationResult out;
  const int nm = static_cast<int>(robot.markers.size());
  Eigen::VectorXd q = robot.homePosture();
  const Pose base0 = standingBasePose(robot, q);
  // Throws when a robot marker is not in the set; its setIndex() maps robot markers to the set.
  const RetargetingCalibrator calibrator(set, robot, base0, q);
  const std::vector<int>& setIndex = calibrator.setIndex();
  for (const MarkerPoint& m : robot.markers) out.markerNames.push_back(m.name);
  if (seq.frameCount() == 0 || !(seq.rateHz > 0.0))
    throw std::invalid_argument("empty recording " + seq.sourceFile);

  int calibrationFrame = 0;
  while (calibrationFrame + 1 < seq.frameCount()) {
    Pose unused;
    if (personBaseFrame(set, setPositions(seq, calibrationFrame), unused)) break;
    ++calibrationFrame;
  }
  out.retargeting = calibrateAt(calibrator, seq, calibrationFrame);

  MarkerController control(robot, options.control);
  MarkerDampingDesign design(control);  // what the 50 ms thread runs
  control.reset(q, base0);
  KinematicsData homeKin(robot);
  forwardKinematics(robot, homeKin, base0, q);
  computeMarkerPositions(robot, homeKin);
  const Eigen::Matrix3Xd homeMarkers = homeKin.markerPosition;
  Balancer balancer(robot, {});
  balancer.reset(q, base0);
  KinematicsData sampleKin(robot);
  DampingMatrix damping;

  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::Matrix3Xd targets =
      Eigen::Matrix3Xd::Constant(3, nm, std::numeric_limits<double>::quiet_NaN());
  std::vector<std::uint8_t> visible(static_cast<std::size_t>(nm), 0);
  out.jointMargin.assign(robot.upperBody.size(), std::numeric_limits<double>::infinity());
  std::vector<double> squaredError(static_cast<std::size_t>(nm), 0.0);
  std::vector<int> errorCount(static_cast<std::size_t>(nm), 0);

  const int ticks = static_cast<int>(std::floor(seq.durationSeconds() / options.dt));
  int frame = -1;
  for (int tick = 0; tick < ticks; ++tick) {
    const double t = tick * options.dt;
    const int f = std::min(seq.frameCount() - 1, static_cast<int>(std::floor(t * seq.rateHz)));
    const double engage =
        options.engageSeconds > 0.0 ? std::clamp(t / options.engageSeconds, 0.0, 1.0) : 1.0;
    const double blend = engage * engage * (3.0 - 2.0 * engage);
    const bool engaging = engage < 1.0;
    if (f != frame ||
        engaging) {  // a new capture frame: new targets (held until the next, like the stream)
      frame = f;
      for (int i = 0; i < nm; ++i) {
        const int k = setIndex[static_cast<std::size_t>(i)];
        const bool vis = seq.isVisible(f, k) && unit(rng) >= options.dropout;
        visible[static_cast<std::size_t>(i)] = vis ? 1 : 0;
        const Eigen::Vector3d person =
            vis ? out.retargeting.target(static_cast<std::size_t>(i), seq.position(f, k))
                : Eigen::Vector3d::Zero();
        targets.col(i) =
            vis ? Eigen::Vector3d(homeMarkers.col(i) + blend * (person - homeMarkers.col(i)))
                : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      }
    }
    if (tick % options.dampingPeriodTicks == 0) {  // the 50 ms thread
      const MarkerControlState& s = control.state();
      if (design.design(s.q, s.base, visible, options.control.dampingRatio,
                        options.control.floorOmega, static_cast<std::uint64_t>(tick), damping)) {
        control.setDamping(damping);
      }
    }
    const ControlStatus status = control.update(targets, visible, options.dt);
    if (status == ControlStatus::VelocityLimited) ++out.velocityLimitedTicks;
    if (status == ControlStatus::NoMarkers) ++out.noMarkerTicks;
    const MarkerControlState& s = control.state();
    for (int j : robot.upperBody) q[j] = s.q[j];
    Pose robotBase = s.base;
    if (options.balance) {
      const BalanceStatus bs = balancer.update(q, s.qdot, balanceRequestOf(s), options.dt);
      if (bs == BalanceStatus::RequestClamped) ++out.balanceClampedTicks;
      if (bs == BalanceStatus::BaseMotionDropped) ++out.balanceBaseDroppedTicks;
      if (bs == BalanceStatus::LegLimit || bs == BalanceStatus::LegSingular)
        ++out.balanceRefusedTicks;
      robotBase = balancer.base();
    }
    ++out.ticks;

    if (engaging) continue;  // no statistics while engaging
    const bool lastTickOfFrame =
        tick + 1 == ticks ||
        std::min(seq.frameCount() - 1,
                 static_cast<int>(std::floor((t + options.dt) * seq.rateHz))) != frame;
    if (!lastTickOfFrame) continue;
    ImitationSample sample;
    sample.time = t;
    sample.target = targets;
    forwardKinematics(robot, sampleKin, robotBase, q);
    computeMarkerPositions(robot, sampleKin);
    computeCenterOfMass(robot, sampleKin, false);
    sample.robot = sampleKin.markerPosition;
    sample.q = q;
    sample.cog = sampleKin.com;
    sample.cogTarget = balancer.cogTarget();
    for (int side = 0; side < 2; ++side) {
      const Pose& now = sampleKin.linkPose[static_cast<std::size_t>(
          robot.legs[static_cast<std::size_t>(side)].soleLink)];
      sample.soleDrift =
          std::max(sample.soleDrift, (now.p - balancer.sole(static_cast<Side>(side)).p).norm());
    }
    out.finite = out.finite && q.allFinite() && robotBase.p.allFinite();
    for (int i = 0; i < nm; ++i) {
      if (!visible[static_cast<std::size_t>(i)]) continue;
      squaredError[static_cast<std::size_t>(i)] +=
          (sample.robot.col(i) - sample.target.col(i)).squaredNorm();
      ++errorCount[static_cast<std::size_t>(i)];
    }
    for (std::size_t u = 0; u < robot.upperBody.size(); ++u) {
      const int j = robot.upperBody[u];
      const Coordinate& co = robot.coordinates[static_cast<std::size_t>(j)];
      out.jointMargin[u] = std::min({out.jointMargin[u], q[j] - co.lower, co.upper - q[j]});
    }
    if (options.balance) {
      out.worstCogDeviation = std::max(out.worstCogDeviation,
                                       (sample.cog.head<2>() - sample.cogTarget.head<2>()).norm());
      out.worstSoleDrift = std::max(out.worstSoleDrift, sample.soleDrift);
    }
    out.samples.push_back(std::move(sample));
  }
  for (int i = 0; i < nm; ++i) {
    const int n = errorCount[static_cast<std::size_t>(i)];
    out.markerRms.push_back(n == 0 ? std::numeric_limits<double>::quiet_NaN()
                                   : std::sqrt(squaredError[static_cast<std::size_t>(i)] / n));
  }
  return out;
}

}  // namespace mimetic
