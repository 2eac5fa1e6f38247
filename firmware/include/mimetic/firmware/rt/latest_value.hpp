#pragma once
// A "latest value" mailbox between one writer thread and one reader thread (a triple buffer):
// e.g. the damping matrix D from the 50 ms thread to the 2 ms loop, or the newest mocap frame.
// The reader always gets a whole value (never half old, half new) without waiting, and a
// publication sequence number to tell a fresh value from one it has already seen (or to
// compute its age in publications). Older values are overwritten, not queued: use SpscRing
// when every item matters.

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

#include "mimetic/firmware/rt/cache_line.hpp"

namespace mimetic::firmware::rt {

/// T: default constructible and copy assignable; copying it must not allocate or throw (use
/// fixed-size types: std::array, fixed-size Eigen matrices, plain structs).
template <typename T>
class LatestValue {
  static_assert(std::is_default_constructible_v<T> && std::is_copy_assignable_v<T>);

 public:
  /// Writer only. Copies `value` into the writer's private slot, then swaps it in as the
  /// newest. Wait-free (one copy of T, one atomic exchange); real-time safe.
  void publish(const T& value) noexcept {
    Slot& slot = slots_[back_];
    slot.value = value;
    slot.sequence = ++published_;
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<std::uint8_t>(old & kIndexMask);
  }

  /// Writer only. Publications so far (the sequence number of the newest). Real-time safe.
  std::uint64_t publishedCount() const noexcept { return published_; }

  /// Reader only. Copies the newest published value into `out` and its sequence number
  /// (1 for the first publication, counting up) into `sequence`. Returns false, leaving both
  /// untouched, if nothing was published yet. When nothing new arrived since the last call it
  /// returns the same value and sequence again (stale). Wait-free; real-time safe.
  bool readLatest(T& out, std::uint64_t& sequence) noexcept {
    const T* value = latest(sequence);
    if (value == nullptr) return false;
    out = *value;
    return true;
  }

  /// Reader only. Like readLatest but without the copy: the pointer stays valid and unchanged
  /// until the reader's next latest()/readLatest() call; nullptr if nothing was published yet
  /// (sequence untouched). Wait-free; real-time safe.
  const T* latest(std::uint64_t& sequence) noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      // Only the reader clears kFresh, so the exchange below always takes a fresh slot.
      const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = static_cast<std::uint8_t>(old & kIndexMask);
    }
    const Slot& slot = slots_[front_];
    if (slot.sequence == 0) return nullptr;
    sequence = slot.sequence;
    return &slot.value;
  }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;  // middle holds a value the reader has not taken

  struct alignas(kCacheLineBytes) Slot {  // own lines: writer and reader touch different slots
    T value{};
    std::uint64_t sequence = 0;  // 0: never written
  };

  std::array<Slot, 3> slots_{};
  alignas(kCacheLineBytes) std::atomic<std::uint8_t> middle_{1};  // index | kFresh
  alignas(kCacheLineBytes) std::uint8_t back_ = 2;                // writer-private
  std::uint64_t published_ = 0;                                   // writer-private
  alignas(kCacheLineBytes) std::uint8_t front_ = 0;               // reader-private
};

}  // namespace mimetic::firmware::rt
