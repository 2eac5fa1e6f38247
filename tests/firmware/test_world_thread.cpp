// The simulated world's own thread (world_thread.hpp): it steps the world every period on a
// thread other than the caller's, with the times of its ticks, until stopped; its setup follows
// the loop's (period and CPU, a lower priority). No assertion depends on timing: the test waits for
// the steps it counts.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "mimetic/firmware/daemon/world_thread.hpp"

namespace mimetic::firmware::daemon {
namespace {

// Counts its steps and remembers the thread and the times they came with.
class CountingWorld final : public WorldStep {
 public:
  void step(std::int64_t nowNs) noexcept override {
    if (steps.load() == 0) stepper = std::this_thread::get_id();
    if (nowNs < lastNs) backwards = true;
    lastNs = nowNs;
    steps.fetch_add(1);
    steps.notify_all();
  }
  std::atomic<std::uint64_t> steps{0};
  std::thread::id stepper;
  std::int64_t lastNs = 0;
  bool backwards = false;
};

TEST(WorldThread, StepsTheWorldOnItsOwnThreadUntilStopped) {
  CountingWorld world;
  rt::RtSetup loop;
  loop.periodNs = 1'000'000;
  WorldThread thread(world, worldSetupFor(loop));
  const rt::SetupReport report = thread.start();
  EXPECT_FALSE(report.fatal()) << report.describe();
  for (std::uint64_t seen = world.steps.load(); seen < 5; seen = world.steps.load()) {
    world.steps.wait(seen);
  }
  thread.stop();
  const std::uint64_t steps = world.steps.load();
  EXPECT_NE(world.stepper, std::this_thread::get_id());
  EXPECT_FALSE(world.backwards);
  EXPECT_GT(world.lastNs, 0);
  EXPECT_EQ(thread.stats().ticks, steps);  // one step per tick
  thread.stop();                           // a second stop is harmless
  EXPECT_EQ(world.steps.load(), steps);    // stopped means no more steps
}

TEST(WorldThread, SetupFollowsTheLoopOnItsCpuBelowItsPriority) {
  rt::RtSetup loop;
  loop.periodNs = 4'000'000;
  loop.fifoPriority = 80;
  loop.cpu = 1;
  loop.onFailure = rt::SetupFailurePolicy::kFatal;
  const rt::RtSetup world = worldSetupFor(loop);
  EXPECT_EQ(world.periodNs, 4'000'000);
  EXPECT_EQ(world.fifoPriority, 70);
  EXPECT_EQ(world.cpu, 1);
  EXPECT_FALSE(world.lockMemory);
  EXPECT_EQ(world.onFailure, rt::SetupFailurePolicy::kWarning);

  loop.fifoPriority = 5;  // still real-time, at the bottom
  EXPECT_EQ(worldSetupFor(loop).fifoPriority, 1);
  loop.fifoPriority = 0;  // a loop without SCHED_FIFO: neither has it
  EXPECT_EQ(worldSetupFor(loop).fifoPriority, 0);
}

}  // namespace
}  // namespace mimetic::firmware::daemon
