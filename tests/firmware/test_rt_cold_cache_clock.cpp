// ColdCacheClock: virtual time like VirtualClock (a wait jumps to its deadline, never back),
// every wait an eviction, and a loop on it ticks exactly on its deadlines. What the evictions
// do to the caches is measured by `mimetic experiment interaction --cold-ticks`, not here.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>

#include "mimetic/firmware/rt/cold_cache_clock.hpp"
#include "mimetic/firmware/rt/periodic_thread.hpp"

namespace rt = mimetic::firmware::rt;

namespace {

class CountingHandler final : public rt::TickHandler {
 public:
  rt::TickVerdict tick(const rt::TickTiming& timing) noexcept override {
    lastWakeNs = timing.wakeNs;
    ++ticks;
    return rt::TickVerdict::kContinue;
  }
  std::int64_t lastWakeNs = 0;
  std::uint64_t ticks = 0;
};

}  // namespace

TEST(ColdCacheClock, AWaitJumpsToItsDeadlineAndEvicts) {
  rt::ColdCacheClock clock(1'000, 1u << 20);
  EXPECT_EQ(clock.nowNs(), 1'000);
  EXPECT_EQ(clock.evictions(), 0U);
  clock.sleepUntilNs(5'000);
  EXPECT_EQ(clock.nowNs(), 5'000);
  EXPECT_EQ(clock.evictions(), 1U);
  clock.sleepUntilNs(2'000);  // passed: no time goes back, the caches are emptied all the same
  EXPECT_EQ(clock.nowNs(), 5'000);
  EXPECT_EQ(clock.evictions(), 2U);
}

TEST(ColdCacheClock, ALoopOnItTicksOnItsDeadlinesWithAnEvictionBeforeEach) {
  CountingHandler handler;
  rt::RtSetup setup;
  setup.periodNs = 2'000'000;
  setup.lockMemory = false;
  rt::PeriodicThread loop(handler, setup);
  rt::ColdCacheClock clock(0, 1u << 20);
  EXPECT_EQ(loop.runSynchronously(20, clock), 20U);
  EXPECT_EQ(handler.ticks, 20U);
  EXPECT_EQ(handler.lastWakeNs, 20 * 2'000'000);
  EXPECT_GE(clock.evictions(), 20U);
  EXPECT_EQ(loop.stats().overruns.totalOverruns(), 0U);
}

TEST(ColdCacheClock, AnEmptyBufferIsRefused) {
  EXPECT_THROW(rt::ColdCacheClock(0, 0), std::invalid_argument);
}
