// Direct marker control (sec. 3.1): convergence on exact correspondence, damping that matches
// zeta_d per eigen-mode (and ringing without it), joint limits kept, holding without markers,
// no jump when markers return, and no allocation per tick.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "alloc_guard.hpp"
#include "mimetic/control/marker_controller.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

// A posture well inside the limits (margin 3 delta), upper body only; legs at zero.
Eigen::VectorXd reachablePosture(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c : m.upperBody) {
    const Coordinate& co = m.coordinates[static_cast<std::size_t>(c)];
    const double lo = co.lower + 3 * m.jointLimitSafetyDistance;
    const double hi = co.upper - 3 * m.jointLimitSafetyDistance;
    q[c] = lo + (hi - lo) * (0.25 + 0.5 * u(rng));  // the middle half of the free range
  }
  return q;
}

Eigen::Matrix3Xd markersAt(const RobotModel& m, const Eigen::VectorXd& q, const Pose& base) {
  KinematicsData kin(m);
  forwardKinematics(m, kin, base, q);
  computeMarkerPositions(m, kin);
  return kin.markerPosition;
}

// The 50 ms damping thread, done inline: redesign D from the current posture.
void redesign(MarkerController& c, const std::vector<std::uint8_t>& visible) {
  KinematicsData kin(c.model());
  forwardKinematics(c.model(), kin, c.state().base, c.state().q);
  computeMarkerJacobians(c.model(), kin);
  ControlMatrix K;
  markerStiffness(c.model(), kin, c.columns(), visible, K);
  DampingDesigner designer;
  DampingMatrix d;
  ASSERT_TRUE(designer.design(K, c.inertia(), c.params().dampingRatio, c.params().floorOmega, d));
  ASSERT_TRUE(c.setDamping(d));
}

TEST(MarkerController, ConvergesOnExactCorrespondenceWithinTwoSeconds) {
  const RobotModel& m = test::defaultRobot();
  std::mt19937 rng(61);
  for (int trial = 0; trial < 5; ++trial) {
    MarkerController c(m, {});
    const Eigen::VectorXd qStar = reachablePosture(m, rng);
    Vector6d xi;
    xi << 0.05, -0.03, 0.02, 0.05, -0.04, 0.15;
    const Pose baseStar = expSE3(xi);
    const Eigen::Matrix3Xd targets = markersAt(m, qStar, baseStar);
    const std::vector<std::uint8_t> visible(m.markers.size(), 1);
    for (int tick = 0; tick < 1000; ++tick) {  // 2 s
      if (tick % 25 == 0) redesign(c, visible);
      c.update(targets, visible, test::kDt);
    }
    const Eigen::Matrix3Xd reached = markersAt(m, c.state().q, c.state().base);
    const double rms = std::sqrt((reached - targets).colwise().squaredNorm().mean());
    EXPECT_LT(rms, 1e-3) << "trial " << trial;
    double worstJoint = 0.0;
    std::string worstName;
    for (int j : m.upperBody) {
      const double e = std::abs(c.state().q[j] - qStar[j]);
      if (e > worstJoint) {
        worstJoint = e;
        worstName = m.coordinates[static_cast<std::size_t>(j)].name;
      }
    }
    EXPECT_LT(worstJoint, 0.01) << "trial " << trial << ", joint " << worstName;
  }
}

// Modal analysis of the linearized closed loop at an equilibrium: M x'' + D x' + K x = 0.
struct Modes {
  Eigen::MatrixXd V;      // M-orthonormal mode shapes (columns)
  Eigen::VectorXd omega;  // natural frequencies [rad/s]
};
Modes modesAt(const MarkerController& c, const std::vector<std::uint8_t>& visible) {
  KinematicsData kin(c.model());
  forwardKinematics(c.model(), kin, c.state().base, c.state().q);
  computeMarkerJacobians(c.model(), kin);
  ControlMatrix K;
  markerStiffness(c.model(), kin, c.columns(), visible, K);
  const Eigen::VectorXd m = c.inertia();
  const Eigen::MatrixXd Kd = K;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(Kd,
                                                                Eigen::MatrixXd(m.asDiagonal()));
  return {ges.eigenvectors(), ges.eigenvalues().cwiseMax(0.0).cwiseSqrt()};
}

// Displacement of the simulated state from (qStar, baseStar) in the controlled coordinates.
Eigen::VectorXd displacement(const MarkerController& c, const Eigen::VectorXd& qStar,
                             const Pose& baseStar) {
  Eigen::VectorXd x(c.dofs());
  const auto cols = c.columns();
  const int upper = c.dofs() - 6;
  for (int k = 0; k < upper; ++k)
    x[k] =
        c.state().q[cols[static_cast<std::size_t>(k)]] - qStar[cols[static_cast<std::size_t>(k)]];
  x.tail<6>() = logSE3(baseStar.inverse() * c.state().base);
  return x;
}

