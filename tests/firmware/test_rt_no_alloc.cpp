// The real-time calls allocate nothing (AllocGuard counts this thread's heap allocations).
#include <gtest/gtest.h>

#include <array>
#include <memory>

#include "alloc_guard.hpp"
#include "mimetic/firmware/rt/black_box.hpp"
#include "mimetic/firmware/rt/latency_histogram.hpp"
#include "mimetic/firmware/rt/latest_value.hpp"
#include "mimetic/firmware/rt/overrun_policy.hpp"
#include "mimetic/firmware/rt/periodic_thread.hpp"
#include "mimetic/firmware/rt/spsc_ring.hpp"

namespace rt = mimetic::firmware::rt;

namespace {
struct Command {
  std::array<double, 30> tau{};
};

class Busy final : public rt::TickHandler {
 public:
  rt::TickVerdict tick(const rt::TickTiming& timing) noexcept override {
    histogram.record(timing.wakeLatencyNs);
    return rt::TickVerdict::kContinue;
  }
  rt::LatencyHistogram histogram;
};
}  // namespace

TEST(RtNoAlloc, BuffersHistogramAndBlackBox) {
  auto ring = std::make_unique<rt::SpscRing<Command, 8>>();
  auto latest = std::make_unique<rt::LatestValue<Command>>();
  auto histogram = std::make_unique<rt::LatencyHistogram>();
  auto box = std::make_unique<rt::BlackBox<Command, 64>>();
  rt::OverrunPolicy policy;
  Command c;
  std::uint64_t sequence = 0;

  mimetic::test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) {
    c.tau[0] = i;
    ring->tryPush(c);
    ring->tryPop(c);
    latest->publish(c);
    latest->readLatest(c, sequence);
    histogram->record(i * 1000);
    box->record(c);
    policy.onTick(i % 2 == 0, 1);
  }
  box->requestDump(1);
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_EQ(histogram->count(), 100U);  // the calls really ran
  EXPECT_EQ(sequence, 100U);
}

TEST(RtNoAlloc, VirtualClockLoopTicks) {
  Busy handler;
  rt::RtSetup setup;
  rt::PeriodicThread loop(handler, setup);
  rt::VirtualClock clock;
  mimetic::test::AllocGuard guard;
  const std::uint64_t ticks = loop.runSynchronously(1000, clock);
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_EQ(ticks, 1000U);
}
