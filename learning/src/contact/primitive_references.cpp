#include "mimetic/learning/contact/primitive_references.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mimetic/control/balancer.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/marker_damping.hpp"
#include "mimetic/learning/imitation/imitation.hpp"
#include "mimetic/learning/interaction/active_involvement.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "person_geometry.hpp"

namespace mimetic {

namespace {

using contact_detail::palmAt;
using mocap::Motion;

constexpr double kDt = 0.002;
constexpr int kDampingPeriod = 25;  // the 50 ms thread
// A palm slower than this fraction of its path's top speed is holding still.
constexpr double kHoldSpeedFraction = 0.15;

// The robot's targets: the demonstration retargeted (sec. 3.1).
mocap::MarkerSequence retargeted(const mocap::MarkerSequence& demo, const mocap::MarkerSet& set,
                                 const RobotModel& robot, const Pose& base0,
                                 const Eigen::VectorXd& q0) {
  const MarkerRetargeting map = calibrateRetargeting(demo, set, robot, base0, q0, 0);
  const int nm = static_cast<int>(robot.markers.size());
  mocap::MarkerSequence out;
  out.rateHz = demo.rateHz;
  for (const MarkerPoint& m : robot.markers) out.labels.push_back(m.name);
  out.resize(demo.frameCount(), nm);
  for (int i = 0; i < nm; ++i) {
    const int k = set.index(robot.markers[static_cast<std::size_t>(i)].name);
    if (k < 0) {
      throw std::invalid_argument("robot marker '" +
                                  robot.markers[static_cast<std::size_t>(i)].name +
                                  "' is not in marker set '" + set.name + "'");
    }
    for (int f = 0; f < demo.frameCount(); ++f) {
      if (demo.isVisible(f, k))
        out.set(f, i, map.target(static_cast<std::size_t>(i), demo.position(f, k)));
    }
  }
  return out;
}

// Where the robot's palms go when it only follows `targets` (no partner), per frame.
std::array<std::vector<Eigen::Vector3d>, 2> freePalms(const RobotModel& robot,
                                                      const mocap::MarkerSequence& targets,
                                                      const ContactMotionParams& params,
                                                      const Pose& base0,
                                                      const Eigen::VectorXd& q0) {
  ContactMotionController controller(robot, params);
  controller.reset(q0, base0);
  MarkerDampingDesign damping(controller.markerController());
  DampingMatrix designed;
  KinematicsData kin(robot);
  const int nm = static_cast<int>(robot.markers.size());
  Eigen::Matrix3Xd goal(3, nm);
  std::vector<std::uint8_t> visible(static_cast<std::size_t>(nm), 1);
  ContactInputs in;
  for (int side = 0; side < 2; ++side) {
    in.measured[static_cast<std::size_t>(side)] =
        controller.externalTorque().gravityLoad(static_cast<Side>(side), q0, base0);
    controller.externalTorque().setBias(static_cast<Side>(side),
                                        in.measured[static_cast<std::size_t>(side)], q0, base0);
  }
  std::array<std::vector<Eigen::Vector3d>, 2> palms;
  const int perFrame = static_cast<int>(std::lround(1.0 / (targets.rateHz * kDt)));
  int tick = 0;
  for (int f = 0; f < targets.frameCount(); ++f) {
    for (int i = 0; i < nm; ++i) {
      visible[static_cast<std::size_t>(i)] = targets.isVisible(f, i) ? 1 : 0;
      if (targets.isVisible(f, i)) goal.col(i) = targets.position(f, i);
    }
    forwardKinematics(robot, kin, controller.equilibrium().base, controller.commanded());
    for (int side = 0; side < 2; ++side) {
      palms[static_cast<std::size_t>(side)].push_back(
          kin.linkPose[static_cast<std::size_t>(robot.hands[static_cast<std::size_t>(side)].link)]
              .p);
    }
    for (int k = 0; k < perFrame; ++k, ++tick) {
      if (tick % kDampingPeriod == 0) {
        const MarkerControlState& s = controller.equilibrium();
        if (damping.design(s.q, s.base, visible, params.control.dampingRatio,
                           params.control.floorOmega, static_cast<std::uint64_t>(tick), designed)) {
          controller.markerController().setDamping(designed);
        }
      }
      controller.step(goal, visible, in, kDt);
    }
  }
  return palms;
}

}  // namespace

int meetingFrame(const std::vector<Eigen::Vector3d>& path, double rateHz) {
  const int n = static_cast<int>(path.size());
  if (n < 3) return 0;
  const auto at = [&](int f) -> const Eigen::Vector3d& {
    return path[static_cast<std::size_t>(f)];
  };
  std::vector<double> speed(static_cast<std::size_t>(n), 0.0);
  double fastest = 0.0, farthest = 0.0;
  int farthestFrame = 0;
  for (int f = 1; f + 1 < n; ++f) {
    speed[static_cast<std::size_t>(f)] = 0.5 * rateHz * (at(f + 1) - at(f - 1)).norm();
    fastest = std::max(fastest, speed[static_cast<std::size_t>(f)]);
  }
  for (int f = 0; f < n; ++f) {
    const double d = (at(f) - at(0)).norm();
    if (d > farthest) {
      farthest = d;
      farthestFrame = f;
    }
  }
  const auto holding = [&](int f) {
    return (at(f) - at(0)).norm() > 0.5 * farthest &&
           speed[static_cast<std::size_t>(f)] < kHoldSpeedFraction * fastest;
  };
  int last = n - 2;
  while (last > 0 && !holding(last)) --last;
  if (last <= 0) return farthestFrame;
  int first = last;
  while (first > 1 && holding(first - 1)) --first;
  return (first + last) / 2;
}

void PrimitiveReference::targetsAt(double t, Eigen::Ref<Eigen::Matrix3Xd> out,
                                   std::span<std::uint8_t> visible) const noexcept {
  const int f = std::clamp(static_cast<int>(t * rateHz), 0, targets.frameCount() - 1);
  for (int i = 0; i < targets.markerCount() && i < out.cols(); ++i) {
    const bool vis = targets.isVisible(f, i);
    visible[static_cast<std::size_t>(i)] = vis ? 1 : 0;
    if (vis) out.col(i) = targets.position(f, i);
  }
}

double PrimitiveReference::expectedDistance(Side side, double t) const noexcept {
  const std::vector<double>& d = expected[static_cast<std::size_t>(side)];
  if (d.empty()) return 1e9;
  const double f = std::clamp(t * rateHz, 0.0, static_cast<double>(d.size() - 1));
  const auto f0 = static_cast<std::size_t>(std::floor(f));
  const std::size_t f1 = std::min(f0 + 1, d.size() - 1);
  const double u = f - static_cast<double>(f0);
  return (1.0 - u) * d[f0] + u * d[f1];
}

PrimitiveReferences buildPrimitiveReferences(const RobotModel& robot, const mocap::MarkerSet& set,
                                             const PrimitiveReferenceOptions& options) {
  const Eigen::VectorXd q0 = robot.homePosture();
  const Pose base0 = standingBasePose(robot, q0);
  Pose turn;  // a person's recording faces +x at the origin; the partner faces the robot
  turn.R = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  PrimitiveReferences out;
  for (Motion m : mocap::interactionMotions()) {
    PrimitiveReference r;
    r.motion = m;
    r.targets =
        retargeted(interaction::cleanPerformance(m, options.robotSeed, set), set, robot, base0, q0);
    r.rateHz = r.targets.rateHz;
    r.partnerPlace = turn;
    r.partnerPlace.p = Eigen::Vector3d(1.6, 0.0, 0.0);  // no contact: a step away
    const interaction::Correspondence c = interaction::simulatedMeeting(m);
    if (c == interaction::Correspondence::None) {
      out.primitives.push_back(std::move(r));
      continue;
    }
    const auto palms = freePalms(robot, r.targets, options.contact, base0, q0);
    const mocap::MarkerSequence partner =
        interaction::cleanPerformance(interaction::cooperativeAnswer(m), options.partnerSeed, set);
    // Which robot hands meet which of the partner's: both for the two-handed (opposite)
    // interactions, else the robot hand that reaches farthest with the partner's same hand.
    const auto reachOf = [](const std::vector<Eigen::Vector3d>& path) {
      double most = 0.0;
      for (const Eigen::Vector3d& p : path) most = std::max(most, (p - path.front()).norm());
      return most;
    };
    const double rightReach = reachOf(palms[0]);
    const double leftReach = reachOf(palms[1]);
    const bool both = c == interaction::Correspondence::Opposite;
    if (both) {
      r.partnerHand = {1, 0};
    } else if (rightReach >= leftReach) {
      r.partnerHand = {0, -1};
    } else {
      r.partnerHand = {-1, 1};
    }
    // The meeting: where the robot's meeting hands (their midpoint) and the partner's hold.
    // midpointPath(frames, palm): per frame, the middle of palm(side, frame) over the meeting
    // sides (the robot's own hand on that side, or the partner's hand it meets).
    const auto midpointPath = [&](int frames, const auto& palm) {
      std::vector<Eigen::Vector3d> path;
      for (int f = 0; f < frames; ++f) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        int n = 0;
        for (int side = 0; side < 2; ++side) {
          if (r.partnerHand[static_cast<std::size_t>(side)] < 0) continue;
          p += palm(side, f);
          ++n;
        }
        path.push_back(p / n);
      }
      return path;
    };
    const std::vector<Eigen::Vector3d> robotPath =
        midpointPath(static_cast<int>(palms[0].size()), [&](int side, int f) {
          return palms[static_cast<std::size_t>(side)][static_cast<std::size_t>(f)];
        });
    const int robotPeak = meetingFrame(robotPath, r.rateHz);
    const std::vector<Eigen::Vector3d> partnerPath =
        midpointPath(partner.frameCount(), [&](int side, int f) {
          const int h = r.partnerHand[static_cast<std::size_t>(side)];
          return contact_detail::personPalm(partner, set, f, h == 0);
        });
    const int partnerPeak = meetingFrame(partnerPath, partner.rateHz);
    // Place it so the meeting palms touch at the meeting frames, the partner in front.
    const Eigen::Vector3d& robotMeet = robotPath[static_cast<std::size_t>(robotPeak)];
    r.partnerMeetingPalm = robotMeet + options.contact.contactRadius * Eigen::Vector3d::UnitX();
    r.partnerPlace.p =
        r.partnerMeetingPalm - turn.R * partnerPath[static_cast<std::size_t>(partnerPeak)];
    const mocap::MarkerSequence placed = contact_detail::transformed(partner, r.partnerPlace);
    const double shift = partnerPeak / partner.rateHz - robotPeak / r.rateHz;
    r.partnerTimeShift = shift;
    r.contactTime = robotPeak / r.rateHz;
    for (int side = 0; side < 2; ++side) {
      const int h = r.partnerHand[static_cast<std::size_t>(side)];
      if (h < 0) continue;
      auto& d = r.expected[static_cast<std::size_t>(side)];
      const auto& path = palms[static_cast<std::size_t>(side)];
      for (int f = 0; f < static_cast<int>(path.size()); ++f) {
        const double t = f / r.rateHz + shift;
        d.push_back((path[static_cast<std::size_t>(f)] - palmAt(placed, set, t, h == 0)).norm());
        r.closestExpected = std::min(r.closestExpected, d.back());
      }
    }
    out.primitives.push_back(std::move(r));
  }
  return out;
}

}  // namespace mimetic
