// Hand-spring reshaping (sec. 5.2): the weight delta_k of the expected distance, the control law
// that replaces eq. 3 (equal to eq. 3 as delta -> 0, bringing the hand to the partner's as
// delta -> 1 while the other markers keep the pose), smooth activation, no allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "alloc_guard.hpp"
#include "mimetic/control/marker_controller.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

struct Scene {
  Eigen::Matrix3Xd targets;
  std::vector<std::uint8_t> visible;
  Pose base;
  Eigen::Vector3d rightHand;  // hinge point of the right hand at home
};

Scene homeScene() {
  const RobotModel& m = test::defaultRobot();
  Scene s;
  KinematicsData kin(m);
  forwardKinematics(m, kin, s.base, m.home);
  computeMarkerPositions(m, kin);
  s.targets = kin.markerPosition;
  s.visible.assign(m.markers.size(), 1);
  s.rightHand = kin.linkPose[static_cast<std::size_t>(m.hands[0].link)].p;
  return s;
}

Eigen::Vector3d rightHinge(const MarkerController& c) {
  KinematicsData kin(c.model());
  forwardKinematics(c.model(), kin, c.state().base, c.state().q);
  return kin.linkPose[static_cast<std::size_t>(c.model().hands[0].link)].p;
}

TEST(HandSpring, WeightFollowsTheExpectedDistance) {
  EXPECT_EQ(handSpringWeight(0.05), 1.0);
  EXPECT_EQ(handSpringWeight(0.20), 1.0);
  EXPECT_NEAR(handSpringWeight(0.275), 0.5, 1e-12);
  EXPECT_EQ(handSpringWeight(0.35), 0.0);
  EXPECT_EQ(handSpringWeight(0.60), 0.0);
  EXPECT_EQ(handSpringWeight(std::nan("")), 0.0);  // no expected distance: no hand spring
  EXPECT_NEAR(handSpringWeight(0.3, 0.1, 0.5), 0.5, 1e-12);
}

TEST(HandSpring, HandMarkersAreTheWristAndHandMarkers) {
  const RobotModel& m = test::defaultRobot();
  for (const Hand& h : m.hands) {
    ASSERT_EQ(h.handMarkers.size(), 3u);  // config: wrist a, wrist b, back of the hand
    EXPECT_EQ(h.handMarkers.front(), h.wristMarker);
  }
}

