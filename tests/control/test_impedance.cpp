// Joint impedance with bounded stiffness (sec. 5.1, eqs. 6-8; Figs. 10 and 19): the elbow of the
// paper (s0 = 100 Nm/rad, M_I = 1 Nm s^2/rad, tau_max = 10 Nm) under a slowly growing external
// torque, small-deviation agreement with a linear spring, the damping's shape, the step response's
// damping ratio, the bounds, bad input, and no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "alloc_guard.hpp"
#include "mimetic/control/impedance.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

/// The default robot with the paper's elbow gains on r_elbow_p (`tauMax` huge: a linear spring).
RobotModel elbowRobot(double tauMax, ImpedanceDamping damping = ImpedanceDamping::Local) {
  RobotModel m = test::defaultRobot();
  m.impedance.joint.assign(static_cast<std::size_t>(m.nq()), JointImpedance{});
  const int elbow = m.coordinateIndex("r_elbow_p");
  m.impedance.joint[static_cast<std::size_t>(elbow)] = {100.0, tauMax, 1.0};
  m.impedance.damping = damping;
  m.impedance.maxDeviation = 3.0;
  return m;
}

struct Trace {
  std::vector<double> tauExt, deviation, stiffnessTorque;
};

/// The elbow alone under tau_ext(t), the equilibrium at home and still.
template <typename Torque>
Trace simulate(const RobotModel& m, Torque torque, double seconds) {
  const int elbow = m.coordinateIndex("r_elbow_p");
  JointImpedanceController c(m, {elbow});
  Eigen::VectorXd q = m.home, qdot = Eigen::VectorXd::Zero(m.nq()), tau = qdot, qc = q, qcd = q;
  Trace r;
  for (int k = 0; k * test::kDt < seconds; ++k) {
    tau[elbow] = torque(k * test::kDt);
    c.update(q, qdot, tau, test::kDt, qc, qcd);
    r.tauExt.push_back(tau[elbow]);
    r.deviation.push_back(qc[elbow] - q[elbow]);  // the joint yields along tau_ext
    r.stiffnessTorque.push_back(c.stiffnessTorque()(0));
  }
  return r;
}

TEST(JointImpedance, BoundedSpringMatchesEquationSeven) {
  for (double dq : {-0.4, -0.05, 0.0, 1e-9, 0.03, 0.2, 1.0}) {
    const BoundedSpring b = boundedSpring(100.0, 10.0, dq);
    EXPECT_NEAR(b.torque, 10.0 * std::tanh(10.0 * dq), 1e-12);
    const double h = 1e-6;
    const double numeric =
        (boundedSpring(100.0, 10.0, dq + h).torque - boundedSpring(100.0, 10.0, dq - h).torque) /
        (2 * h);
    EXPECT_NEAR(b.local, numeric, 1e-5) << dq;
    EXPECT_NEAR(b.secant, dq == 0.0 ? 100.0 : b.torque / dq, 1e-9) << dq;
    EXPECT_LE(std::abs(b.torque), 10.0);
  }
}

