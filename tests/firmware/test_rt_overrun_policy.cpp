// OverrunPolicy: single outliers are counted, consecutive ones fault; streaks and latch.
#include <gtest/gtest.h>

#include "mimetic/firmware/rt/overrun_policy.hpp"

namespace rt = mimetic::firmware::rt;
using rt::OverrunVerdict;

TEST(OverrunPolicy, SingleOutliersAreNotAFault) {
  rt::OverrunPolicy policy(3);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(policy.onTick(true, 1), OverrunVerdict::kOverrun);
    EXPECT_EQ(policy.onTick(false, 0), OverrunVerdict::kOnTime);
  }
  EXPECT_FALSE(policy.faulted());
  EXPECT_EQ(policy.totalOverruns(), 10U);
  EXPECT_EQ(policy.longestStreak(), 1U);
  EXPECT_EQ(policy.currentStreak(), 0U);
  EXPECT_EQ(policy.ticks(), 20U);
}

TEST(OverrunPolicy, ConsecutiveOverrunsFaultAtThreshold) {
  rt::OverrunPolicy policy(3);
  EXPECT_EQ(policy.onTick(true, 1), OverrunVerdict::kOverrun);
  EXPECT_EQ(policy.onTick(true, 2), OverrunVerdict::kOverrun);
  EXPECT_FALSE(policy.faulted());
  EXPECT_EQ(policy.onTick(true, 1), OverrunVerdict::kFault);
  EXPECT_TRUE(policy.faulted());
  EXPECT_EQ(policy.onTick(true, 1), OverrunVerdict::kFault);  // still in the streak
  EXPECT_EQ(policy.currentStreak(), 4U);
  EXPECT_EQ(policy.missedPeriods(), 5U);
  EXPECT_EQ(policy.onTick(false, 0), OverrunVerdict::kOnTime);
  EXPECT_TRUE(policy.faulted());  // latched
  EXPECT_EQ(policy.currentStreak(), 0U);
  EXPECT_EQ(policy.longestStreak(), 4U);
}

TEST(OverrunPolicy, StreakBrokenJustBeforeThresholdRestarts) {
  rt::OverrunPolicy policy(3);
  policy.onTick(true, 1);
  policy.onTick(true, 1);
  policy.onTick(false, 0);
  EXPECT_EQ(policy.onTick(true, 1), OverrunVerdict::kOverrun);
  EXPECT_EQ(policy.onTick(true, 1), OverrunVerdict::kOverrun);
  EXPECT_FALSE(policy.faulted());
  EXPECT_EQ(policy.longestStreak(), 2U);
}

TEST(OverrunPolicy, ResetClearsCountersAndLatchButKeepsThreshold) {
  rt::OverrunPolicy policy(2);
  policy.onTick(true, 1);
  policy.onTick(true, 1);
  ASSERT_TRUE(policy.faulted());
  policy.reset();
  EXPECT_FALSE(policy.faulted());
  EXPECT_EQ(policy.totalOverruns(), 0U);
  EXPECT_EQ(policy.longestStreak(), 0U);
  EXPECT_EQ(policy.faultAfterConsecutive(), 2U);
}

TEST(OverrunPolicy, ZeroThresholdMeansEveryOverrunFaults) {
  rt::OverrunPolicy policy(0);
  EXPECT_EQ(policy.faultAfterConsecutive(), 1U);
  EXPECT_EQ(policy.onTick(true, 1), OverrunVerdict::kFault);
}
