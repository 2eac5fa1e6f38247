#include "mimetic/firmware/supervisor/transition_log.hpp"

#include "mimetic/firmware/supervisor/supervisor.hpp"

namespace mimetic::firmware::supervisor {

namespace {

constexpr const char* kIgnoredText = "no transition for this event in this state";

// One byte each: from, to, event type, severity, outcome kind, failed condition, alarm code,
// row + 1 (0: no row).
std::uint64_t pack(const LogEntry& e) noexcept {
  const auto byte = [](auto v, unsigned slot) {
    return static_cast<std::uint64_t>(static_cast<std::uint8_t>(v)) << (8U * slot);
  };
  const auto row = static_cast<std::uint8_t>(e.row < 0 ? 0 : e.row + 1);
  return byte(e.from, 0) | byte(e.to, 1) | byte(e.event.type, 2) | byte(e.event.severity, 3) |
         byte(e.kind, 4) | byte(e.failed, 5) | byte(e.event.alarmCode, 6) | byte(row, 7);
}

LogEntry unpack(std::uint64_t tick, std::uint64_t w) noexcept {
  const auto byte = [w](unsigned slot) { return static_cast<std::uint8_t>(w >> (8U * slot)); };
  LogEntry e;
  e.tick = tick;
  e.from = static_cast<State>(byte(0));
  e.to = static_cast<State>(byte(1));
  e.event.type = static_cast<EventType>(byte(2));
  e.event.severity = static_cast<Reaction>(byte(3));
  e.kind = static_cast<OutcomeKind>(byte(4));
  e.failed = static_cast<Condition>(byte(5));
  e.event.alarmCode = byte(6);
  e.row = static_cast<std::int16_t>(static_cast<int>(byte(7)) - 1);
  return e;
}

}  // namespace

const char* LogEntry::why() const noexcept {
  switch (kind) {
    case OutcomeKind::Transitioned:
      if (row >= 0 && static_cast<std::size_t>(row) < kTransitions.size()) {
        return kTransitions[static_cast<std::size_t>(row)].why;
      }
      return "?";
    case OutcomeKind::Rejected:
      return failureText(failed);
    case OutcomeKind::Ignored:
      return kIgnoredText;
  }
  return "?";
}

void TransitionLog::append(const LogEntry& entry) noexcept {
  const std::uint64_t n = written_.load(std::memory_order_relaxed);
  Slot& slot = slots_[n % kCapacity];
  // Seqlock write: mark busy, publish the payload, mark complete.
  slot.seq.store(2 * n + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  slot.tick.store(entry.tick, std::memory_order_relaxed);
  slot.packed.store(pack(entry), std::memory_order_relaxed);
  slot.seq.store(2 * n + 2, std::memory_order_release);
  written_.store(n + 1, std::memory_order_release);
}

std::size_t TransitionLog::size() const noexcept {
  const std::uint64_t n = written();
  return n < kCapacity ? static_cast<std::size_t>(n) : kCapacity;
}

std::uint64_t TransitionLog::oldest() const noexcept {
  const std::uint64_t n = written();
  return n < kCapacity ? 0 : n - kCapacity;
}

bool TransitionLog::read(std::uint64_t sequence, LogEntry& out) const noexcept {
  const Slot& slot = slots_[sequence % kCapacity];
  const std::uint64_t before = slot.seq.load(std::memory_order_acquire);
  if (before != 2 * sequence + 2) return false;  // not written, overwritten, or being written
  const std::uint64_t tick = slot.tick.load(std::memory_order_relaxed);
  const std::uint64_t packed = slot.packed.load(std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_acquire);
  if (slot.seq.load(std::memory_order_relaxed) != before) return false;  // overwritten meanwhile
  out = unpack(tick, packed);
  return true;
}

}  // namespace mimetic::firmware::supervisor