// Fig. 19: a slowly increasing external torque (0 -> 30 Nm over 30 s). The linear spring's
// deflection torque follows it without bound; the tanh spring's never exceeds tau_max (the arm
// yields instead); below a few Nm both agree within 5 %.
TEST(JointImpedance, StiffnessTorqueStaysBelowTauMaxWhileALinearSpringGrows) {
  auto ramp = [](double t) { return t; };  // 1 Nm/s
  const Trace linear = simulate(elbowRobot(1e9), ramp, 30.0);
  const Trace bounded = simulate(elbowRobot(10.0), ramp, 30.0);
  double maxBounded = 0.0, maxLinear = 0.0;
  for (std::size_t k = 0; k < bounded.tauExt.size(); ++k) {
    maxBounded = std::max(maxBounded, std::abs(bounded.stiffnessTorque[k]));
    maxLinear = std::max(maxLinear, std::abs(linear.stiffnessTorque[k]));
  }
  EXPECT_LE(maxBounded, 10.0);
  EXPECT_GT(maxLinear, 25.0);  // it followed the 30 Nm ramp
  // Small deviations: at 2 Nm (t = 2 s) both springs hold the same deflection within 5 %.
  const std::size_t k2 = static_cast<std::size_t>(2.0 / test::kDt);
  EXPECT_NEAR(bounded.deviation[k2], linear.deviation[k2], 0.05 * std::abs(linear.deviation[k2]));
  EXPECT_NEAR(linear.deviation[k2], 0.02, 0.002);  // tau / s0, lagging the ramp slightly
  std::printf(
      "Fig. 19: peak stiffness torque linear %.1f Nm, tanh %.2f Nm; at 2 Nm deflections "
      "%.4f / %.4f rad\n",
      maxLinear, maxBounded, linear.deviation[k2], bounded.deviation[k2]);
}

// Fig. 10: the local-derivative damping of eq. 8 vanishes for large deviations; the secant
// alternative does not.
TEST(JointImpedance, LocalDampingVanishesForLargeDeviationsSecantDoesNot) {
  auto damping = [](ImpedanceDamping kind, double dq) {
    const BoundedSpring b = boundedSpring(100.0, 10.0, dq);
    const double s = kind == ImpedanceDamping::Local ? b.local : b.secant;
    return 2.0 * 0.7 * std::sqrt(1.0 * s);
  };
  const double d0 = damping(ImpedanceDamping::Local, 0.0);
  EXPECT_NEAR(d0, 14.0, 1e-9);  // 2 xi sqrt(m s0)
  EXPECT_LT(damping(ImpedanceDamping::Local, 0.5), 0.02 * d0);
  EXPECT_GT(damping(ImpedanceDamping::Secant, 0.5), 0.4 * d0);
  // And the controller applies them: push the joint far out and read its damping back.
  for (ImpedanceDamping kind : {ImpedanceDamping::Local, ImpedanceDamping::Secant}) {
    const RobotModel m = elbowRobot(10.0, kind);
    const int elbow = m.coordinateIndex("r_elbow_p");
    JointImpedanceController c(m, {elbow});
    Eigen::VectorXd q = m.home, z = Eigen::VectorXd::Zero(m.nq()), tau = z, qc = q, qcd = q;
    tau[elbow] = 9.99;  // close to tau_max: a large deflection
    for (int k = 0; k < 5000; ++k) c.update(q, z, tau, test::kDt, qc, qcd);
    const double dq = c.deviation()(0);  // the damping of the next tick is designed at it
    c.update(q, z, tau, test::kDt, qc, qcd);
    EXPECT_GT(dq, 0.3);
    const BoundedSpring b = boundedSpring(100.0, 10.0, dq);
    const double s = kind == ImpedanceDamping::Local ? b.local : b.secant;
    EXPECT_NEAR(c.damping()(0), 2.0 * 0.7 * std::sqrt(s), 1e-9);
  }
}

TEST(JointImpedance, SmallStepIsDampedWithXiPointSeven) {
  const Trace r = simulate(
      elbowRobot(10.0), [](double) { return 1.0; }, 3.0);
  const double final = r.deviation.back();
  EXPECT_NEAR(final, 10.0 * std::atanh(0.1) / 100.0, 1e-6);  // tau_k(dq) = tau_ext
  double peak = 0.0;
  for (double d : r.deviation) peak = std::max(peak, d);
  const double overshoot = peak / final - 1.0;
  // A linear oscillator with xi = 0.7 overshoots by exp(-pi xi / sqrt(1 - xi^2)) = 4.6 %.
  EXPECT_GT(overshoot, 0.02);
  EXPECT_LT(overshoot, 0.08);
  std::printf("step of 1 Nm: overshoot %.1f %% (xi = 0.7 gives 4.6 %%)\n", 100 * overshoot);
}

