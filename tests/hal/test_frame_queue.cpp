// FrameQueue, the in-process bus's lock-free receive queue: exact capacity whatever its
// rounding, FIFO order, and no frame lost or duplicated with producers on several threads.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "mimetic/hal/can/frame_queue.hpp"

namespace mimetic::hal::can {
namespace {

CanFrame numbered(std::uint32_t producer, std::uint32_t n) {
  CanFrame f;
  f.id = producer;
  f.length = 8;
  for (int b = 0; b < 4; ++b)
    f.data[static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(n >> (8 * b));
  return f;
}

std::uint32_t numberOf(const CanFrame& f) {
  std::uint32_t n = 0;
  for (int b = 0; b < 4; ++b)
    n |= static_cast<std::uint32_t>(f.data[static_cast<std::size_t>(b)]) << (8 * b);
  return n;
}

TEST(FrameQueue, HoldsExactlyItsCapacityInOrderLapAfterLap) {
  for (const std::size_t capacity : {1U, 4U, 5U, 200U}) {
    SCOPED_TRACE(capacity);
    FrameQueue q(capacity);
    EXPECT_EQ(q.capacity(), capacity);
    std::uint32_t next = 0, expected = 0;
    for (int lap = 0; lap < 3; ++lap) {  // past the cell array's wrap
      while (q.push(numbered(0, next))) ++next;
      EXPECT_EQ(q.size(), capacity);
      EXPECT_FALSE(q.push(numbered(0, 999)));  // full: refused, nothing overwritten
      CanFrame f;
      while (q.pop(f)) EXPECT_EQ(numberOf(f), expected++);
      EXPECT_EQ(q.size(), 0U);
      EXPECT_EQ(expected, next);
    }
  }
  EXPECT_THROW(FrameQueue(0), std::invalid_argument);
}

TEST(FrameQueue, ProducersOnSeveralThreadsLoseNothingAndKeepTheirOrder) {
  constexpr std::uint32_t kProducers = 3, kFrames = 20000;
  FrameQueue q(64);
  std::atomic<int> started{0};
  std::vector<std::thread> producers;
  for (std::uint32_t p = 0; p < kProducers; ++p) {
    producers.emplace_back([&, p] {
      started.fetch_add(1);
      for (std::uint32_t n = 0; n < kFrames; ++n) {
        while (!q.push(numbered(p, n))) std::this_thread::yield();  // full: wait for the reader
      }
    });
  }
  std::array<std::uint32_t, kProducers> next{};
  std::uint32_t received = 0;
  CanFrame f;
  while (received < kProducers * kFrames) {
    if (!q.pop(f)) {
      std::this_thread::yield();
      continue;
    }
    ASSERT_LT(f.id, kProducers);
    ASSERT_EQ(numberOf(f), next[f.id]) << "producer " << f.id;  // each producer's order kept
    ++next[f.id];
    ++received;
  }
  for (std::thread& t : producers) t.join();
  EXPECT_FALSE(q.pop(f));
  for (const std::uint32_t n : next) EXPECT_EQ(n, kFrames);
}

}  // namespace
}  // namespace mimetic::hal::can
