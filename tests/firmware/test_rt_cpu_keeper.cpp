// The loop's CPU to itself: reserveCpuForLoop keeps the threads created afterwards off it, and
// CpuKeeper spins on it at SCHED_IDLE. Checked through the kernel's view of the threads (their
// affinity and policy), on whichever CPUs this machine lets the test use.
#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <string>
#include <thread>

#include "mimetic/firmware/rt/cpu_keeper.hpp"
#include "mimetic/firmware/rt/periodic_thread.hpp"
#include "mimetic/firmware/rt/rt_setup.hpp"

namespace rt = mimetic::firmware::rt;

namespace {

cpu_set_t affinityOf(pthread_t thread) {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(pthread_getaffinity_np(thread, sizeof set, &set), 0);
  return set;
}

int firstCpuOf(const cpu_set_t& set) {
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(static_cast<std::size_t>(c), &set)) return c;
  }
  return -1;
}

}  // namespace

TEST(CpuKeeper, SpinsOnlyOnItsCpuAtIdlePriorityUntilStopped) {
  const int cpu = firstCpuOf(affinityOf(pthread_self()));
  ASSERT_GE(cpu, 0);
  rt::CpuKeeper keeper;
  const rt::StepReport report = keeper.start(cpu);
  ASSERT_EQ(report.outcome, rt::StepOutcome::kSucceeded) << report.message;
  EXPECT_NE(report.message.find("CPU " + std::to_string(cpu)), std::string::npos);
  ASSERT_TRUE(keeper.running());

  int policy = -1;
  sched_param param{};
  ASSERT_EQ(pthread_getschedparam(keeper.nativeHandle(), &policy, &param), 0);
  EXPECT_EQ(policy, SCHED_IDLE);
  const cpu_set_t set = affinityOf(keeper.nativeHandle());
  EXPECT_EQ(CPU_COUNT(&set), 1);
  EXPECT_TRUE(CPU_ISSET(static_cast<std::size_t>(cpu), &set));
  // It spins (this thread sleeps, so the CPU is free for it).
  while (keeper.spins() == 0) std::this_thread::yield();
  EXPECT_THROW(keeper.start(cpu), std::logic_error);

  keeper.stop();
  EXPECT_FALSE(keeper.running());
  const std::uint64_t spins = keeper.spins();
  std::this_thread::yield();
  EXPECT_EQ(keeper.spins(), spins);  // joined: nothing counts any more
}

// A normal thread on the keeper's CPU takes it (SCHED_IDLE yields to it): the keeper counts
// that as time taken from the loop's CPU, since no loop ticked.
TEST(CpuKeeper, CountsTheTimeAnotherThreadTakesFromItsCpu) {
  const int cpu = firstCpuOf(affinityOf(pthread_self()));
  ASSERT_GE(cpu, 0);
  rt::CpuKeeper keeper;
  ASSERT_EQ(keeper.start(cpu).outcome, rt::StepOutcome::kSucceeded);
  while (keeper.spins() == 0) std::this_thread::yield();
  std::thread busy([cpu] {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(cpu), &set);
    ASSERT_EQ(pthread_setaffinity_np(pthread_self(), sizeof set, &set), 0);
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    while (std::chrono::steady_clock::now() < until) {
    }
  });
  busy.join();
  keeper.stop();
  const rt::StolenTime& stolen = keeper.stolenWhileSleeping();
  EXPECT_GE(stolen.over50us, 1U);
  EXPECT_GE(stolen.over20us, stolen.over50us);
  EXPECT_GT(stolen.longestNs, 50'000);
  EXPECT_GT(stolen.seconds, 0.0);
}

// A periodic thread that shares the CPU by design (--sim's world thread) is watched like the
// loop: the time its ticks take is not counted as taken. One tick of 50 ms at SCHED_FIFO, which
// the keeper cannot interrupt, would otherwise be a 50 ms gap.
namespace {
class BusyTick final : public rt::TickHandler {
 public:
  rt::TickVerdict tick(const rt::TickTiming&) noexcept override {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    while (std::chrono::steady_clock::now() < until) {
    }
    return rt::TickVerdict::kStop;
  }
};
}  // namespace

TEST(CpuKeeper, TheTicksOfAWatchedNeighbourAreNotTakenTime) {
  const int cpu = firstCpuOf(affinityOf(pthread_self()));
  ASSERT_GE(cpu, 0);
  BusyTick busy;
  rt::RtSetup setup;
  setup.periodNs = 1'000'000;
  setup.fifoPriority = 1;
  setup.cpu = cpu;
  setup.onFailure = rt::SetupFailurePolicy::kFatal;
  rt::PeriodicThread neighbour(busy, setup);
  rt::CpuKeeper keeper;
  ASSERT_EQ(keeper.start(cpu, nullptr, &neighbour).outcome, rt::StepOutcome::kSucceeded);
  while (keeper.spins() == 0) std::this_thread::yield();
  const rt::SetupReport report = neighbour.start();
  if (report.fatal()) {
    keeper.stop();
    GTEST_SKIP() << "SCHED_FIFO refused here: " << report.describe();
  }
  neighbour.join();
  keeper.stop();
  ASSERT_EQ(neighbour.ticksCompleted(), 1U);
  EXPECT_LT(keeper.stolenWhileSleeping().longestNs, 40'000'000);  // the tick was not counted
}

