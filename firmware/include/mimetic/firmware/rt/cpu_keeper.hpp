#pragma once
// Keeps the loop's CPU awake between ticks: a SCHED_IDLE thread pinned to it spins on the
// CPU's pause instruction, so the CPU never enters its idle state (HLT) while the loop sleeps.
//
// Why: on a virtual machine a halted virtual CPU is given back to the host, and the loop's
// wake-up then waits for the host to schedule it again, on caches other guests have used.
// Measured on the 2-core development VM, `mimeticd --sim --duration 60`, the loop on CPU 1 and
// the other threads off it: without the keeper, wake-up p99 281 us, p99.9 2207 us, 106 wake-ups
// over 1 ms, the firmware's compute p99.9 122 us; with it (three runs), wake-up p99 37-54 us,
// p99.9 60-113 us, 3-5 over 1 ms, compute p99.9 61-86 us. On bare metal the same trade is
// `idle=poll` or a PM QoS latency request: one core's power for latency.
//
// SCHED_IDLE takes only what nothing else wants: the SCHED_FIFO loop preempts the spinner at
// once, and any normal thread on that CPU gets it as if the spinner were not there.
//
// Spinning, it also sees what the platform takes from the loop's CPU: a gap in its spinning
// with no tick of the loop inside was the host's or the kernel's (stolenWhileSleeping()). The
// session reports them beside the loop's compute, which the same interruptions lengthen.

#include <pthread.h>

#include <atomic>
#include <cstdint>

#include "mimetic/firmware/rt/interference_map.hpp"
#include "mimetic/firmware/rt/rt_setup.hpp"

namespace mimetic::firmware::rt {

class PeriodicThread;

/// Gaps in the keeper's spinning with no loop tick inside: the CPU was taken by something else.
struct StolenTime {
  std::uint64_t over20us = 0, over50us = 0;
  std::int64_t longestNs = 0;
  double seconds = 0.0;  ///< how long the keeper watched
};

/// The time between two spins of the keeper.
struct SpinGap {
  std::int64_t startNs = 0;   ///< the previous spin
  std::int64_t lengthNs = 0;  ///< to this one
  bool taken = false;         ///< no watched tick ended inside it
};

/// The keeper's bookkeeping, one spin at a time: a pure function of what each spin read, so
/// that the ordering of the reads is testable without threads.
class TakenTimeCounter {
 public:
  /// Watching starts at `nowNs` with the watched threads at `ticks` ticks.
  void start(std::uint64_t ticks, std::int64_t nowNs) noexcept;
  /// One spin: the watched threads' tick count read before the clock, the clock, the count
  /// read after it. The gap since the last spin counts as taken when no tick ended inside it;
  /// returns that gap.
  SpinGap onSpin(std::uint64_t ticksBefore, std::int64_t nowNs, std::uint64_t ticksAfter) noexcept;
  /// What was counted, with `seconds` from start() to the last spin.
  StolenTime result() const noexcept;

 private:
  StolenTime counted_;
  std::int64_t startNs_ = 0, lastNs_ = 0;
  std::uint64_t ticksBeforeLast_ = 0;
};

/// What the keeper does besides spinning.
struct KeeperOptions {
  /// Map the interruptions over the loop's period (InterferenceMap) and move the loop's phase
  /// (and the neighbour's with it) away from any that come near its wake-up:
  /// loop.dodge_interference.
  bool dodgeInterference = false;
  InterferenceParams interference;
  std::int64_t lookEveryNs = 1'000'000'000;  ///< how often the map is read, then halved
  std::int64_t interruptionNs = 5'000;       ///< a gap this long is an interruption
};

/// The phase moves the keeper asked for (KeeperOptions::dodgeInterference).
struct PhaseMoves {
  std::uint64_t count = 0;
  std::int64_t totalNs = 0;  ///< the sum of their sizes
};

class CpuKeeper {
 public:
  CpuKeeper() = default;
  ~CpuKeeper();  ///< stops a running spinner
  CpuKeeper(const CpuKeeper&) = delete;
  CpuKeeper& operator=(const CpuKeeper&) = delete;

  /// Starts the spinner on `cpu` (SCHED_IDLE, pinned), watching `loop`'s ticks and those of
  /// `neighbour`, a periodic thread that shares the CPU by design (--sim's world thread); a
  /// gap with no tick of either counts as stolen (none watched: every gap). Skipped for
  /// cpu < 0; fails (with the reason, no thread) when the CPU cannot be used or the thread
  /// cannot be created. Throws std::logic_error if already running. Not real-time safe.
  /// With options.dodgeInterference and a loop, the keeper also moves the phase of the loop
  /// and the neighbour (PeriodicThread::shiftPhase) away from the interruptions it maps.
  StepReport start(int cpu, PeriodicThread* loop = nullptr, PeriodicThread* neighbour = nullptr,
                   const KeeperOptions& options = {});
  /// Ends the spinner and joins it (no-op when none).
  void stop() noexcept;
  bool running() const noexcept { return running_; }
  /// The spinner's thread (valid while running), for checks of its policy and affinity.
  pthread_t nativeHandle() const noexcept { return thread_; }
  /// Spins done so far (a spinner that is starved does not count up).
  std::uint64_t spins() const noexcept { return spins_.load(std::memory_order_relaxed); }
  /// What the platform took from the CPU while the loop slept. Read after stop().
  const StolenTime& stolenWhileSleeping() const noexcept { return stolen_; }
  /// The phase moves asked of the loop. Read after stop().
  const PhaseMoves& phaseMoves() const noexcept { return moves_; }

 private:
  static void* spin(void* self) noexcept;

  pthread_t thread_{};
  PeriodicThread* loop_ = nullptr;
  PeriodicThread* neighbour_ = nullptr;
  KeeperOptions options_;
  StolenTime stolen_;  // written by the spinner, read after the join
  PhaseMoves moves_;   // likewise
  bool running_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> spins_{0};
};

}  // namespace mimetic::firmware::rt
