// External joint torques from the wrist F/T sensors (sec. 5.1): bias and hand gravity removed at
// any posture, a contact force mapped through J^T (checked by virtual work on finite differences
// of the kinematics), the hand's inertial wrench compensated when switched on (and what it costs
// when off), bad readings rejected with a decaying last value, no allocation.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "alloc_guard.hpp"
#include "mimetic/control/external_torque.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

Eigen::VectorXd randomUpperBody(std::mt19937& rng) {
  const RobotModel& m = test::defaultRobot();
  Eigen::VectorXd q = m.home;
  std::uniform_real_distribution<double> u(0.2, 0.8);
  for (int c : m.upperBody) {
    const Coordinate& co = m.coordinates[static_cast<std::size_t>(c)];
    q[c] = co.lower + (co.upper - co.lower) * u(rng);
  }
  return q;
}

Pose sensorPose(const Eigen::VectorXd& q, Side side) {
  const RobotModel& m = test::defaultRobot();
  KinematicsData kin(m);
  forwardKinematics(m, kin, Pose::identity(), q);
  return kin.linkPose[static_cast<std::size_t>(m.hands[static_cast<std::size_t>(side)].sensorLink)];
}

TEST(ExternalTorque, BiasAndHandGravityLeaveNothingAtAnyPosture) {
  const RobotModel& m = test::defaultRobot();
  ExternalTorqueEstimator e(m, {});
  const WristWrench offset{Eigen::Vector3d(1.5, -2.0, 0.7), Eigen::Vector3d(0.05, 0.02, -0.1)};
  for (Side side : {Side::Right, Side::Left}) {
    WristWrench tare = e.gravityLoad(side, m.home, Pose::identity());
    tare.force += offset.force;
    tare.torque += offset.torque;
    e.setBias(side, tare, m.home, Pose::identity());
    EXPECT_LT((e.bias(side).force - offset.force).norm(), 1e-12);
  }
  std::mt19937 rng(4);
  Eigen::VectorXd tau(m.nq());
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = randomUpperBody(rng);
    std::array<WristWrench, 2> measured;
    for (Side side : {Side::Right, Side::Left}) {
      WristWrench w = e.gravityLoad(side, q, Pose::identity());
      w.force += offset.force;
      w.torque += offset.torque;
      measured[static_cast<std::size_t>(side)] = w;
    }
    EXPECT_EQ(e.update(measured, q, Pose::identity(), test::kDt, tau), ExternalTorqueStatus::Ok);
    EXPECT_LT(tau.cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
  // The hand hangs: a real load the compensation removed.
  EXPECT_GT(e.gravityLoad(Side::Right, m.home, Pose::identity()).force.norm(), 7.0);
}

// A world force F pushing at the right sensor's origin does virtual work F . dp/dq_j per joint.
TEST(ExternalTorque, ContactForceMapsThroughTheTransposedJacobian) {
  const RobotModel& m = test::defaultRobot();
  ExternalTorqueEstimator e(m, {});
  std::mt19937 rng(7);
  const Eigen::VectorXd q = randomUpperBody(rng);
  const Eigen::Vector3d F(12.0, -5.0, 20.0);  // [N], world
  std::array<WristWrench, 2> measured{e.gravityLoad(Side::Right, q, Pose::identity()),
                                      e.gravityLoad(Side::Left, q, Pose::identity())};
  const Pose s = sensorPose(q, Side::Right);
  measured[0].force += s.R.transpose() * F;
  Eigen::VectorXd tau(m.nq());
  e.update(measured, q, Pose::identity(), test::kDt, tau);
  const double h = 1e-6;
  for (int j : m.upperBody) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    const Eigen::Vector3d dp =
        (sensorPose(qp, Side::Right).p - sensorPose(qm, Side::Right).p) / (2 * h);
    EXPECT_NEAR(tau[j], F.dot(dp), 1e-6) << m.coordinates[static_cast<std::size_t>(j)].name;
  }
  EXPECT_NEAR((e.externalWrench(Side::Right).head<3>() - F).norm(), 0.0, 1e-9);
}

