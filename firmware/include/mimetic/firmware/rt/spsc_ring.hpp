#pragma once
// A bounded lock-free queue between exactly one producer thread and one consumer thread, the
// way the loop hands data to and from the non-real-time threads. Capacity is fixed at compile
// time and all storage lives inside the object, so it never allocates after construction.
// Both ends are wait-free: a full or empty ring returns false at once, the caller decides
// what to do (the real-time side drops or keeps its stale value, it never waits).

#include <array>
#include <atomic>
#include <cstddef>
#include <type_traits>

#include "mimetic/firmware/rt/cache_line.hpp"

namespace mimetic::firmware::rt {

/// Single-producer/single-consumer ring of N elements of T.
/// T: trivially copyable and default constructible (copied by assignment into preallocated
/// slots). N: a power of two (the index wraps with a mask); all N slots are usable.
template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "SpscRing capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing elements are copied as bytes");
  static_assert(std::is_default_constructible_v<T>, "SpscRing preallocates its slots");

 public:
  /// Producer only. Copies `value` in; false when the ring is full. Real-time safe.
  bool tryPush(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tailCache_ == N) {
      // Looks full: refresh our copy of the consumer's index (one shared-line read, only here).
      tailCache_ = tail_.load(std::memory_order_acquire);
      if (head - tailCache_ == N) return false;
    }
    slots_[head & kMask] = value;
    head_.store(head + 1, std::memory_order_release);  // publishes the slot to the consumer
    return true;
  }

  /// Consumer only. Moves the oldest element into `out`; false (out untouched) when empty.
  /// Real-time safe.
  bool tryPop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == headCache_) {
      headCache_ = head_.load(std::memory_order_acquire);
      if (tail == headCache_) return false;
    }
    out = slots_[tail & kMask];
    tail_.store(tail + 1, std::memory_order_release);  // hands the slot back to the producer
    return true;
  }

  /// Elements waiting, approximate when the other side is active (exact when it is idle).
  /// Either side or a third thread may call it. Real-time safe.
  std::size_t size() const noexcept {
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    const std::size_t head = head_.load(std::memory_order_acquire);
    return head >= tail ? head - tail : 0;  // a stale head read can lag the tail
  }
  bool empty() const noexcept { return size() == 0; }
  static constexpr std::size_t capacity() noexcept { return N; }

 private:
  static constexpr std::size_t kMask = N - 1;

  // Indices count up forever (wrapping at 2^64 keeps head - tail correct because N divides
  // 2^64). Each side's index and its cached copy of the other side's share one line.
  alignas(kCacheLineBytes) std::atomic<std::size_t> head_{0};  // written by the producer
  std::size_t tailCache_ = 0;                                  // producer-private
  alignas(kCacheLineBytes) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t headCache_ = 0;                                  // consumer-private
  alignas(kCacheLineBytes) std::array<T, N> slots_{};
};

}  // namespace mimetic::firmware::rt
