// PeriodicThread: the synchronous virtual-clock mode (exact ticks, deadlines, overrun resync)
// and a short real run on its own thread. No assertion on latency values.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "mimetic/firmware/rt/periodic_thread.hpp"

namespace rt = mimetic::firmware::rt;

namespace {

constexpr std::int64_t kPeriod = 2'000'000;

// Records every timing it sees; optionally "computes" for a while on a virtual clock.
class Recorder final : public rt::TickHandler {
 public:
  explicit Recorder(std::size_t capacity) { seen.reserve(capacity); }
  rt::TickVerdict tick(const rt::TickTiming& timing) noexcept override {
    if (seen.size() < seen.capacity()) seen.push_back(timing);
    if (clock != nullptr && timing.index < computeNs.size())
      clock->advanceNs(computeNs[timing.index]);
    return timing.index + 1 == stopAfter ? rt::TickVerdict::kStop : rt::TickVerdict::kContinue;
  }
  std::vector<rt::TickTiming> seen;
  rt::VirtualClock* clock = nullptr;
  std::vector<std::int64_t> computeNs;  // per tick index
  std::uint64_t stopAfter = 0;          // 0: never
};

rt::RtSetup periodOf(std::int64_t ns) {
  rt::RtSetup setup;
  setup.periodNs = ns;
  setup.lockMemory = false;
  return setup;
}

}  // namespace

