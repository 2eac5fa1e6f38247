// LatestValue: whole values only (no tearing), monotonic sequence, stale vs fresh.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "mimetic/firmware/rt/latest_value.hpp"

namespace rt = mimetic::firmware::rt;

namespace {
struct Frame {
  std::array<std::uint64_t, 32> fields{};  // 256 bytes: a torn copy would mix two values
};
Frame frameOf(std::uint64_t v) {
  Frame f;
  f.fields.fill(v);
  return f;
}
}  // namespace

TEST(LatestValue, NothingPublishedReadsFalseAndLeavesOutputs) {
  rt::LatestValue<int> box;
  int out = 7;
  std::uint64_t sequence = 99;
  EXPECT_FALSE(box.readLatest(out, sequence));
  EXPECT_EQ(out, 7);
  EXPECT_EQ(sequence, 99U);
}

TEST(LatestValue, NewestWinsAndRepeatedReadIsStale) {
  rt::LatestValue<int> box;
  box.publish(1);
  box.publish(2);
  box.publish(3);
  EXPECT_EQ(box.publishedCount(), 3U);
  int out = 0;
  std::uint64_t sequence = 0;
  ASSERT_TRUE(box.readLatest(out, sequence));
  EXPECT_EQ(out, 3);
  EXPECT_EQ(sequence, 3U);
  ASSERT_TRUE(box.readLatest(out, sequence));  // nothing new: same value, same sequence
  EXPECT_EQ(out, 3);
  EXPECT_EQ(sequence, 3U);
  box.publish(4);
  std::uint64_t seen = 0;
  const int* ref = box.latest(seen);
  ASSERT_NE(ref, nullptr);
  EXPECT_EQ(*ref, 4);
  EXPECT_EQ(seen, 4U);
}

TEST(LatestValue, ConcurrentWriterNeverTearsAndSequenceIsMonotonic) {
  constexpr std::uint64_t kPublications = 200'000;
  static rt::LatestValue<Frame> box;
  std::atomic<bool> done{false};
  std::thread writer([&done] {
    for (std::uint64_t v = 1; v <= kPublications; ++v) box.publish(frameOf(v));
    done.store(true, std::memory_order_release);
  });
  std::uint64_t torn = 0;
  std::uint64_t wrongSequence = 0;
  std::uint64_t backwards = 0;
  std::uint64_t last = 0;
  std::uint64_t reads = 0;
  Frame frame;
  auto check = [&] {
    std::uint64_t sequence = 0;
    if (!box.readLatest(frame, sequence)) return;
    ++reads;
    for (std::uint64_t f : frame.fields) {
      if (f != frame.fields[0]) {
        ++torn;
        break;
      }
    }
    if (frame.fields[0] != sequence) ++wrongSequence;  // the writer published value == sequence
    if (sequence < last) ++backwards;
    last = sequence;
  };
  while (!done.load(std::memory_order_acquire)) check();
  writer.join();
  check();
  EXPECT_GT(reads, 0U);
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(wrongSequence, 0U);
  EXPECT_EQ(backwards, 0U);
  EXPECT_EQ(last, kPublications);  // after the writer ends the reader sees the final value
}
