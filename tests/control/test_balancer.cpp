// Lower-body balancing (sec. 3.2): feet fixed, COG over its target while the upper body moves,
// base orientation and height realized by the legs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "alloc_guard.hpp"
#include "mimetic/control/balancer.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

struct Stand {
  Eigen::VectorXd q, qdot;
  Pose base;
};
Stand standAtHome(const RobotModel& m) {
  Stand s{m.home, Eigen::VectorXd::Zero(m.nq()), {}};
  s.base = standingBasePose(m, s.q);
  return s;
}

TEST(Balancer, StandingPoseHasTheSolesOnTheGround) {
  const RobotModel& m = test::defaultRobot();
  const Stand s = standAtHome(m);
  Balancer b(m, {});
  b.reset(s.q, s.base);
  EXPECT_NEAR(b.sole(Side::Right).p.z(), 0.0, 1e-12);
  EXPECT_NEAR(b.sole(Side::Left).p.z(), 0.0, 1e-12);
  EXPECT_NEAR(b.sole(Side::Right).p.y() + b.sole(Side::Left).p.y(), 0.0, 1e-12);
  EXPECT_GT(b.standingHeight(), 0.7);
}

// Swing the arms (a big COG shift forward and sideways) and ask for a lean and a crouch: the
// soles never move and the COG projection stays on its target.
TEST(Balancer, KeepsTheFeetFixedAndTheCogOnTargetWhileTheUpperBodyMoves) {
  const RobotModel& m = test::defaultRobot();
  Stand s = standAtHome(m);
  Balancer b(m, {});
  b.reset(s.q, s.base);
  const Pose right0 = b.sole(Side::Right), left0 = b.sole(Side::Left);
  const int rs = m.coordinateIndex("r_shoulder_p"), ls = m.coordinateIndex("l_shoulder_p");
  const int waist = m.coordinateIndex("waist_y");
  double worstCog = 0.0, worstSole = 0.0;
  for (int tick = 0; tick < 2000; ++tick) {
    const double t = tick * test::kDt;
    // Arms up and forward at up to 1.6 rad/s, waist twisting.
    s.qdot.setZero();
    s.qdot[rs] = -0.8 * std::sin(2.0 * t) * 2.0;
    s.qdot[ls] = -0.6 * std::sin(1.5 * t) * 1.5;
    s.qdot[waist] = 0.4 * std::cos(t);
    for (int j : {rs, ls, waist}) s.q[j] += test::kDt * s.qdot[j];
    BalanceRequest r;
    const double pitch = 0.1 * std::sin(0.5 * t);
    r.baseOrientation = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
    r.baseAngularVelocity = Eigen::Vector3d(0, 0.05 * std::cos(0.5 * t), 0);
    r.baseHeight = b.standingHeight() - 0.08 * (1 - std::cos(t));
    r.baseHeightRate = -0.08 * std::sin(t);
    ASSERT_EQ(b.update(s.q, s.qdot, r, test::kDt), BalanceStatus::Ok) << tick;
    if (tick > 100)
      worstCog = std::max(worstCog, (b.cog().head<2>() - b.cogTarget().head<2>()).norm());
    KinematicsData kin(m);
    forwardKinematics(m, kin, b.base(), s.q);
    const Pose& r1 = kin.linkPose[static_cast<std::size_t>(m.legs[0].soleLink)];
    const Pose& l1 = kin.linkPose[static_cast<std::size_t>(m.legs[1].soleLink)];
    worstSole = std::max({worstSole, (r1.p - right0.p).norm(), (l1.p - left0.p).norm(),
                          (r1.R - right0.R).norm(), (l1.R - left0.R).norm()});
  }
  EXPECT_LT(worstCog, 0.01);
  EXPECT_LT(worstSole, 1e-6);
  std::printf("COG off its target by at most %.2f mm; soles moved at most %.1e\n", 1e3 * worstCog,
              worstSole);
}

