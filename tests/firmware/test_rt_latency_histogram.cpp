// LatencyHistogram: statistics and percentiles on known data, thresholds, merge, summary.
#include <gtest/gtest.h>

#include <string>

#include "mimetic/firmware/rt/latency_histogram.hpp"

namespace rt = mimetic::firmware::rt;

namespace {
constexpr std::int64_t kUs = 1000;
}

TEST(LatencyHistogram, EmptyReportsZeros) {
  rt::LatencyHistogram h;
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.minNs(), 0);
  EXPECT_EQ(h.maxNs(), 0);
  EXPECT_EQ(h.meanNs(), 0.0);
  EXPECT_EQ(h.percentileUs(50), 0);
  EXPECT_EQ(h.countAboveUs(0), 0U);
}

TEST(LatencyHistogram, OneToHundredMicroseconds) {
  rt::LatencyHistogram h;
  for (std::int64_t us = 1; us <= 100; ++us) h.record(us * kUs);
  EXPECT_EQ(h.count(), 100U);
  EXPECT_EQ(h.minNs(), 1 * kUs);
  EXPECT_EQ(h.maxNs(), 100 * kUs);
  EXPECT_DOUBLE_EQ(h.meanNs(), 50.5 * kUs);
  EXPECT_EQ(h.percentileUs(50), 50);
  EXPECT_EQ(h.percentileUs(99), 99);
  EXPECT_EQ(h.percentileUs(99.9), 100);
  EXPECT_EQ(h.percentileUs(100), 100);
  EXPECT_EQ(h.percentileUs(0), 1);
  EXPECT_EQ(h.countAboveUs(90), 10U);
  EXPECT_EQ(h.countAboveUs(100), 0U);
}

TEST(LatencyHistogram, BucketIsRoundedUpSoThresholdsAreExact) {
  rt::LatencyHistogram h;
  h.record(1000 * kUs);      // exactly 1 ms: not above 1 ms
  h.record(1000 * kUs + 1);  // 1 ns more: above
  h.record(35'200);          // 35.2 us goes to the 36 us bucket
  EXPECT_EQ(h.countAboveUs(1000), 1U);
  EXPECT_EQ(h.bucket(1000), 1U);
  EXPECT_EQ(h.bucket(1001), 1U);
  EXPECT_EQ(h.bucket(36), 1U);
  EXPECT_EQ(h.bucket(35), 0U);
}

TEST(LatencyHistogram, NegativeSamplesCountAsZero) {
  rt::LatencyHistogram h;
  h.record(-500);
  EXPECT_EQ(h.count(), 1U);
  EXPECT_EQ(h.minNs(), 0);
  EXPECT_EQ(h.bucket(0), 1U);
}

TEST(LatencyHistogram, OverflowKeepsMaximumAndPercentileReportsIt) {
  rt::LatencyHistogram h;
  for (int i = 0; i < 98; ++i) h.record(10 * kUs);
  h.record(25'000 * kUs);
  h.record(30'000 * kUs);
  EXPECT_EQ(h.overflow(), 2U);
  EXPECT_EQ(h.maxNs(), 30'000 * kUs);
  EXPECT_EQ(h.percentileUs(50), 10);
  EXPECT_EQ(h.percentileUs(100), 30'000);
  EXPECT_EQ(h.countAboveUs(1000), 2U);
  EXPECT_EQ(h.countAboveUs(50'000), 2U);  // clamped to the overflow
}

TEST(LatencyHistogram, MergeEqualsRecordingIntoOne) {
  rt::LatencyHistogram a;
  rt::LatencyHistogram b;
  rt::LatencyHistogram both;
  for (std::int64_t us = 1; us <= 50; ++us) {
    a.record(us * kUs);
    both.record(us * kUs);
  }
  for (std::int64_t us = 200; us <= 260; ++us) {
    b.record(us * kUs);
    both.record(us * kUs);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), both.count());
  EXPECT_EQ(a.minNs(), both.minNs());
  EXPECT_EQ(a.maxNs(), both.maxNs());
  EXPECT_DOUBLE_EQ(a.meanNs(), both.meanNs());
  for (double p : {10.0, 50.0, 90.0, 99.0}) EXPECT_EQ(a.percentileUs(p), both.percentileUs(p));
  rt::LatencyHistogram empty;
  empty.merge(b);
  EXPECT_EQ(empty.minNs(), 200 * kUs);  // merging into an empty one takes the other's min
}

TEST(LatencyHistogram, ResetForgetsEverything) {
  rt::LatencyHistogram h;
  h.record(5 * kUs);
  h.record(50'000 * kUs);
  h.reset();
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.overflow(), 0U);
  EXPECT_EQ(h.bucket(5), 0U);
  EXPECT_EQ(h.maxNs(), 0);
}

TEST(LatencyHistogram, SummaryLine) {
  rt::LatencyHistogram h;
  for (int i = 0; i < 29'000; ++i) h.record(35 * kUs);
  for (int i = 0; i < 968; ++i) h.record(52 * kUs);
  for (int i = 0; i < 30; ++i) h.record(125 * kUs);
  h.record(1500 * kUs);
  h.record(2100 * kUs);
  EXPECT_EQ(h.count(), 30'000U);
  EXPECT_EQ(rt::formatSummary(h), "p50 35 us p99 52 us p99.9 125 us max 2100 us n=30000 >1ms: 2");
  EXPECT_EQ(rt::formatSummary(h, 100),
            "p50 35 us p99 52 us p99.9 125 us max 2100 us n=30000 >100us: 32");
}
