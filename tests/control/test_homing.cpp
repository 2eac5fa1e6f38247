// Homing (homing_trajectory.hpp): starts and ends at rest, never exceeds the speed budget,
// arrives together, and samples without allocating.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "mimetic/control/homing_trajectory.hpp"

namespace mimetic {
namespace {

TEST(Homing, StartsAndEndsAtRestWithinTheSpeedBudget) {
  Eigen::VectorXd from(3), to(3), limit(3);
  from << 0.4, -0.9, 0.0;
  to << 0.0, 0.2, 0.0;
  limit << 2.0, 1.0, 3.0;
  HomingTrajectory h;
  HomingOptions o;
  o.speedFraction = 0.25;
  h.plan(from, to, limit, o);
  // Joint 1 needs the longest: 1.1 rad at 15/8 peak slope within 0.25 rad/s.
  EXPECT_NEAR(h.duration(), 15.0 / 8.0 * 1.1 / 0.25, 1e-12);
  Eigen::VectorXd q(3), prev(3);
  h.sample(0.0, q);
  EXPECT_TRUE(q.isApprox(from));
  h.sample(h.duration() + 1.0, q);
  EXPECT_TRUE(q.isApprox(to));
  const double dt = 0.002;
  h.sample(0.0, prev);
  double worst = 0.0;
  const int steps = static_cast<int>(h.duration() / dt);
  for (int k = 1; k <= steps; ++k) {
    h.sample(k * dt, q);
    for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(q[j] - prev[j]) / dt / limit[j]);
    prev = q;
  }
  EXPECT_LE(worst, 0.25 + 1e-3);
  EXPECT_GT(worst, 0.24);  // the slowest-allowed joint does use its budget
  // Zero velocity at both ends: the first and last steps are tiny.
  h.sample(dt, q);
  EXPECT_LT((q - from).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(h.peakRate(1), 0.25, 1e-12);
}

TEST(Homing, ShortMovesTakeTheMinimumTimeAndSamplingDoesNotAllocate) {
  Eigen::VectorXd from = Eigen::VectorXd::Constant(30, 0.01), to = Eigen::VectorXd::Zero(30);
  HomingTrajectory h;
  h.plan(from, to, Eigen::VectorXd::Constant(30, 5.0));
  EXPECT_DOUBLE_EQ(h.duration(), 1.0);
  Eigen::VectorXd q(30);
  test::AllocGuard guard;
  for (int k = 0; k < 600; ++k) h.sample(k * 0.002, q);
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_TRUE(q.isApprox(to));
}

TEST(Homing, BadInputIsRefused) {
  HomingTrajectory h;
  const Eigen::VectorXd a = Eigen::VectorXd::Zero(2), b = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(h.plan(a, b, b), std::invalid_argument);
  Eigen::VectorXd nan = a;
  nan[0] = std::nan("");
  EXPECT_THROW(h.plan(nan, a, a), std::invalid_argument);
  HomingOptions o;
  o.speedFraction = 0.0;
  EXPECT_THROW(h.plan(a, a, a, o), std::invalid_argument);
  EXPECT_FALSE(h.planned());
}

}  // namespace
}  // namespace mimetic