TEST(Balancer, RealizesTheRequestedBaseOrientationAndHeight) {
  const RobotModel& m = test::defaultRobot();
  Stand s = standAtHome(m);
  Balancer b(m, {});
  b.reset(s.q, s.base);
  BalanceRequest r;
  r.baseOrientation = (Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  r.baseHeight = b.standingHeight() - 0.15;
  for (int tick = 0; tick < 1000; ++tick) b.update(s.q, s.qdot, r, test::kDt);
  EXPECT_LT(logSO3(r.baseOrientation * b.base().R.transpose()).norm(), 1e-4);
  EXPECT_NEAR(b.base().p.z(), r.baseHeight, 1e-4);
}

TEST(Balancer, ClampsAHeightTheLegsCannotReach) {
  const RobotModel& m = test::defaultRobot();
  Stand s = standAtHome(m);
  Balancer b(m, {});
  b.reset(s.q, s.base);
  BalanceRequest r;
  r.baseHeight = b.standingHeight() + 0.3;  // would need legs longer than straight
  BalanceStatus status = BalanceStatus::Ok;
  for (int tick = 0; tick < 500; ++tick) status = b.update(s.q, s.qdot, r, test::kDt);
  EXPECT_EQ(status, BalanceStatus::RequestClamped);
  EXPECT_LE(b.base().p.z(), b.standingHeight() + BalancerParams{}.maxHeightRise + 1e-6);
  EXPECT_TRUE(s.q.allFinite());
}

TEST(Balancer, ClampsABaseRotationTheFeetCannotFollow) {
  const RobotModel& m = test::defaultRobot();
  Stand s = standAtHome(m);
  Balancer b(m, {});
  b.reset(s.q, s.base);
  const Pose right0 = b.sole(Side::Right);
  BalanceRequest r;
  r.baseOrientation =
      Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // turn around
  r.baseHeight = b.standingHeight();
  BalanceStatus status = BalanceStatus::Ok;
  for (int tick = 0; tick < 1000; ++tick) status = b.update(s.q, s.qdot, r, test::kDt);
  EXPECT_EQ(status, BalanceStatus::RequestClamped);
  EXPECT_NEAR(logSO3(b.base().R).z(), BalancerParams{}.maxBaseRotation.z(), 1e-3);
  KinematicsData kin(m);
  forwardKinematics(m, kin, b.base(), s.q);
  EXPECT_LT((kin.linkPose[static_cast<std::size_t>(m.legs[0].soleLink)].p - right0.p).norm(), 1e-6);
  for (const Leg& leg : m.legs) {
    for (int c : leg.coordinates) {
      EXPECT_GE(s.q[c], m.coordinates[static_cast<std::size_t>(c)].lower);
      EXPECT_LE(s.q[c], m.coordinates[static_cast<std::size_t>(c)].upper);
    }
  }
}

// A hip whose yaw range is narrower than the base rotation the upper body asks for (JVRC-1's
// hips on a punching person): the base stops short of the limit, the COG keeps being
// compensated while the arms swing, no step is refused and no leg joint leaves its range.
TEST(Balancer, HoldsTheBaseMotionAtALegLimitAndKeepsBalancing) {
  RobotModel m = test::defaultRobot();
  const int hipYaw = m.coordinateIndex("r_hip_y");
  Coordinate& yaw = m.coordinates[static_cast<std::size_t>(hipYaw)];
  yaw.lower = m.home[hipYaw] - 0.15;
  yaw.upper = m.home[hipYaw] + 0.15;
  Stand s = standAtHome(m);
  Balancer b(m, {});
  b.reset(s.q, s.base);
  const int rs = m.coordinateIndex("r_shoulder_p");
  int held = 0;
  double worstCog = 0.0;
  for (int tick = 0; tick < 1500; ++tick) {
    const double t = tick * test::kDt;
    s.qdot.setZero();
    s.qdot[rs] = -1.6 * std::sin(2.0 * t);
    s.q[rs] += test::kDt * s.qdot[rs];
    BalanceRequest r;
    const double turn = 0.35 * std::sin(1.5 * t);  // within maxBaseRotation, beyond the hip
    r.baseOrientation = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    r.baseAngularVelocity = Eigen::Vector3d(0, 0, 0.525 * std::cos(1.5 * t));
    r.baseHeight = b.standingHeight();
    const BalanceStatus status = b.update(s.q, s.qdot, r, test::kDt);
    ASSERT_NE(status, BalanceStatus::LegLimit) << tick;
    held += status == BalanceStatus::BaseMotionDropped ? 1 : 0;
    ASSERT_GE(s.q[hipYaw], yaw.lower) << tick;
    ASSERT_LE(s.q[hipYaw], yaw.upper) << tick;
    if (tick > 100)
      worstCog = std::max(worstCog, (b.cog().head<2>() - b.cogTarget().head<2>()).norm());
  }
  EXPECT_GT(held, 0);  // the limit was reached, so the fallback was exercised
  EXPECT_LT(worstCog, 0.01);
  std::printf("base motion held on %d of 1500 ticks; COG within %.2f mm\n", held, 1e3 * worstCog);
}

TEST(Balancer, UpdateAllocatesNothing) {
  const RobotModel& m = test::defaultRobot();
  Stand s = standAtHome(m);
  Balancer b(m, {});
  b.reset(s.q, s.base);
  BalanceRequest r;
  r.baseHeight = b.standingHeight();
  test::AllocGuard guard;
  for (int tick = 0; tick < 100; ++tick) b.update(s.q, s.qdot, r, test::kDt);
  EXPECT_EQ(guard.allocations(), 0u);
}

// The COG after an update is computed from the legs alone (the rest rides with the base): it
// is the whole robot's COG at the balanced posture, whatever the base and the legs did.
TEST(Balancer, TheCogAfterAnUpdateIsTheWholeRobotsCogAtTheBalancedPosture) {
  const RobotModel& m = test::defaultRobot();
  Stand s = standAtHome(m);
  Balancer b(m, {});
  b.reset(s.q, s.base);
  const int rs = m.coordinateIndex("r_shoulder_p"), waist = m.coordinateIndex("waist_y");
  KinematicsData kin(m);
  double worst = 0.0;
  for (int tick = 0; tick < 300; ++tick) {
    s.qdot.setZero();
    s.qdot[rs] = -1.5;
    s.qdot[waist] = 0.6;
    for (int j : {rs, waist}) s.q[j] += test::kDt * s.qdot[j];
    BalanceRequest r;
    r.baseOrientation = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    r.baseHeight = b.standingHeight() - 0.05;
    b.update(s.q, s.qdot, r, test::kDt);
    forwardKinematics(m, kin, b.base(), s.q);
    computeCenterOfMass(m, kin, false);
    worst = std::max(worst, (b.cog() - kin.com).norm());
    for (const Leg& leg : m.legs) {
      const auto sole = static_cast<std::size_t>(leg.soleLink);
      worst = std::max(worst, (b.kinematics().linkPose[sole].p - kin.linkPose[sole].p).norm());
    }
  }
  EXPECT_LT(worst, 1e-12);
}

// Straight legs: the hip, knee and ankle pitch axes line up and cannot lower the base.
TEST(Balancer, StraightLegsAreASingularLegJacobian) {
  const RobotModel& m = test::defaultRobot();
  Eigen::VectorXd q = m.home;
  for (const Leg& leg : m.legs) {
    for (const int c : leg.coordinates) q[c] = 0.0;
  }
  Balancer b(m, {});
  b.reset(q, standingBasePose(m, q));
  EXPECT_EQ(b.update(q, Eigen::VectorXd::Zero(m.nq()), BalanceRequest{}, test::kDt),
            BalanceStatus::LegSingular);
  Eigen::VectorXd bent = m.home;
  b.reset(bent, standingBasePose(m, bent));
  BalanceRequest r;
  r.baseHeight = b.standingHeight();
  EXPECT_NE(b.update(bent, Eigen::VectorXd::Zero(m.nq()), r, test::kDt),
            BalanceStatus::LegSingular);
}

}  // namespace
}  // namespace mimetic