// Releases the robot from rest displaced along mode k; returns the most negative modal
// coordinate relative to the initial one (a damped oscillator released from rest reaches
// -exp(-zeta pi / sqrt(1 - zeta^2)), i.e. -4.6 % for zeta = 0.7, and -100 % undamped).
double releaseAlongMode(const RobotModel& m, int k, bool withDamping, double* omegaOut) {
  MarkerController c(m, {});
  std::mt19937 rng(71);
  const Eigen::VectorXd qStar = reachablePosture(m, rng);
  const Pose baseStar = Pose::identity();
  const Eigen::Matrix3Xd targets = markersAt(m, qStar, baseStar);
  const std::vector<std::uint8_t> visible(m.markers.size(), 1);
  c.reset(qStar, baseStar);
  const Modes modes = modesAt(c, visible);
  *omegaOut = modes.omega[k];
  // Start displaced by a small amount along the mode (linear regime).
  const Eigen::VectorXd shape = modes.V.col(k) / modes.V.col(k).cwiseAbs().maxCoeff() * 0.01;
  Eigen::VectorXd q0 = qStar;
  const auto cols = c.columns();
  for (int i = 0; i < c.dofs() - 6; ++i) q0[cols[static_cast<std::size_t>(i)]] += shape[i];
  c.reset(q0, baseStar * expSE3(shape.tail<6>()));
  if (withDamping) {
    redesign(c, visible);
  } else {
    DampingMatrix zero;
    zero.D = ControlMatrix::Zero(c.dofs(), c.dofs());
    zero.valid = true;
    c.setDamping(zero);
  }
  const Eigen::VectorXd Mv = c.inertia().asDiagonal() * modes.V.col(k);
  const double y0 = Mv.dot(displacement(c, qStar, baseStar));
  double minRatio = 1.0;
  const int ticks = static_cast<int>(6.0 * M_PI / std::max(modes.omega[k], 1.0) / test::kDt) + 10;
  for (int t = 0; t < ticks; ++t) {
    c.update(targets, visible, test::kDt);
    minRatio = std::min(minRatio, Mv.dot(displacement(c, qStar, baseStar)) / y0);
  }
  return minRatio;
}

