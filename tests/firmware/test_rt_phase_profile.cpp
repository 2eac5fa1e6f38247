// The per-phase profile of a tick (phase_profile.hpp): each phase's time runs from the previous
// mark (or begin) to its own, on the times given; samples, sum and longest per phase.
#include <gtest/gtest.h>

#include "mimetic/firmware/rt/phase_profile.hpp"

namespace rt = mimetic::firmware::rt;

TEST(PhaseProfile, EachPhaseRunsFromThePreviousMark) {
  rt::PhaseProfile<3> p;
  EXPECT_EQ(p.meanNs(0), 0.0);  // no samples yet
  // Tick 1: phases of 10, 20 and 30 ns; tick 2: 30, 0 and 10 ns.
  p.begin(1000);
  p.mark(0, 1010);
  p.mark(1, 1030);
  p.mark(2, 1060);
  p.begin(2000);
  p.mark(0, 2030);
  p.mark(1, 2030);
  p.mark(2, 2040);
  EXPECT_EQ(p.count(0), 2U);
  EXPECT_DOUBLE_EQ(p.meanNs(0), 20.0);
  EXPECT_DOUBLE_EQ(p.meanNs(1), 10.0);
  EXPECT_DOUBLE_EQ(p.meanNs(2), 20.0);
  EXPECT_EQ(p.maxNs(0), 30);
  EXPECT_EQ(p.maxNs(1), 20);
  EXPECT_EQ(p.maxNs(2), 30);
}

TEST(PhaseProfile, AClockReadOutOfOrderCountsAsZero) {
  rt::PhaseProfile<1> p;
  p.begin(500);
  p.mark(0, 400);
  EXPECT_EQ(p.count(0), 1U);
  EXPECT_EQ(p.meanNs(0), 0.0);
  EXPECT_EQ(p.maxNs(0), 0);
}
