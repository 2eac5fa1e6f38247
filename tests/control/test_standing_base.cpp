// The legs' odometry (standing_base.hpp): at the stance it is standingBasePose(); when the
// balancer turns and lowers the base through the legs (sec. 3.2), the measured legs alone say
// where the base went; a robot without legs keeps its stance; the update allocates nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "mimetic/control/balancer.hpp"
#include "mimetic/control/standing_base.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return logSO3(a.transpose() * b).norm();
}

TEST(StandingBase, AtTheStanceItIsTheStandingBasePose) {
  const RobotModel& m = test::defaultRobot();
  StandingBase s(m, m.home);
  s.update(m.home);
  const Pose expected = standingBasePose(m, m.home);
  EXPECT_LT((s.pose().p - expected.p).norm(), 1e-12);
  EXPECT_LT(rotationAngle(s.pose().R, expected.R), 1e-9);
  EXPECT_LT((s.pose() * s.inverse()).p.norm(), 1e-12);
}

// The balancer lowers the base 6 cm and turns it 0.2 rad in yaw and 0.1 rad in pitch; its legs
// alone put the base where the balancer says it is.
TEST(StandingBase, TheLegsSayWhereTheBalancerPutTheBase) {
  const RobotModel& m = test::defaultRobot();
  Eigen::VectorXd q = m.home;
  const Eigen::VectorXd qdot = Eigen::VectorXd::Zero(m.nq());
  Balancer b(m, {});
  b.reset(q, standingBasePose(m, q));
  BalanceRequest r;
  r.baseOrientation = (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()))
                          .toRotationMatrix();
  r.baseHeight = b.standingHeight() - 0.06;
  for (int tick = 0; tick < 1000; ++tick) b.update(q, qdot, r, 0.002);
  ASSERT_LT(rotationAngle(b.base().R, r.baseOrientation), 0.01);  // the balancer got there
  StandingBase s(m, m.home);
  s.update(q);
  std::printf("  base from the legs: %.2e m, %.2e rad from the balancer's\n",
              (s.pose().p - b.base().p).norm(), rotationAngle(s.pose().R, b.base().R));
  EXPECT_LT((s.pose().p - b.base().p).norm(), 1e-6);
  EXPECT_LT(rotationAngle(s.pose().R, b.base().R), 1e-6);
  EXPECT_GT((s.pose().p - s.stance().p).norm(), 0.05);  // it did move
}

TEST(StandingBase, ARobotWithoutLegsKeepsItsStance) {
  RobotModel m = test::defaultRobot();
  m.legs[0].soleLink = -1;
  Eigen::VectorXd q = m.home;
  q.setConstant(0.3);
  StandingBase s(m, m.home);
  s.update(q);
  EXPECT_LT((s.pose().p - s.stance().p).norm(), 1e-12);
  EXPECT_LT(s.stance().p.norm(), 1e-12);  // standing nowhere: the base at the origin
}

TEST(StandingBase, TheUpdateAllocatesNothing) {
  const RobotModel& m = test::defaultRobot();
  StandingBase s(m, m.home);
  s.update(m.home);
  test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) s.update(m.home);
  EXPECT_EQ(guard.allocations(), 0U);
}

}  // namespace
}  // namespace mimetic
