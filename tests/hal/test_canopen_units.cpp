// Drive counts <-> joint units, against hand-computed values, and 32-bit wrap-around.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "mimetic/hal/canopen/joint_units.hpp"

namespace mimetic::hal::canopen {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(JointUnits, CountsToRadiansTable) {
  struct Row {
    JointScale s;
    std::int64_t counts;
    double q;
  };
  const Row table[] = {
      {{4096, 1, 1, 0.0, 0}, 1024, kPi / 2},                    // quarter turn, direct drive
      {{4096, 100, 1, 0.0, 0}, 409600, 2 * kPi},                // one joint turn through 100:1
      {{4096, 100, -1, 0.0, 0}, 409600, -2 * kPi},              // reversed
      {{131072, 50, 1, 0.5, 0}, 0, 0.5},                        // offset at zero counts
      {{131072, 50, -1, -0.25, 0}, -1638400, -0.25 + kPi / 2},  // quarter of 6553600 counts/turn
  };
  for (const Row& r : table) {
    EXPECT_NEAR(countsToRadians(r.counts, r.s), r.q, 1e-12) << r.counts;
    std::int32_t back = 0;
    ASSERT_EQ(radiansToCounts(r.q, r.s, back), UnitStatus::Ok);
    EXPECT_EQ(back, r.counts);
  }
}

TEST(JointUnits, RoundsToTheNearestCount) {
  const JointScale s{4096, 1, 1, 0.0, 0};
  std::int32_t c = 0;
  ASSERT_EQ(radiansToCounts(2 * kPi * 10.4 / 4096, s, c), UnitStatus::Ok);
  EXPECT_EQ(c, 10);
  ASSERT_EQ(radiansToCounts(2 * kPi * -10.6 / 4096, s, c), UnitStatus::Ok);
  EXPECT_EQ(c, -11);
}

TEST(JointUnits, OutOfRangeSaturates) {
  const JointScale s{131072, 160, 1, 0.0, 0};  // 20.97 M counts per joint turn
  std::int32_t c = 0;
  EXPECT_EQ(radiansToCounts(2 * kPi * 200, s, c), UnitStatus::OutOfRange);
  EXPECT_EQ(c, std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(radiansToCounts(-2 * kPi * 200, s, c), UnitStatus::OutOfRange);
  EXPECT_EQ(c, std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(radiansToCounts(std::nan(""), s, c), UnitStatus::OutOfRange);
  EXPECT_EQ(c, 0);
}

TEST(JointUnits, VelocityAndTorque) {
  const JointScale s{4096, 100, -1, 0.3, 0.5};
  EXPECT_NEAR(countsPerSecondToRadiansPerSecond(409600, s), -2 * kPi, 1e-12);
  // 250 per mille of 0.5 Nm at the motor, times 100, reversed: -12.5 Nm at the joint.
  EXPECT_NEAR(perMilleToNewtonMetres(250, s), -12.5, 1e-12);
}

TEST(JointUnits, UnwrapperCrossesTheInt32Limit) {
  PositionUnwrapper u;
  const std::int32_t max = std::numeric_limits<std::int32_t>::max();
  EXPECT_EQ(u.update(max - 1), std::int64_t{max} - 1);
  EXPECT_EQ(u.update(max), std::int64_t{max});
  EXPECT_EQ(u.update(std::numeric_limits<std::int32_t>::min()), std::int64_t{max} + 1);
  EXPECT_EQ(u.update(std::numeric_limits<std::int32_t>::min() + 9), std::int64_t{max} + 10);
  // And back down.
  EXPECT_EQ(u.update(max - 5), std::int64_t{max} - 5);
  u.reset();
  EXPECT_EQ(u.update(-7), -7);
}

}  // namespace
}  // namespace mimetic::hal::canopen