TEST(MarkerController, EveryModeIsDampedWithZetaPointSeven) {
  const RobotModel& m = test::defaultRobot();
  const double expected = -std::exp(-0.7 * M_PI / std::sqrt(1 - 0.49));  // -0.046
  MarkerController probe(m, {});
  const int n = probe.dofs();
  int checked = 0;
  for (int k : {0, 1, n / 4, n / 2, 3 * n / 4}) {
    double omega = 0.0;
    const double undershoot = releaseAlongMode(m, k, true, &omega);
    if (omega * test::kDt > 0.3) continue;  // the 2 ms discretization shifts faster modes
    // Modes below the damping floor are deliberately damped more (damping_design.hpp).
    if (omega < 1.5 * MarkerControllerParams{}.floorOmega) continue;
    EXPECT_NEAR(undershoot, expected, 0.03) << "mode " << k << " omega " << omega;
    std::printf("mode %2d omega %6.1f rad/s: undershoot %.3f (zeta 0.7 predicts %.3f)\n", k, omega,
                undershoot, expected);
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(MarkerController, WithoutDampingItRings) {
  double omega = 0.0;
  const double undershoot = releaseAlongMode(test::defaultRobot(), 0, false, &omega);
  EXPECT_LT(undershoot, -0.8) << "an undamped mode swings back almost fully";
}

TEST(MarkerController, KeepsJointLimitsOnUnreachableTargets) {
  const RobotModel& m = test::defaultRobot();
  MarkerController c(m, {});
  std::mt19937 rng(81);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const std::vector<std::uint8_t> visible(m.markers.size(), 1);
  Eigen::Matrix3Xd targets = markersAt(m, c.state().q, c.state().base);
  double worstPenetration = -1.0;  // how far past q_min / q_max, < 0 means inside
  for (int phase = 0; phase < 6; ++phase) {
    for (int k = 0; k < targets.cols(); ++k)
      targets.col(k) = Eigen::Vector3d(u(rng), u(rng), u(rng));
    for (int tick = 0; tick < 500; ++tick) {
      if (tick % 25 == 0) redesign(c, visible);
      c.update(targets, visible, test::kDt);
      for (int j : m.upperBody) {
        const Coordinate& co = m.coordinates[static_cast<std::size_t>(j)];
        worstPenetration =
            std::max({worstPenetration, c.state().q[j] - co.upper, co.lower - c.state().q[j]});
      }
    }
  }
  // Not past the limit: the hard stop holds what the repulsion cannot. Random targets 3 m away
  // push some joints harder than k_l delta, so they reach the stop itself (the exact continuous
  // behaviour: at a 0.5 ms step the explicit controller reached it for 5 of 6 seeds too; at
  // 2 ms it stayed 4 cm inside only by ringing in the limit zone, which the linearly implicit
  // repulsion no longer does).
  EXPECT_LE(worstPenetration, 0.0) << "a joint passed its hardware limit";
  EXPECT_TRUE(c.state().q.allFinite());
}

TEST(JointLimitRepulsion, IsContinuousAtTheActivationPoints) {
  JointLimitRepulsion lim{-1.0, 1.0, 0.1, 500.0, 0.7};
  for (double qdot : {-2.0, 0.0, 3.0}) {
    EXPECT_DOUBLE_EQ(lim.torque(0.9, qdot), 0.0);
    EXPECT_NEAR(lim.torque(0.9 + 1e-9, qdot), 0.0, 1e-5);
    EXPECT_NEAR(lim.torque(-0.9 - 1e-9, qdot), 0.0, 1e-5);
  }
  EXPECT_NEAR(lim.torque(0.95, 0.0), -500.0 * 0.05, 1e-12);
  EXPECT_NEAR(lim.torque(-0.95, 0.0), 500.0 * 0.05, 1e-12);
  // Hunt-Crossley damping d_l |x| qdot with d_l = 3/2 zeta k_l opposes the motion.
  EXPECT_NEAR(lim.torque(0.95, 1.0) - lim.torque(0.95, 0.0), -1.5 * 0.7 * 500.0 * 0.05, 1e-12);
  EXPECT_GT(lim.torque(-0.95, -1.0), lim.torque(-0.95, 0.0));
}

// The local stiffness and damping the controller's linearly implicit step uses: the derivatives
// of tau_l (moving out of the limit the d_l qdot part of d tau/dq is left out), zero outside the
// zone.
TEST(JointLimitRepulsion, LocalStiffnessAndDampingAreItsDerivatives) {
  JointLimitRepulsion lim{-1.0, 1.0, 0.1, 500.0, 0.7};
  EXPECT_EQ(lim.local(0.5, 1.0).stiffness, 0.0);
  EXPECT_EQ(lim.local(0.5, 1.0).damping, 0.0);
  EXPECT_EQ(lim.local(0.9, 1.0).stiffness, 0.0);
  const double h = 1e-6;
  for (double q : {0.95, -0.97}) {
    const double in = q > 0 ? 2.0 : -2.0;  // a rate into the limit
    EXPECT_NEAR(lim.local(q, in).stiffness,
                -(lim.torque(q + h, in) - lim.torque(q - h, in)) / (2 * h), 1e-3);
    EXPECT_NEAR(lim.local(q, in).damping,
                -(lim.torque(q, in + h) - lim.torque(q, in - h)) / (2 * h), 1e-3);
    EXPECT_DOUBLE_EQ(lim.local(q, -in).stiffness, 500.0);  // moving out: k_l alone
  }
}

TEST(MarkerController, HoldsPostureDampedWhenNoMarkerIsVisible) {
  const RobotModel& m = test::defaultRobot();
  MarkerController c(m, {});
  std::mt19937 rng(91);
  const Eigen::VectorXd q0 = reachablePosture(m, rng);
  const std::vector<std::uint8_t> all(m.markers.size(), 1), none(m.markers.size(), 0);
  const Eigen::Matrix3Xd targets = markersAt(m, q0, Pose::identity());
  Eigen::Matrix3Xd moved = targets;
  moved.row(2).array() += 0.1;
  c.reset(q0, Pose::identity());
  for (int tick = 0; tick < 100; ++tick) c.update(moved, all, test::kDt);  // get moving
  const double moving = c.state().qdot.norm();
  ASSERT_GT(moving, 0.05);
  redesign(c, none);
  ControlStatus status = ControlStatus::Ok;
  for (int tick = 0; tick < 1500; ++tick) status = c.update(targets, none, test::kDt);
  EXPECT_EQ(status, ControlStatus::NoMarkers);
  EXPECT_LT(c.state().qdot.norm(), 0.01 * moving) << "velocities decay";
  const Eigen::VectorXd held = c.state().q;
  for (int tick = 0; tick < 500; ++tick) c.update(targets, none, test::kDt);
  EXPECT_LT((c.state().q - held).norm(), 1e-3) << "and the posture stays";
}

TEST(MarkerController, MarkersReturningAfterAGapDoNotExceedVelocityLimits) {
  const RobotModel& m = test::defaultRobot();
  MarkerController c(m, {});
  std::mt19937 rng(101);
  const std::vector<std::uint8_t> all(m.markers.size(), 1), none(m.markers.size(), 0);
  c.reset(reachablePosture(m, rng), Pose::identity());
  Eigen::Matrix3Xd far = markersAt(m, reachablePosture(m, rng), Pose::identity());
  for (int tick = 0; tick < 500; ++tick)
    c.update(far, none, test::kDt);  // 1 s gap; the person moved
  double worstRatio = 0.0;
  for (int tick = 0; tick < 1000; ++tick) {
    if (tick % 25 == 0) redesign(c, all);
    c.update(far, all, test::kDt);
    for (int j : m.upperBody) {
      worstRatio = std::max(worstRatio, std::abs(c.state().qdot[j]) /
                                            m.coordinates[static_cast<std::size_t>(j)].velocity);
    }
  }
  EXPECT_LE(worstRatio, 1.0 + 1e-12);
  std::printf("peak joint speed after the gap: %.0f %% of its limit\n", 100 * worstRatio);
}

// All markers lifted 0.2 m: the floating base follows them up, unless kept near a real base;
// on the bound it stops rising, and a motion back towards the real base is left alone.
TEST(MarkerController, KeepBaseNearHoldsTheBaseOnItsBound) {
  const RobotModel& m = test::defaultRobot();
  MarkerController c(m, {});
  std::mt19937 rng(7);
  const Eigen::VectorXd q0 = reachablePosture(m, rng);
  const std::vector<std::uint8_t> all(m.markers.size(), 1);
  Eigen::Matrix3Xd lifted = markersAt(m, q0, Pose::identity());
  lifted.row(2).array() += 0.2;
  c.reset(q0, Pose::identity());
  const Eigen::Vector3d reach(0.3, 0.3, 0.03);
  double highest = 0.0;
  for (int tick = 0; tick < 1000; ++tick) {
    c.update(lifted, all, test::kDt);
    c.keepBaseNear(Eigen::Vector3d::Zero(), reach);
    highest = std::max(highest, c.state().base.p.z());
    const Eigen::Vector3d v = c.state().base.R * c.state().xi.head<3>();
    if (c.state().base.p.z() >= reach.z() - 1e-12) {
      ASSERT_LE(v.z(), 1e-12) << tick;
    }
  }
  EXPECT_NEAR(highest, reach.z(), 1e-12);
  // Back down: the motion towards the real base is kept.
  const Eigen::Matrix3Xd home = markersAt(m, q0, Pose::identity());
  for (int tick = 0; tick < 1000; ++tick) {
    c.update(home, all, test::kDt);
    c.keepBaseNear(Eigen::Vector3d::Zero(), reach);
  }
  EXPECT_LT(std::abs(c.state().base.p.z()), 0.01);
}

TEST(MarkerController, UpdateAllocatesNothing) {
  const RobotModel& m = test::defaultRobot();
  MarkerController c(m, {});
  std::mt19937 rng(111);
  const Eigen::Matrix3Xd targets = markersAt(m, reachablePosture(m, rng), Pose::identity());
  std::vector<std::uint8_t> visible(m.markers.size(), 1);
  visible[3] = 0;
  KinematicsData kin(m);
  ControlMatrix K;
  DampingDesigner designer;
  DampingMatrix d;
  test::AllocGuard guard;
  for (int tick = 0; tick < 200; ++tick) {
    c.update(targets, visible, test::kDt);
    if (tick % 25 == 0) {
      forwardKinematics(m, kin, c.state().base, c.state().q);
      computeMarkerJacobians(m, kin);
      markerStiffness(m, kin, c.columns(), visible, K);
      designer.design(K, c.inertia(), 0.7, 3.0, d);
      c.setDamping(d);
    }
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(MarkerController, NonFiniteTargetsAreIgnoredWithAStatus) {
  const RobotModel& m = test::defaultRobot();
  MarkerController c(m, {});
  Eigen::Matrix3Xd targets = markersAt(m, c.state().q, c.state().base);
  targets(1, 5) = std::nan("");
  const std::vector<std::uint8_t> all(m.markers.size(), 1);
  EXPECT_EQ(c.update(targets, all, test::kDt), ControlStatus::BadTarget);
  EXPECT_TRUE(c.state().q.allFinite());
}

}  // namespace
}  // namespace mimetic
