// SpscRing: order and no loss across threads, and the full/empty edges.
#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

#include "mimetic/firmware/rt/spsc_ring.hpp"

namespace rt = mimetic::firmware::rt;

TEST(SpscRing, EmptyRingPopsNothingAndLeavesOutputUntouched) {
  rt::SpscRing<int, 4> ring;
  int out = 42;
  EXPECT_FALSE(ring.tryPop(out));
  EXPECT_EQ(out, 42);
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(ring.size(), 0U);
}

TEST(SpscRing, AllSlotsUsableThenFullRefusesWithoutOverwriting) {
  rt::SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.tryPush(i)) << i;
  EXPECT_EQ(ring.size(), 4U);
  EXPECT_FALSE(ring.tryPush(99));
  int out = -1;
  ASSERT_TRUE(ring.tryPop(out));
  EXPECT_EQ(out, 0);
  EXPECT_TRUE(ring.tryPush(4));  // one slot freed, one push accepted
  EXPECT_FALSE(ring.tryPush(5));
  for (int expected = 1; expected <= 4; ++expected) {
    ASSERT_TRUE(ring.tryPop(out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(ring.tryPop(out));
}

TEST(SpscRing, WrapsAroundManyTimesInOrder) {
  rt::SpscRing<std::uint32_t, 8> ring;
  std::uint32_t next = 0;
  std::uint32_t expected = 0;
  for (int round = 0; round < 1000; ++round) {
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(ring.tryPush(next++));
    for (int k = 0; k < 5; ++k) {
      std::uint32_t out = 0;
      ASSERT_TRUE(ring.tryPop(out));
      ASSERT_EQ(out, expected++);
    }
  }
  EXPECT_TRUE(ring.empty());
}

TEST(SpscRing, ProducerAndConsumerThreadsMillionItemsInOrderNoLoss) {
  constexpr std::uint64_t kItems = 1'000'000;
  static rt::SpscRing<std::uint64_t, 64> ring;  // small: the full and empty paths run often
  std::thread producer([] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (ring.tryPush(i)) {
        ++i;
      } else {
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t outOfOrder = 0;
  while (expected < kItems) {
    std::uint64_t value = 0;
    if (!ring.tryPop(value)) {
      std::this_thread::yield();
      continue;
    }
    if (value != expected) ++outOfOrder;
    expected = value + 1;
  }
  producer.join();
  EXPECT_EQ(outOfOrder, 0U);
  EXPECT_EQ(expected, kItems);
  EXPECT_TRUE(ring.empty());
}
