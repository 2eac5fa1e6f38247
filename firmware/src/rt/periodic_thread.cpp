#include "mimetic/firmware/rt/periodic_thread.hpp"

#include <algorithm>
#include <cerrno>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>

namespace mimetic::firmware::rt {

namespace {

// Owns a pthread_attr_t for one pthread_create attempt.
class ThreadAttributes {
 public:
  ThreadAttributes() { pthread_attr_init(&attr_); }
  ~ThreadAttributes() { pthread_attr_destroy(&attr_); }
  ThreadAttributes(const ThreadAttributes&) = delete;
  ThreadAttributes& operator=(const ThreadAttributes&) = delete;
  pthread_attr_t* get() noexcept { return &attr_; }

 private:
  pthread_attr_t attr_{};
};

// Builds the attributes for one attempt; `realtime` adds SCHED_FIFO and the CPU. Returns 0 or
// the error of the attribute that was refused.
int configure(ThreadAttributes& attributes, const RtSetup& setup, bool realtime) {
  pthread_attr_t* attr = attributes.get();
  if (setup.threadStackBytes != 0) {
    if (const int rc = pthread_attr_setstacksize(attr, setup.threadStackBytes); rc != 0) {
      return rc;
    }
  }
  if (!realtime) return 0;
  if (setup.fifoPriority > 0) {
    // Without EXPLICIT_SCHED the new thread would inherit our policy and ignore these.
    sched_param param{};
    param.sched_priority = setup.fifoPriority;
    if (const int rc = pthread_attr_setinheritsched(attr, PTHREAD_EXPLICIT_SCHED); rc != 0) {
      return rc;
    }
    if (const int rc = pthread_attr_setschedpolicy(attr, SCHED_FIFO); rc != 0) return rc;
    if (const int rc = pthread_attr_setschedparam(attr, &param); rc != 0) return rc;
  }
  if (setup.cpu >= 0) {
    if (setup.cpu >= CPU_SETSIZE) return EINVAL;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(setup.cpu), &set);
    if (const int rc = pthread_attr_setaffinity_np(attr, sizeof set, &set); rc != 0) return rc;
  }
  return 0;
}

std::string describeAttributes(const RtSetup& setup) {
  std::string what = "loop thread with";
  if (setup.fifoPriority > 0) what += " SCHED_FIFO " + std::to_string(setup.fifoPriority);
  if (setup.cpu >= 0) what += " on CPU " + std::to_string(setup.cpu);
  return what;
}

}  // namespace

PeriodicThread::PeriodicThread(TickHandler& handler, const RtSetup& setup)
    : handler_(handler), setup_(setup), stats_(std::make_unique<LoopStats>()) {
  if (setup.periodNs <= 0) {
    throw std::invalid_argument("PeriodicThread: periodNs must be > 0, got " +
                                std::to_string(setup.periodNs));
  }
  stats_->overruns = OverrunPolicy(setup.overrunFaultAfter);
}

PeriodicThread::~PeriodicThread() {
  requestStop();
  join();
}

void PeriodicThread::resetRun() noexcept {
  stats_->wakeLatency.reset();
  stats_->compute.reset();
  stats_->overruns = OverrunPolicy(setup_.overrunFaultAfter);
  stats_->ticks = 0;
  stopRequested_.store(false, std::memory_order_relaxed);
  ticksCompleted_.store(0, std::memory_order_relaxed);
  phaseShift_.store(0, std::memory_order_relaxed);
  phase_.store(0, std::memory_order_relaxed);
}

std::int64_t firstDeadlineOnGrid(std::int64_t anchorNs, std::int64_t periodNs,
                                 std::int64_t nowNs) noexcept {
  // Floor division of (now - anchor) by the period, for either sign.
  const std::int64_t offset = nowNs - anchorNs;
  std::int64_t k = offset / periodNs;
  if (offset % periodNs < 0) --k;
  return anchorNs + (k + 1) * periodNs;
}