// A push on the joint moves the commanded joint along the push (and a pull the other way):
// the compliance a person touching the robot feels.
TEST(JointImpedance, TheJointYieldsInTheDirectionOfTheExternalTorque) {
  for (double push : {2.0, -2.0}) {
    const Trace r = simulate(
        elbowRobot(10.0), [push](double) { return push; }, 2.0);
    EXPECT_GT(push * r.deviation.back(), 0.0) << push;
    EXPECT_NEAR(r.deviation.back(), 10.0 * std::atanh(push / 10.0) / 100.0, 1e-6);
  }
}

TEST(JointImpedance, WithoutExternalTorqueTheCommandIsTheEquilibrium) {
  const RobotModel& m = test::defaultRobot();
  JointImpedanceController c(m, m.upperBody);
  Eigen::VectorXd q = m.home, qdot = Eigen::VectorXd::Zero(m.nq()), tau = qdot, qc = q, qcd = q;
  for (int k = 0; k < 500; ++k) {
    for (int j : m.upperBody) {
      qdot[j] = 0.5 * std::cos(0.01 * k + j);
      q[j] += test::kDt * qdot[j];
    }
    ASSERT_EQ(c.update(q, qdot, tau, test::kDt, qc, qcd), ImpedanceStatus::Ok);
    ASSERT_EQ(qc, q);
    ASSERT_EQ(qcd, qdot);
  }
}

TEST(JointImpedance, BoundsDeviationAndCommandedRateAndRejectsBadTorque) {
  RobotModel m = elbowRobot(10.0);
  m.impedance.maxDeviation = 0.2;
  m.impedance.velocityLimitScale = 0.1;
  const int elbow = m.coordinateIndex("r_elbow_p");
  JointImpedanceController c(m, {elbow});
  Eigen::VectorXd q = m.home, z = Eigen::VectorXd::Zero(m.nq()), tau = z, qc = q, qcd = q;
  tau[elbow] = 50.0;  // far beyond tau_max: the joint would run away
  bool deviationLimited = false, velocityLimited = false;
  const double vmax = 0.1 * m.coordinates[static_cast<std::size_t>(elbow)].velocity;
  for (int k = 0; k < 2000; ++k) {
    const ImpedanceStatus s = c.update(q, z, tau, test::kDt, qc, qcd);
    deviationLimited |= s == ImpedanceStatus::DeviationLimited;
    velocityLimited |= s == ImpedanceStatus::VelocityLimited;
    ASSERT_LE(std::abs(q[elbow] - qc[elbow]), 0.2 + 1e-12);
    ASSERT_LE(std::abs(qcd[elbow]), vmax + 1e-9);
  }
  EXPECT_TRUE(deviationLimited);
  EXPECT_TRUE(velocityLimited);
  const Eigen::VectorXd before = qc;
  tau[elbow] = std::nan("");
  EXPECT_EQ(c.update(q, z, tau, test::kDt, qc, qcd), ImpedanceStatus::BadTorque);
  EXPECT_TRUE(qc.allFinite());
  EXPECT_LE(std::abs(qc[elbow] - before[elbow]), vmax * test::kDt + 1e-12);
}

TEST(JointImpedance, UpdateAllocatesNothing) {
  const RobotModel& m = test::defaultRobot();
  JointImpedanceController c(m, m.upperBody);
  Eigen::VectorXd q = m.home, qdot = Eigen::VectorXd::Zero(m.nq()), tau = qdot, qc = q, qcd = q;
  for (int j : m.upperBody) tau[j] = 2.0;
  test::AllocGuard g;
  for (int k = 0; k < 100; ++k) c.update(q, qdot, tau, test::kDt, qc, qcd);
  c.reset();
  EXPECT_EQ(g.allocations(), 0u);
}

}  // namespace
}  // namespace mimetic
