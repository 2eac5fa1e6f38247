#pragma once
// Where the loop gets its time and how it waits: the monotonic clock on the robot, or a
// virtual clock in tests and simulation, where "sleeping" jumps the time to the deadline so
// a simulated robot runs as fast as the CPU allows. The loop and its handler are the same
// code either way.

#include <cstdint>

namespace mimetic::firmware::rt {

class TickClock {
 public:
  virtual ~TickClock() = default;
  /// Current time, ns, on a clock that never goes back. Real-time safe.
  virtual std::int64_t nowNs() noexcept = 0;
  /// Returns at or after `deadlineNs` (absolute, same clock); at once if it has passed.
  /// Real-time safe (the only wait the loop does is this one, on its own deadline).
  virtual void sleepUntilNs(std::int64_t deadlineNs) noexcept = 0;
};

/// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME): absolute deadlines, so the period does
/// not drift by the time spent computing. Real-time safe.
class MonotonicClock final : public TickClock {
 public:
  std::int64_t nowNs() noexcept override;
  void sleepUntilNs(std::int64_t deadlineNs) noexcept override;
};

/// Simulated time for one thread: sleepUntilNs() moves the time to the deadline at once, and a
/// handler may call advanceNs() to model how long its computation took (e.g. to provoke an
/// overrun deterministically). Not thread-safe; real-time safe.
class VirtualClock final : public TickClock {
 public:
  explicit VirtualClock(std::int64_t startNs = 0) noexcept : now_(startNs) {}
  std::int64_t nowNs() noexcept override { return now_; }
  void sleepUntilNs(std::int64_t deadlineNs) noexcept override {
    if (deadlineNs > now_) now_ = deadlineNs;
  }
  /// Moves the time forward by `ns` (negative values are ignored).
  void advanceNs(std::int64_t ns) noexcept {
    if (ns > 0) now_ += ns;
  }

 private:
  std::int64_t now_;
};

}  // namespace mimetic::firmware::rt
