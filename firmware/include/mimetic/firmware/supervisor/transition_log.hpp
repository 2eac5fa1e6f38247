#pragma once
// A fixed-capacity ring of the supervisor's transitions and refusals, written by the real-time
// thread and readable by any other thread (the shell, the black-box writer) by sequence number.
//
// Concurrency: single writer, any number of readers, no locks. Each slot is a seqlock whose
// payload is two std::atomic<uint64_t> words (an entry is bit-packed into them), so a reader
// never sees a torn entry and there is no data race in the C++ memory model: read() either
// returns a consistent copy or false (not written yet, overwritten, or being overwritten: retry
// or skip). Capacity is fixed at compile time; nothing allocates.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "mimetic/firmware/supervisor/supervisor_types.hpp"

namespace mimetic::firmware::supervisor {

/// One logged event: a transition (Transitioned) or a refusal (Rejected). Ignored events are
/// not logged (see Supervisor).
struct LogEntry {
  std::uint64_t tick = 0;  ///< the loop tick index passed to handle()
  State from = State::Boot;
  State to = State::Boot;  ///< == from when rejected
  Event event{};
  OutcomeKind kind = OutcomeKind::Ignored;
  Condition failed = Condition::None;  ///< Rejected: the first guard condition that failed
  std::int16_t row = -1;               ///< index into kTransitions, -1 if none

  /// The row's reason (Transitioned), the failed guard's text (Rejected), or a fixed text.
  const char* why() const noexcept;
};

class TransitionLog {
 public:
  static constexpr std::size_t kCapacity = 256;  ///< entries kept (oldest overwritten)

  TransitionLog() noexcept = default;
  TransitionLog(const TransitionLog&) = delete;
  TransitionLog& operator=(const TransitionLog&) = delete;

  /// Appends an entry, overwriting the oldest when full. Single writer (the RT thread).
  /// Real-time safe: wait-free, no allocation.
  void append(const LogEntry& entry) noexcept;

  /// Entries ever appended (the next entry's sequence number). Any thread.
  std::uint64_t written() const noexcept { return written_.load(std::memory_order_acquire); }
  /// Entries currently retained: min(written(), kCapacity). Any thread.
  std::size_t size() const noexcept;
  /// Sequence number of the oldest retained entry. Any thread.
  std::uint64_t oldest() const noexcept;

  /// Copies entry number `sequence` (0 = the first ever appended) into `out`. Returns false if
  /// it was not written yet, has been overwritten, or is being overwritten right now. Any
  /// thread; wait-free.
  bool read(std::uint64_t sequence, LogEntry& out) const noexcept;

 private:
  struct Slot {
    // 0: never written; 2n+1: entry n being written; 2n+2: entry n complete.
    std::atomic<std::uint64_t> seq{0};
    std::atomic<std::uint64_t> tick{0};
    std::atomic<std::uint64_t> packed{0};
  };
  std::array<Slot, kCapacity> slots_{};
  std::atomic<std::uint64_t> written_{0};
};

}  // namespace mimetic::firmware::supervisor
