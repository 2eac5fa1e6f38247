#include "mimetic/hal/can/frame_queue.hpp"

#include <bit>
#include <stdexcept>

namespace mimetic::hal::can {

FrameQueue::FrameQueue(std::size_t capacity)
    : capacity_(capacity),
      mask_(std::bit_ceil(capacity < 1 ? std::size_t{1} : capacity) - 1),
      cells_(std::make_unique<Cell[]>(mask_ + 1)) {
  if (capacity == 0) throw std::invalid_argument("FrameQueue: capacity must be at least 1");
  for (std::uint64_t i = 0; i <= mask_; ++i) cells_[i].sequence.store(i, std::memory_order_relaxed);
}

bool FrameQueue::push(const CanFrame& frame) noexcept {
  std::uint64_t pos = tail_.load(std::memory_order_relaxed);
  Cell* cell = nullptr;
  for (;;) {
    // The exact capacity (the cell array may be larger, rounded up to a power of two). A pos
    // read before the consumer passed it is stale: the sequence check below reloads it.
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    if (pos >= head && pos - head >= capacity_) return false;
    cell = &cells_[pos & mask_];
    const std::uint64_t seq = cell->sequence.load(std::memory_order_acquire);
    const auto diff = static_cast<std::int64_t>(seq - pos);
    if (diff == 0) {
      // The cell is free for position pos: claim it (another producer may have first).
      if (tail_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
    } else if (diff < 0) {
      return false;  // the cell still holds a frame a lap behind: full
    } else {
      pos = tail_.load(std::memory_order_relaxed);  // another producer took pos
    }
  }
  cell->frame = frame;
  cell->sequence.store(pos + 1, std::memory_order_release);  // the consumer's turn
  return true;
}

bool FrameQueue::pop(CanFrame& frame) noexcept {
  std::uint64_t pos = head_.load(std::memory_order_relaxed);
  Cell* cell = nullptr;
  for (;;) {
    cell = &cells_[pos & mask_];
    const std::uint64_t seq = cell->sequence.load(std::memory_order_acquire);
    const auto diff = static_cast<std::int64_t>(seq - (pos + 1));
    if (diff == 0) {
      if (head_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
    } else if (diff < 0) {
      return false;  // not written yet: empty
    } else {
      pos = head_.load(std::memory_order_relaxed);
    }
  }
  frame = cell->frame;
  cell->sequence.store(pos + mask_ + 1, std::memory_order_release);  // free for the next lap
  return true;
}

std::size_t FrameQueue::size() const noexcept {
  const std::uint64_t head = head_.load(std::memory_order_acquire);
  const std::uint64_t tail = tail_.load(std::memory_order_acquire);
  return tail > head ? static_cast<std::size_t>(tail - head) : 0;
}

}  // namespace mimetic::hal::can