// As delta -> 0 the law is eq. 3 again (wrist markers included, although they sit on the
// forearm): switching the hand spring on cannot jerk the arm.
TEST(HandSpring, VanishingDeltaIsTheMarkerControlOfEquationThree) {
  const RobotModel& m = test::defaultRobot();
  Scene s = homeScene();
  s.targets.colwise() += Eigen::Vector3d(0.05, -0.03, 0.08);  // pull everything somewhere
  MarkerController plain(m, {}), reshaped(m, {});
  plain.reset(m.home, s.base);
  reshaped.reset(m.home, s.base);
  std::array<HandSpringCommand, 2> hands{};
  hands[0] = {1e-12, s.rightHand + Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d::Zero(), true};
  for (int k = 0; k < 300; ++k) {
    plain.update(s.targets, s.visible, test::kDt);
    reshaped.update(s.targets, s.visible, test::kDt, hands);
  }
  EXPECT_LT((plain.state().q - reshaped.state().q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((plain.state().base.p - reshaped.state().base.p).norm(), 1e-9);
}

TEST(HandSpring, FullDeltaBringsTheHandToThePartnersHand) {
  const RobotModel& m = test::defaultRobot();
  const Scene s = homeScene();
  const Eigen::Vector3d partner = s.rightHand + Eigen::Vector3d(0.10, -0.05, 0.08);
  for (double delta : {0.0, 1.0}) {
    MarkerController c(m, {});
    c.reset(m.home, s.base);
    std::array<HandSpringCommand, 2> hands{};
    hands[0] = {delta, partner, Eigen::Vector3d::Zero(), true};
    for (int k = 0; k < 1500; ++k) c.update(s.targets, s.visible, test::kDt, hands);
    const Eigen::Vector3d hinge = rightHinge(c);
    std::printf("delta %.0f: right hand %.1f mm from the partner's, %.1f mm from home\n", delta,
                1e3 * (hinge - partner).norm(), 1e3 * (hinge - s.rightHand).norm());
    if (delta == 0.0) {
      EXPECT_LT((hinge - s.rightHand).norm(), 0.005);  // the markers hold it at home
    } else {
      EXPECT_LT((hinge - partner).norm(), 0.02);  // the hand spring took over the position
    }
  }
}

// delta rises over 0.3 s as the expected distance falls from d_free to d_min: the joint rates
// change smoothly (no jump at activation) and never need the velocity limiter; an abrupt switch
// jerks harder.
TEST(HandSpring, GradualActivationHasNoJump) {
  const RobotModel& m = test::defaultRobot();
  const Scene s = homeScene();
  const Eigen::Vector3d partner = s.rightHand + Eigen::Vector3d(0.06, 0.0, 0.05);
  auto worstRateChange = [&](bool gradual) {
    MarkerController c(m, {});
    c.reset(m.home, s.base);
    double worst = 0.0;
    Eigen::VectorXd previous = c.state().qdot;
    for (int k = 0; k < 600; ++k) {
      const double t = k * test::kDt;
      const double distance =
          gradual ? 0.35 - 0.15 * std::clamp((t - 0.2) / 0.3, 0.0, 1.0) : (t < 0.2 ? 0.40 : 0.10);
      std::array<HandSpringCommand, 2> hands{};
      hands[0] = {handSpringWeight(distance), partner, Eigen::Vector3d::Zero(), true};
      const ControlStatus st = c.update(s.targets, s.visible, test::kDt, hands);
      if (gradual) {
        EXPECT_NE(st, ControlStatus::VelocityLimited) << "tick " << k;
      }
      worst = std::max(worst, (c.state().qdot - previous).cwiseAbs().maxCoeff());
      previous = c.state().qdot;
    }
    return worst;
  };
  const double gradual = worstRateChange(true), abrupt = worstRateChange(false);
  std::printf("largest joint-rate change per tick: gradual %.4f, abrupt %.4f rad/s\n", gradual,
              abrupt);
  EXPECT_LT(gradual, 0.5 * abrupt);
}

// A hand spring many times stiffer than the hand's markers, pulling the hand towards a partner
// out of reach: the arm stretches into its joint-limit zones and must settle there. Integrated
// explicitly, the hand spring and the limit repulsion both rang at the Nyquist rate (joints
// flipping between their velocity bounds every tick, the hand held 1-3 cm short of the
// partner's); the implicit hand spring and the linearly implicit repulsion settle.
TEST(HandSpring, StiffHandSpringIntoTheJointLimitsSettles) {
  const RobotModel& m = test::defaultRobot();
  const Scene s = homeScene();
  MarkerControllerParams p;
  p.handSpringStiffness = 200000.0;
  for (const Eigen::Vector3d& offset :
       {Eigen::Vector3d(0.08, -0.04, 0.06), Eigen::Vector3d(0.45, -0.10, 0.55)}) {
    MarkerController c(m, p);
    c.reset(m.home, s.base);
    std::array<HandSpringCommand, 2> hands{};
    hands[0] = {1.0, s.rightHand + offset, Eigen::Vector3d::Zero(), true};
    double worstRate = 0.0;
    int limited = 0;
    for (int k = 0; k < 1500; ++k) {
      const ControlStatus st = c.update(s.targets, s.visible, test::kDt, hands);
      if (k < 1250) continue;  // the last 0.5 s: settled
      limited += st == ControlStatus::VelocityLimited ? 1 : 0;
      worstRate = std::max(worstRate, c.state().qdot.cwiseAbs().maxCoeff());
    }
    const double gap = (rightHinge(c) - (s.rightHand + offset)).norm();
    std::printf(
        "hand spring 200 kN/m, partner %.2f m away: settled %.1f mm from it, worst "
        "joint rate %.4f rad/s, %d velocity-limited ticks\n",
        offset.norm(), 1e3 * gap, worstRate, limited);
    EXPECT_EQ(limited, 0);
    EXPECT_LT(worstRate, 0.05);
    if (offset.norm() < 0.2) {
      EXPECT_LT(gap, 0.003);  // within reach: it gets there
    }
  }
}

// The approach guard: the hand spring pulls the hand onto the partner's palm point; with the
// guard the hand closes no faster than guardGain (d - stop) and stops at the stop distance,
// without it the hand runs into the palm.
TEST(HandSpring, ApproachGuardBoundsTheClosingSpeed) {
  const RobotModel& m = test::defaultRobot();
  const Scene s = homeScene();
  const Eigen::Vector3d partner = s.rightHand + Eigen::Vector3d(0.12, -0.04, 0.08);
  const double stop = 0.03;
  MarkerControllerParams p;
  p.handSpringStiffness = 48000.0;
  for (bool guard : {true, false}) {
    MarkerController c(m, p);
    c.reset(m.home, s.base);
    double closest = 1e9, worstExcess = -1e9, previous = (s.rightHand - partner).norm();
    for (int k = 0; k < 1000; ++k) {
      std::array<HandSpringCommand, 2> hands{};
      hands[0] = {1.0, partner, Eigen::Vector3d::Zero(), true};
      hands[0].guard = guard;
      hands[0].partner = partner;
      hands[0].stopDistance = stop;
      const double d = (rightHinge(c) - partner).norm();
      c.update(s.targets, s.visible, test::kDt, hands);
      const double now = (rightHinge(c) - partner).norm();
      if (k > 0 && d < p.guardRange) {
        worstExcess =
            std::max(worstExcess, (previous - now) / test::kDt - p.guardGain * (d - stop));
      }
      previous = now;
      closest = std::min(closest, now);
    }
    std::printf(
        "guard %s: closest %.1f mm (stop %.0f mm), closing speed above the bound by "
        "at most %.3f m/s\n",
        guard ? "on" : "off", 1e3 * closest, 1e3 * stop, worstExcess);
    if (guard) {
      EXPECT_GT(closest, stop - 0.001);
      EXPECT_LT(closest, stop + 0.002);  // it does get there
      // The bound holds to first order (the hand moves on an arc within a tick): measured
      // 0.027 m/s at most.
      EXPECT_LT(worstExcess, 0.05);
    } else {
      EXPECT_LT(closest, stop - 0.02);  // the spring alone pulls the hand into the palm
    }
  }
}

// The guard also keeps the hand from being run into: with no hand spring (delta = 0) a
// partner's hand sweeping at 1 m/s through where the robot's hand is makes the robot's hand
// give way, so the two stay about the stop distance apart.
TEST(HandSpring, ApproachGuardBacksAwayFromAPartnerMovingIn) {
  const RobotModel& m = test::defaultRobot();
  const Scene s = homeScene();
  const Eigen::Vector3d velocity(-1.0, 0.0, 0.0);
  const double stop = 0.05;
  for (bool guard : {true, false}) {
    MarkerController c(m, {});
    c.reset(m.home, s.base);
    double closest = 1e9;
    for (int k = 0; k < 200; ++k) {  // 0.4 s: from 0.15 m in front to 0.25 m through
      const Eigen::Vector3d partner =
          s.rightHand + Eigen::Vector3d(0.15, 0, 0) + k * test::kDt * velocity;
      std::array<HandSpringCommand, 2> hands{};
      hands[0].valid = true;
      hands[0].guard = guard;
      hands[0].partner = partner;
      hands[0].partnerVelocity = velocity;
      hands[0].stopDistance = stop;
      c.update(s.targets, s.visible, test::kDt, hands);
      closest = std::min(closest, (rightHinge(c) - partner - test::kDt * velocity).norm());
    }
    std::printf("partner's hand sweeping in at 1 m/s, guard %s: closest %.1f mm (stop %.0f mm)\n",
                guard ? "on" : "off", 1e3 * closest, 1e3 * stop);
    if (guard) {
      EXPECT_GT(closest, stop - 0.01);
    } else {
      EXPECT_LT(closest, 0.01);  // the markers hold the hand in its path
    }
  }
}

// The wrist spring (beyond the paper): with the hand spring holding the palm point on the
// partner's, the wrist marker is pulled to a target that turns the forearm 35 degrees about the
// palm. Without it the reference's marker springs keep the hand's orientation and the wrist
// stays where they put it; with it the wrist gets there while the palm stays, and it settles
// (an explicit stiff spring would ring at the Nyquist rate).
TEST(HandSpring, WristSpringTurnsTheHandAboutThePalm) {
  const RobotModel& m = test::defaultRobot();
  const Scene s = homeScene();
  KinematicsData kin(m);
  forwardKinematics(m, kin, s.base, m.home);
  computeMarkerPositions(m, kin);
  const int wristMarker = m.hands[0].wristMarker;
  const Eigen::Vector3d palm = s.rightHand + Eigen::Vector3d(0.08, -0.04, 0.06);
  const Eigen::Vector3d arm = kin.markerPosition.col(wristMarker) - s.rightHand;
  const Eigen::Vector3d wristTarget =
      palm + Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()).toRotationMatrix() * arm;
  MarkerControllerParams p;
  p.handSpringStiffness = 48000.0;
  p.wristSpringStiffness = 8000.0;  // the contact experiment's (contactMarkerControl)
  std::array<double, 2> wristGap{}, palmGap{};
  for (bool wrist : {false, true}) {
    MarkerController c(m, p);
    c.reset(m.home, s.base);
    std::array<HandSpringCommand, 2> hands{};
    hands[0] = {1.0, palm, Eigen::Vector3d::Zero(), true};
    hands[0].wristValid = wrist;
    hands[0].wristTarget = wristTarget;
    int limited = 0;
    double worstRate = 0.0;
    for (int k = 0; k < 1500; ++k) {
      const ControlStatus st = c.update(s.targets, s.visible, test::kDt, hands);
      if (k < 1250) continue;  // the last 0.5 s: settled
      limited += st == ControlStatus::VelocityLimited ? 1 : 0;
      worstRate = std::max(worstRate, c.state().qdot.cwiseAbs().maxCoeff());
    }
    const auto w = static_cast<std::size_t>(wrist);
    forwardKinematics(m, kin, c.state().base, c.state().q);
    computeMarkerPositions(m, kin);
    wristGap[w] = (kin.markerPosition.col(wristMarker) - wristTarget).norm();
    palmGap[w] = (rightHinge(c) - palm).norm();
    std::printf(
        "wrist spring %s: wrist marker %.1f mm from its target, palm %.1f mm from the "
        "partner's; settled: worst joint rate %.4f rad/s, %d velocity-limited ticks\n",
        wrist ? "on" : "off", 1e3 * wristGap[w], 1e3 * palmGap[w], worstRate, limited);
    EXPECT_EQ(limited, 0);
    EXPECT_LT(worstRate, 0.05);
    EXPECT_LT(palmGap[w], 0.01);  // the hand spring keeps the palm point either way
  }
  EXPECT_GT(wristGap[0], 0.04);  // without it, the reference's orientation
  EXPECT_LT(wristGap[1], 0.5 * wristGap[0]);
}

// The hand spring's pull saturates at handSpringMaxExtension, as the markers' springs do at
// maxSpringExtension: a stiff hand spring towards a palm out of reach pushed the hand along the
// straight arm, where only the wrist can give, and in the 17-minute experiment swung the wrist
// between its joint limits (contactMarkerControl bounds it at 1.5 cm). Partners 0.1 and 0.3 m
// away in the same direction pull alike once both are beyond the bound, unlike without it.
TEST(HandSpring, PullSaturatesAtTheMaximumExtension) {
  const RobotModel& m = test::defaultRobot();
  const Scene s = homeScene();
  const Eigen::Vector3d towards = Eigen::Vector3d(0.6, -0.2, 0.5).normalized();
  for (double maxExtension : {0.5, 0.015}) {
    MarkerControllerParams p;
    p.handSpringStiffness = 48000.0;
    p.handSpringMaxExtension = maxExtension;
    std::array<Eigen::VectorXd, 2> qdot;
    for (std::size_t far = 0; far < 2; ++far) {
      MarkerController c(m, p);
      c.reset(m.home, s.base);
      std::array<HandSpringCommand, 2> hands{};
      hands[0] = {1.0, s.rightHand + (far == 0 ? 0.1 : 0.3) * towards, Eigen::Vector3d::Zero(),
                  true};
      c.update(s.targets, s.visible, test::kDt, hands);
      qdot[far] = c.state().qdot;
    }
    const double change = (qdot[1] - qdot[0]).norm() / qdot[0].norm();
    std::printf("pull bounded at %.3f m: the 0.3 m partner's first step differs by %.1f %%\n",
                maxExtension, 100.0 * change);
    if (maxExtension < 0.1) {
      EXPECT_LT(change, 1e-9);
    } else {
      EXPECT_GT(change, 0.2);  // 31 %: the implicit step damps the difference
    }
  }
}

TEST(HandSpring, UpdateWithHandSpringsAllocatesNothing) {
  const RobotModel& m = test::defaultRobot();
  const Scene s = homeScene();
  MarkerControllerParams p;
  p.wristSpringStiffness = 8000.0;  // and the wrist spring
  MarkerController c(m, p);
  c.reset(m.home, s.base);
  std::array<HandSpringCommand, 2> hands{};
  hands[0] = {0.6, s.rightHand + Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(), true};
  hands[1] = {1.0, s.rightHand + Eigen::Vector3d(0.1, 0.4, 0), Eigen::Vector3d::Zero(), true};
  for (HandSpringCommand& h : hands) {  // and the approach guard, active at 0.1 m
    h.guard = true;
    h.partner = h.target;
    h.partnerVelocity = Eigen::Vector3d(-0.5, 0, 0);
    h.stopDistance = 0.03;
    h.wristValid = true;
    h.wristTarget = h.target + Eigen::Vector3d(0.02, 0.0, -0.1);
  }
  c.update(s.targets, s.visible, test::kDt, hands);
  test::AllocGuard g;
  for (int k = 0; k < 50; ++k) c.update(s.targets, s.visible, test::kDt, hands);
  EXPECT_EQ(g.allocations(), 0u);
}

}  // namespace
}  // namespace mimetic
