#pragma once
// The periodic loop: wakes at absolute deadlines, calls one handler per period, measures the
// wake-up latency and the compute time, and resyncs after an overrun (skipping the deadlines
// already past, counted as missed periods). It runs either on its own real-time pthread
// (start/join, monotonic clock) or synchronously in the calling thread for N ticks on any
// TickClock, e.g. a VirtualClock in tests and simulation: the same handler runs both ways.

#include <atomic>
#include <cstdint>
#include <memory>

#include <pthread.h>

#include "mimetic/firmware/rt/latency_histogram.hpp"
#include "mimetic/firmware/rt/overrun_policy.hpp"
#include "mimetic/firmware/rt/rt_setup.hpp"
#include "mimetic/firmware/rt/tick_clock.hpp"

namespace mimetic::firmware::rt {

/// What the loop tells the handler about this tick. Times are ns on the loop's clock.
struct TickTiming {
  std::uint64_t index = 0;             ///< 0, 1, 2, ... (ticks run, not periods elapsed)
  std::int64_t scheduledNs = 0;        ///< the deadline this tick was due at
  std::int64_t wakeNs = 0;             ///< when the loop woke up for it
  std::int64_t wakeLatencyNs = 0;      ///< wakeNs - scheduledNs
  std::int64_t previousComputeNs = 0;  ///< the previous tick's handler time; 0 for the first
  std::uint64_t missedPeriods = 0;     ///< deadlines skipped just before this tick (overrun)
  std::uint64_t overrunStreak = 0;     ///< consecutive overruns up to the previous tick
  bool overrunFault = false;           ///< the overrun policy has faulted (latched)
};

enum class TickVerdict : std::uint8_t { kContinue, kStop };

/// The loop's one callback. Must be real-time safe: noexcept, no allocation, no lock, bounded.
class TickHandler {
 public:
  virtual ~TickHandler() = default;
  virtual TickVerdict tick(const TickTiming& timing) noexcept = 0;
};

/// Measurements of one run (reset by each start() / runSynchronously()).
struct LoopStats {
  LatencyHistogram wakeLatency;  ///< wakeNs - scheduledNs per tick
  LatencyHistogram compute;      ///< handler time per tick
  OverrunPolicy overruns;
  std::uint64_t ticks = 0;
};

/// The first deadline on the grid anchorNs + k * periodNs (k any integer) that lies after
/// nowNs. periodNs > 0. Real-time safe.
std::int64_t firstDeadlineOnGrid(std::int64_t anchorNs, std::int64_t periodNs,
                                 std::int64_t nowNs) noexcept;

class PeriodicThread {
 public:
  /// Keeps a reference to `handler` (must outlive this). Allocates the statistics (about
  /// 330 KiB); throws std::invalid_argument if setup.periodNs <= 0. Not real-time safe.
  PeriodicThread(TickHandler& handler, const RtSetup& setup);
  /// Requests a stop and joins a running thread.
  ~PeriodicThread();
  PeriodicThread(const PeriodicThread&) = delete;
  PeriodicThread& operator=(const PeriodicThread&) = delete;

  /// Creates the loop thread with SCHED_FIFO / affinity attributes as requested, falls back to
  /// default attributes when that is refused (a warning, or no thread under kFatal), then sets
  /// the thread up (setupCurrentThread) and starts ticking on the monotonic clock. Returns
  /// once the thread's setup is done; if report.fatal() the thread has already ended without
  /// ticking. Process-wide steps (mlockall) are setupProcess()'s job. Throws std::logic_error
  /// if running, std::system_error if no thread can be created. Not real-time safe.
  /// With `phaseAnchorNs` > 0 (monotonic clock) the deadlines fall on phaseAnchorNs + k period,
  /// the first one ahead when the loop begins (firstDeadlineOnGrid): threads anchored alike
  /// keep their phases however late each one starts. 0: one period after the loop begins.
  SetupReport start(std::int64_t phaseAnchorNs = 0);
  /// Asks the loop to stop after the current tick. Any thread; real-time safe.
  void requestStop() noexcept { stopRequested_.store(true, std::memory_order_relaxed); }
  /// Waits for the loop thread to end (no-op when none). Not real-time safe.
  void join();
  /// A thread was started and not joined yet (it may have stopped by itself).
  bool joinable() const noexcept { return joinable_; }

  /// Runs up to `ticks` ticks in the calling thread on `clock`, without any thread setup;
  /// returns the ticks run (fewer if the handler returned kStop or a stop was requested).
  /// With a VirtualClock nothing sleeps. Real-time safe (no allocation) apart from the
  /// std::logic_error thrown if the loop thread is running.
  std::uint64_t runSynchronously(std::uint64_t ticks, TickClock& clock);

  /// The largest step a phase shift takes in one period [ns]: 2 us in 2 ms, a 0.1 % longer or
  /// shorter period, which the drives' SYNC follows as it follows jitter.
  static constexpr std::int64_t kMaxPhaseStepNs = 2'000;
  /// Moves the deadlines by `ns` (either sign), kMaxPhaseStepNs a period from the next deadline
  /// on; requests add up. Any thread; real-time safe.
  void shiftPhase(std::int64_t ns) noexcept {
    phaseShift_.fetch_add(ns, std::memory_order_relaxed);
  }
  /// The part of the requested shifts not applied yet [ns]. Any thread; real-time safe.
  std::int64_t pendingPhaseShiftNs() const noexcept {
    return phaseShift_.load(std::memory_order_relaxed);
  }
  /// The next deadline modulo the period [ns], the grid's phase (0 before the first tick).
  /// Any thread; real-time safe.
  std::int64_t phaseNs() const noexcept { return phase_.load(std::memory_order_relaxed); }

  /// Ticks completed in the current or last run; any thread, any time. Real-time safe.
  std::uint64_t ticksCompleted() const noexcept {
    return ticksCompleted_.load(std::memory_order_relaxed);
  }
  /// The full statistics: read them only while no loop runs (after join() or between
  /// runSynchronously() calls), they are written without synchronisation.
  const LoopStats& stats() const noexcept { return *stats_; }
  const RtSetup& setup() const noexcept { return setup_; }

 private:
  void resetRun() noexcept;
  std::uint64_t loop(TickClock& clock, std::uint64_t maxTicks) noexcept;
  static void* threadMain(void* self) noexcept;

  TickHandler& handler_;
  RtSetup setup_;
  std::int64_t phaseAnchorNs_ = 0;  // start()'s; runSynchronously ticks from its clock's now
  std::unique_ptr<LoopStats> stats_;
  std::atomic<bool> stopRequested_{false};
  std::atomic<std::uint64_t> ticksCompleted_{0};
  std::atomic<std::int64_t> phaseShift_{0};
  std::atomic<std::int64_t> phase_{0};
  pthread_t thread_{};
  bool joinable_ = false;
  SetupReport threadReport_;  // written by the thread before it signals readiness
  std::atomic<bool> threadReady_{false};
};

}  // namespace mimetic::firmware::rt