// The arm swings at 1.5 Hz: the sensor also feels -m a of the hand. Without compensation that
// reads as an external torque; with it, only the finite-difference error is left.
TEST(ExternalTorque, InertialCompensationRemovesTheHandsOwnAcceleration) {
  const RobotModel& m = test::defaultRobot();
  const int shoulder = m.coordinateIndex("r_shoulder_p"), elbow = m.coordinateIndex("r_elbow_p");
  const Hand& hand = m.hands[0];
  auto posture = [&](double t) {
    Eigen::VectorXd q = m.home;
    q[shoulder] = -0.6 + 0.5 * std::sin(2 * M_PI * 1.5 * t);
    q[elbow] = 0.8 + 0.4 * std::sin(2 * M_PI * 1.5 * t + 1.0);
    return q;
  };
  auto cog = [&](double t) { return sensorPose(posture(t), Side::Right) * hand.cogBeyondSensor; };
  double peak[2] = {0.0, 0.0};
  for (int compensate = 0; compensate < 2; ++compensate) {
    ExternalTorqueParams p;
    p.compensateInertia = compensate == 1;
    ExternalTorqueEstimator e(m, p);
    Eigen::VectorXd tau(m.nq());
    for (int k = 0; k < 700; ++k) {
      const double t = k * test::kDt;
      const Eigen::VectorXd q = posture(t);
      const double h = 1e-4;
      const Eigen::Vector3d accel = (cog(t + h) - 2 * cog(t) + cog(t - h)) / (h * h);
      const Pose s = sensorPose(q, Side::Right);
      // What the sensor reads: the hand's weight and its inertial reaction, nothing else.
      const Eigen::Vector3d load = hand.massBeyondSensor * (p.gravity - accel);
      std::array<WristWrench, 2> measured{
          WristWrench{s.R.transpose() * load, hand.cogBeyondSensor.cross(s.R.transpose() * load)},
          e.gravityLoad(Side::Left, q, Pose::identity())};
      e.update(measured, q, Pose::identity(), test::kDt, tau);
      if (k > 10) peak[compensate] = std::max(peak[compensate], tau.cwiseAbs().maxCoeff());
    }
  }
  std::printf(
      "swinging arm, peak spurious external torque: %.3f Nm uncompensated, %.3f Nm "
      "compensated\n",
      peak[0], peak[1]);
  EXPECT_GT(peak[0], 0.5);
  EXPECT_LT(peak[1], 0.05 * peak[0]);
}

TEST(ExternalTorque, NonFiniteReadingIsRejectedAndTheLastValueDecays) {
  const RobotModel& m = test::defaultRobot();
  ExternalTorqueParams p;
  p.rejectDecayTime = 0.05;
  ExternalTorqueEstimator e(m, p);
  std::array<WristWrench, 2> measured{e.gravityLoad(Side::Right, m.home, Pose::identity()),
                                      e.gravityLoad(Side::Left, m.home, Pose::identity())};
  measured[0].force.x() += 10.0;
  Eigen::VectorXd tau(m.nq());
  ASSERT_EQ(e.update(measured, m.home, Pose::identity(), test::kDt, tau), ExternalTorqueStatus::Ok);
  const double before = e.externalWrench(Side::Right).norm();
  ASSERT_NEAR(before, 10.0, 1e-9);
  measured[0].force.y() = std::nan("");
  for (int k = 0; k < 25; ++k) {
    ASSERT_EQ(e.update(measured, m.home, Pose::identity(), test::kDt, tau),
              ExternalTorqueStatus::RejectedRight);
  }
  EXPECT_NEAR(e.externalWrench(Side::Right).norm(), before * std::exp(-1.0), 1e-9);
  EXPECT_TRUE(tau.allFinite());
  measured[1].torque.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(e.update(measured, m.home, Pose::identity(), test::kDt, tau),
            ExternalTorqueStatus::RejectedBoth);
}

TEST(ExternalTorque, UpdateAllocatesNothing) {
  const RobotModel& m = test::defaultRobot();
  ExternalTorqueParams p;
  p.compensateInertia = true;
  ExternalTorqueEstimator e(m, p);
  std::array<WristWrench, 2> measured{e.gravityLoad(Side::Right, m.home, Pose::identity()),
                                      e.gravityLoad(Side::Left, m.home, Pose::identity())};
  Eigen::VectorXd tau(m.nq());
  test::AllocGuard g;
  for (int k = 0; k < 50; ++k) e.update(measured, m.home, Pose::identity(), test::kDt, tau);
  EXPECT_EQ(g.allocations(), 0u);
}

}  // namespace
}  // namespace mimetic