SetupReport PeriodicThread::start(std::int64_t phaseAnchorNs) {
  if (joinable_) throw std::logic_error("PeriodicThread::start: already started; join() first");
  resetRun();
  phaseAnchorNs_ = phaseAnchorNs;
  threadReady_.store(false, std::memory_order_relaxed);
  SetupReport report;
  report.policy = setup_.onFailure;

  bool created = false;
  if (setup_.fifoPriority > 0 || setup_.cpu >= 0) {
    ThreadAttributes attributes;
    int rc = configure(attributes, setup_, true);
    if (rc == 0) rc = pthread_create(&thread_, attributes.get(), &PeriodicThread::threadMain, this);
    const std::string what = describeAttributes(setup_);
    if (rc == 0) {
      created = true;
      report.steps.push_back(
          {SetupStep::kThreadAttributes, StepOutcome::kSucceeded, 0, what + ": ok"});
    } else {
      std::string message = what + ": " + std::generic_category().message(rc);
      if (setup_.fifoPriority > 0) message += fifoFailureHint(setup_.fifoPriority, rc);
      if (setup_.onFailure == SetupFailurePolicy::kFatal) {
        report.steps.push_back({SetupStep::kThreadAttributes, StepOutcome::kFailed, rc, message});
        return report;  // no thread: a robot loop without its guarantees must not run
      }
      // The thread retries each step itself below, so the report also names the one refused.
      report.steps.push_back({SetupStep::kThreadAttributes, StepOutcome::kFailed, rc,
                              message + "; starting with default attributes"});
    }
  }
  if (!created) {
    ThreadAttributes attributes;
    int rc = configure(attributes, setup_, false);
    if (rc == 0) rc = pthread_create(&thread_, attributes.get(), &PeriodicThread::threadMain, this);
    if (rc != 0)
      throw std::system_error(rc, std::generic_category(), "PeriodicThread: pthread_create");
  }
  joinable_ = true;
  threadReady_.wait(false, std::memory_order_acquire);
  report.append(threadReport_);
  if (report.fatal()) join();  // the thread saw the same verdict and ended without ticking
  return report;
}

void PeriodicThread::join() {
  if (!joinable_) return;
  pthread_join(thread_, nullptr);
  joinable_ = false;
}

void* PeriodicThread::threadMain(void* self) noexcept {
  auto& loopThread = *static_cast<PeriodicThread*>(self);
  // Applied again even when the attributes already did it: harmless, and after a fallback it
  // names the step that was refused. The stack pre-fault runs here, one frame above the loop.
  // (Only std::bad_alloc could escape, at start-up: noexcept turns it into std::terminate.)
  loopThread.threadReport_ = setupCurrentThread(loopThread.setup_);
  const bool fatal = loopThread.threadReport_.fatal();
  loopThread.threadReady_.store(true, std::memory_order_release);
  loopThread.threadReady_.notify_one();
  if (fatal) return nullptr;
  MonotonicClock clock;
  loopThread.loop(clock, std::numeric_limits<std::uint64_t>::max());
  return nullptr;
}

std::uint64_t PeriodicThread::runSynchronously(std::uint64_t ticks, TickClock& clock) {
  if (joinable_) {
    throw std::logic_error("PeriodicThread::runSynchronously: the loop thread is running");
  }
  resetRun();
  phaseAnchorNs_ = 0;
  return loop(clock, ticks);
}

std::uint64_t PeriodicThread::loop(TickClock& clock, std::uint64_t maxTicks) noexcept {
  LoopStats& stats = *stats_;
  const std::int64_t period = setup_.periodNs;
  const std::int64_t begin = clock.nowNs();
  std::int64_t deadline =
      phaseAnchorNs_ > 0 ? firstDeadlineOnGrid(phaseAnchorNs_, period, begin) : begin + period;
  std::int64_t previousComputeNs = 0;
  std::uint64_t missed = 0;
  std::uint64_t ticks = 0;
  while (ticks < maxTicks && !stopRequested_.load(std::memory_order_relaxed)) {
    clock.sleepUntilNs(deadline);
    const std::int64_t wake = clock.nowNs();
    TickTiming timing;
    timing.index = ticks;
    timing.scheduledNs = deadline;
    timing.wakeNs = wake;
    timing.wakeLatencyNs = wake - deadline;
    timing.previousComputeNs = previousComputeNs;
    timing.missedPeriods = missed;
    timing.overrunStreak = stats.overruns.currentStreak();
    timing.overrunFault = stats.overruns.faulted();
    const TickVerdict verdict = handler_.tick(timing);
    const std::int64_t end = clock.nowNs();

    previousComputeNs = end - wake;
    stats.wakeLatency.record(timing.wakeLatencyNs);
    stats.compute.record(previousComputeNs);
    // Overrun: finished after the next deadline. Resync to the first deadline still ahead
    // (no burst of catch-up ticks), counting the ones skipped.
    deadline += period;
    missed = end > deadline ? static_cast<std::uint64_t>((end - deadline) / period) + 1 : 0;
    deadline += static_cast<std::int64_t>(missed) * period;
    // A requested phase shift (shiftPhase), one bounded step a period.
    if (const std::int64_t pending = phaseShift_.load(std::memory_order_relaxed); pending != 0) {
      const std::int64_t step = std::clamp(pending, -kMaxPhaseStepNs, kMaxPhaseStepNs);
      phaseShift_.fetch_sub(step, std::memory_order_relaxed);
      deadline += step;
    }
    phase_.store(deadline % period, std::memory_order_relaxed);
    stats.overruns.onTick(missed > 0, missed);
    stats.ticks = ++ticks;
    ticksCompleted_.store(ticks, std::memory_order_relaxed);
    if (verdict == TickVerdict::kStop) break;
  }
  return ticks;
}

}  // namespace mimetic::firmware::rt
