#pragma once
// A bounded lock-free queue of CAN frames with any number of producers and consumers
// (D. Vyukov's bounded MPMC queue: each cell carries a sequence number that says whose turn it
// is). The in-process bus's receive queues: the endpoints of a bus may send from different
// threads (the firmware's loop and the simulated robot's), and none of them may take a lock.
// Capacity is exact: a push beyond it fails, as a full socket buffer drops the frame.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "mimetic/hal/can/can_frame.hpp"

namespace mimetic::hal::can {

class FrameQueue {
 public:
  /// Room for `capacity` frames (>= 1), allocated here.
  explicit FrameQueue(std::size_t capacity);

  /// Appends `frame`; false when the queue holds `capacity` frames. Lock-free, real-time safe.
  bool push(const CanFrame& frame) noexcept;
  /// Takes the oldest frame; false when empty. Lock-free, real-time safe.
  bool pop(CanFrame& frame) noexcept;
  /// Frames queued (exact when no push or pop runs at the same time).
  std::size_t size() const noexcept;
  std::size_t capacity() const noexcept { return capacity_; }

 private:
  struct Cell {
    std::atomic<std::uint64_t> sequence{0};
    CanFrame frame;
  };

  alignas(64) std::atomic<std::uint64_t> tail_{0};  // next push position (producers' line)
  alignas(64) std::atomic<std::uint64_t> head_{0};  // next pop position (the consumer's line)
  std::size_t capacity_;
  std::uint64_t mask_;  // the cell array's size (a power of two >= capacity) - 1
  std::unique_ptr<Cell[]> cells_;
};

}  // namespace mimetic::hal::can