TEST(PeriodicThread, VirtualClockRunsExactlyNTicksOnTheirDeadlines) {
  Recorder handler(100);
  rt::PeriodicThread loop(handler, periodOf(kPeriod));
  rt::VirtualClock clock(1'000'000'000);
  EXPECT_EQ(loop.runSynchronously(50, clock), 50U);
  ASSERT_EQ(handler.seen.size(), 50U);
  for (std::uint64_t i = 0; i < 50; ++i) {
    const rt::TickTiming& t = handler.seen[i];
    EXPECT_EQ(t.index, i);
    EXPECT_EQ(t.scheduledNs, 1'000'000'000 + static_cast<std::int64_t>(i + 1) * kPeriod);
    EXPECT_EQ(t.wakeNs, t.scheduledNs);
    EXPECT_EQ(t.wakeLatencyNs, 0);
    EXPECT_EQ(t.missedPeriods, 0U);
  }
  EXPECT_EQ(loop.ticksCompleted(), 50U);
  EXPECT_EQ(loop.stats().ticks, 50U);
  EXPECT_EQ(loop.stats().wakeLatency.count(), 50U);
  EXPECT_EQ(loop.stats().compute.count(), 50U);
  EXPECT_EQ(loop.stats().overruns.totalOverruns(), 0U);
  EXPECT_EQ(clock.nowNs(), 1'000'000'000 + 50 * kPeriod);  // no time passes beyond the deadlines
}

TEST(PeriodicThread, HandlerStopEndsTheRunAfterThatTick) {
  Recorder handler(100);
  handler.stopAfter = 7;
  rt::PeriodicThread loop(handler, periodOf(kPeriod));
  rt::VirtualClock clock;
  EXPECT_EQ(loop.runSynchronously(100, clock), 7U);
  EXPECT_EQ(handler.seen.size(), 7U);
}

TEST(PeriodicThread, OverrunResyncsToNextFutureDeadlineAndCountsMissedPeriods) {
  Recorder handler(20);
  rt::VirtualClock clock(0);
  handler.clock = &clock;
  // Tick 3 computes 2.5 periods: it ends at 4P + 2.5P = 6.5P, past the deadlines 5P and 6P.
  handler.computeNs.assign(10, 100'000);
  handler.computeNs[3] = 5 * kPeriod / 2;
  rt::PeriodicThread loop(handler, periodOf(kPeriod));
  ASSERT_EQ(loop.runSynchronously(6, clock), 6U);
  const auto& seen = handler.seen;
  EXPECT_EQ(seen[3].scheduledNs, 4 * kPeriod);
  EXPECT_EQ(seen[4].scheduledNs, 7 * kPeriod);  // the first deadline after 6.5P
  EXPECT_EQ(seen[4].missedPeriods, 2U);
  EXPECT_EQ(seen[4].previousComputeNs, 5 * kPeriod / 2);
  EXPECT_EQ(seen[4].overrunStreak, 1U);
  EXPECT_EQ(seen[5].scheduledNs, 8 * kPeriod);
  EXPECT_EQ(seen[5].missedPeriods, 0U);
  EXPECT_EQ(seen[5].overrunStreak, 0U);
  const rt::LoopStats& stats = loop.stats();
  EXPECT_EQ(stats.overruns.totalOverruns(), 1U);
  EXPECT_EQ(stats.overruns.missedPeriods(), 2U);
  EXPECT_FALSE(stats.overruns.faulted());
  EXPECT_EQ(stats.compute.maxNs(), 5 * kPeriod / 2);
}

TEST(PeriodicThread, ConsecutiveOverrunsReachTheHandlerAsFault) {
  Recorder handler(20);
  rt::VirtualClock clock(0);
  handler.clock = &clock;
  handler.computeNs.assign(10, kPeriod + 1);  // every tick ends just after the next deadline
  rt::RtSetup setup = periodOf(kPeriod);
  setup.overrunFaultAfter = 3;
  rt::PeriodicThread loop(handler, setup);
  ASSERT_EQ(loop.runSynchronously(5, clock), 5U);
  EXPECT_FALSE(handler.seen[2].overrunFault);
  EXPECT_TRUE(handler.seen[3].overrunFault);  // ticks 0, 1, 2 overran
  EXPECT_EQ(handler.seen[3].overrunStreak, 3U);
  EXPECT_TRUE(loop.stats().overruns.faulted());
  EXPECT_EQ(loop.stats().overruns.longestStreak(), 5U);
}

TEST(PeriodicThread, EachRunStartsFresh) {
  Recorder handler(100);
  rt::PeriodicThread loop(handler, periodOf(kPeriod));
  rt::VirtualClock clock;
  loop.runSynchronously(10, clock);
  loop.runSynchronously(4, clock);
  EXPECT_EQ(loop.stats().ticks, 4U);
  EXPECT_EQ(loop.stats().compute.count(), 4U);
  EXPECT_EQ(handler.seen.back().index, 3U);
}

TEST(PeriodicThread, RejectsNonPositivePeriod) {
  Recorder handler(1);
  EXPECT_THROW(rt::PeriodicThread(handler, periodOf(0)), std::invalid_argument);
}

TEST(PeriodicThread, RealThreadRunsThirtyOneMillisecondTicks) {
  Recorder handler(64);
  handler.stopAfter = 30;
  rt::PeriodicThread loop(handler, periodOf(1'000'000));
  const rt::SetupReport report = loop.start();
  ASSERT_FALSE(report.fatal()) << report.describe();
  loop.join();
  EXPECT_EQ(loop.ticksCompleted(), 30U);
  ASSERT_EQ(handler.seen.size(), 30U);
  for (std::uint64_t i = 0; i < 30; ++i) {
    EXPECT_EQ(handler.seen[i].index, i);
    if (i > 0) {
      EXPECT_GT(handler.seen[i].scheduledNs, handler.seen[i - 1].scheduledNs);
    }
    EXPECT_GE(handler.seen[i].wakeNs, handler.seen[i].scheduledNs);  // never early
  }
  EXPECT_EQ(loop.stats().wakeLatency.count(), 30U);
  EXPECT_EQ(loop.stats().compute.count(), 30U);
}

TEST(PeriodicThread, RequestStopEndsARunningThread) {
  Recorder handler(0);
  rt::PeriodicThread loop(handler, periodOf(1'000'000));
  ASSERT_FALSE(loop.start().fatal());
  EXPECT_TRUE(loop.joinable());
  while (loop.ticksCompleted() < 5) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_THROW(loop.start(), std::logic_error);
  rt::VirtualClock clock;
  EXPECT_THROW(loop.runSynchronously(1, clock), std::logic_error);
  loop.requestStop();
  loop.join();
  EXPECT_FALSE(loop.joinable());
  const std::uint64_t ticks = loop.ticksCompleted();
  EXPECT_GE(ticks, 5U);
  EXPECT_EQ(loop.stats().ticks, ticks);
}

TEST(FirstDeadlineOnGrid, IsTheFirstGridPointAfterNowOnEitherSideOfTheAnchor) {
  EXPECT_EQ(rt::firstDeadlineOnGrid(1'000, 100, 1'000), 1'100);  // on a grid point: the next
  EXPECT_EQ(rt::firstDeadlineOnGrid(1'000, 100, 1'050), 1'100);
  EXPECT_EQ(rt::firstDeadlineOnGrid(1'000, 100, 1'199), 1'200);
  EXPECT_EQ(rt::firstDeadlineOnGrid(1'000, 100, 950), 1'000);  // before the anchor
  EXPECT_EQ(rt::firstDeadlineOnGrid(1'000, 100, 900), 1'000);
  EXPECT_EQ(rt::firstDeadlineOnGrid(1'000, 100, 899), 900);
  EXPECT_EQ(rt::firstDeadlineOnGrid(1'000, 100, 1), 100);
}

TEST(PeriodicThread, AnAnchoredThreadTicksOnItsGridWhenStartedLate) {
  // Anchored 10.5 periods in the past: the deadlines keep the anchor's phase.
  Recorder handler(8);
  handler.stopAfter = 5;
  rt::PeriodicThread loop(handler, periodOf(kPeriod));
  const std::int64_t anchor = rt::MonotonicClock{}.nowNs() - 21 * kPeriod / 2;
  ASSERT_FALSE(loop.start(anchor).fatal());
  loop.join();
  ASSERT_EQ(handler.seen.size(), 5U);
  for (const rt::TickTiming& t : handler.seen) {
    EXPECT_EQ((t.scheduledNs - anchor) % kPeriod, 0) << t.index;  // resyncs stay on it too
  }
}

namespace {
// Asks its own loop for a phase shift in tick `at` (a thread asking mid-run, as the keeper does).
class ShiftingRecorder final : public rt::TickHandler {
 public:
  rt::TickVerdict tick(const rt::TickTiming& timing) noexcept override {
    seen.push_back(timing.scheduledNs);
    if (timing.index == at && loop != nullptr) loop->shiftPhase(shiftNs);
    return rt::TickVerdict::kContinue;
  }
  std::vector<std::int64_t> seen;
  rt::PeriodicThread* loop = nullptr;
  std::uint64_t at = 0;
  std::int64_t shiftNs = 0;
};
}  // namespace

TEST(PeriodicThread, APhaseShiftMovesTheDeadlinesInBoundedStepsThenTheGridHolds) {
  for (const std::int64_t shift : {5'500, -3'000}) {
    ShiftingRecorder handler;
    handler.seen.reserve(16);
    rt::PeriodicThread loop(handler, periodOf(kPeriod));
    handler.loop = &loop;
    handler.at = 2;
    handler.shiftNs = shift;
    rt::VirtualClock clock(0);
    ASSERT_EQ(loop.runSynchronously(10, clock), 10U);
    std::vector<std::int64_t> steps;
    for (std::size_t i = 1; i < handler.seen.size(); ++i) {
      steps.push_back(handler.seen[i] - handler.seen[i - 1] - kPeriod);
    }
    const std::int64_t s =
        shift > 0 ? rt::PeriodicThread::kMaxPhaseStepNs : -rt::PeriodicThread::kMaxPhaseStepNs;
    const std::vector<std::int64_t> expected =
        shift > 0 ? std::vector<std::int64_t>{0, 0, s, s, 1'500, 0, 0, 0, 0}
                  : std::vector<std::int64_t>{0, 0, s, -1'000, 0, 0, 0, 0, 0};
    EXPECT_EQ(steps, expected) << "shift " << shift;
    EXPECT_EQ(loop.pendingPhaseShiftNs(), 0);
    // The grid moved by the whole shift; phaseNs() is the next deadline's phase.
    EXPECT_EQ(handler.seen.back(), 10 * kPeriod + shift);
    EXPECT_EQ(loop.phaseNs(), ((11 * kPeriod + shift) % kPeriod + kPeriod) % kPeriod);
  }
}