// The bookkeeping alone, spin by spin, in nanoseconds.
TEST(TakenTimeCounter, AGapWithNoTickEndingInsideCountsAsTaken) {
  rt::TakenTimeCounter c;
  c.start(0, 0);
  c.onSpin(0, 100, 0);
  c.onSpin(0, 30'100, 0);  // 30 us, no tick: taken
  c.onSpin(0, 30'200, 0);
  c.onSpin(0, 90'200, 0);  // 60 us: taken, over 50 us too
  const rt::StolenTime r = c.result();
  EXPECT_EQ(r.over20us, 2u);
  EXPECT_EQ(r.over50us, 1u);
  EXPECT_EQ(r.longestNs, 60'000);
  EXPECT_DOUBLE_EQ(r.seconds, 90'200e-9);
}

TEST(TakenTimeCounter, ATickThatPreemptedBetweenTheClockAndTheCountReadIsNotTaken) {
  // The spin at 100 ns read the clock, then the loop preempted it for a 30 us tick, so its
  // count read after the clock already holds that tick. The gap to the next spin contains
  // the tick: not taken. (Comparing only counts read after the clock, it was.)
  rt::TakenTimeCounter c;
  c.start(0, 0);
  c.onSpin(0, 100, 1);
  c.onSpin(1, 30'100, 1);
  EXPECT_EQ(c.result().over20us, 0u);
  c.onSpin(1, 60'100, 1);  // the next 30 us gap has no tick: taken
  EXPECT_EQ(c.result().over20us, 1u);
}

TEST(TakenTimeCounter, ATickBetweenTheCountReadAndTheClockIsNotTakenEither) {
  rt::TakenTimeCounter c;
  c.start(0, 0);
  c.onSpin(0, 100, 0);
  c.onSpin(0, 30'100, 1);  // the tick ended after the count read before this clock read
  EXPECT_EQ(c.result().over20us, 0u);
}

TEST(CpuKeeper, ACpuTheProcessCannotUseIsRefusedWithTheReason) {
  rt::CpuKeeper keeper;
  const rt::StepReport report = keeper.start(1023);
  EXPECT_EQ(report.outcome, rt::StepOutcome::kFailed);
  EXPECT_NE(report.error, 0);
  EXPECT_NE(report.message.find("CPU 1023"), std::string::npos) << report.message;
  EXPECT_NE(report.message.find("no such CPU"), std::string::npos) << report.message;
  EXPECT_FALSE(keeper.running());
}

TEST(CpuKeeper, NoCpuMeansNoSpinner) {
  rt::CpuKeeper keeper;
  EXPECT_EQ(keeper.start(-1).outcome, rt::StepOutcome::kSkipped);
  EXPECT_FALSE(keeper.running());
}

TEST(ReserveCpuForLoop, ThreadsCreatedAfterwardsStayOffTheLoopsCpu) {
  std::thread scratch([] {  // the reservation stays with this thread and its children
    const cpu_set_t allowed = affinityOf(pthread_self());
    const int cpu = firstCpuOf(allowed);
    const rt::StepReport report = rt::reserveCpuForLoop(cpu);
    if (CPU_COUNT(&allowed) < 2) {
      EXPECT_EQ(report.outcome, rt::StepOutcome::kFailed);
      EXPECT_NE(report.message.find("the only CPU"), std::string::npos) << report.message;
      return;
    }
    ASSERT_EQ(report.outcome, rt::StepOutcome::kSucceeded) << report.message;
    cpu_set_t child;
    CPU_ZERO(&child);
    std::thread([&] { child = affinityOf(pthread_self()); }).join();
    EXPECT_FALSE(CPU_ISSET(static_cast<std::size_t>(cpu), &child));
    EXPECT_EQ(CPU_COUNT(&child), CPU_COUNT(&allowed) - 1);
    // The loop thread may still pin itself there (the keeper does the same).
    EXPECT_EQ(rt::pinToCpu(cpu).outcome, rt::StepOutcome::kSucceeded);
  });
  scratch.join();
}

TEST(ReserveCpuForLoop, ACpuTheProcessCannotUseIsRefusedAndNoCpuIsSkipped) {
  std::thread scratch([] {
    const cpu_set_t before = affinityOf(pthread_self());
    const rt::StepReport report = rt::reserveCpuForLoop(1023);
    EXPECT_EQ(report.outcome, rt::StepOutcome::kFailed);
    EXPECT_NE(report.message.find("not among the"), std::string::npos) << report.message;
    const cpu_set_t after = affinityOf(pthread_self());
    EXPECT_TRUE(CPU_EQUAL(&before, &after));  // a refusal changes nothing
    EXPECT_EQ(rt::reserveCpuForLoop(-1).outcome, rt::StepOutcome::kSkipped);
  });
  scratch.join();
}
