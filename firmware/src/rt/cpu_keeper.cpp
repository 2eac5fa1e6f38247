#include "mimetic/firmware/rt/cpu_keeper.hpp"

#include <sched.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <system_error>

#include "mimetic/firmware/rt/periodic_thread.hpp"
#include "mimetic/firmware/rt/tick_clock.hpp"

namespace mimetic::firmware::rt {

namespace {

// The CPU's spin-wait hint: it saves power and frees the pipeline for a sibling hyperthread,
// and costs nothing when the loop preempts.
inline void cpuRelax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
  asm volatile("yield");
#endif
}

constexpr std::int64_t kGap20Ns = 20'000, kGap50Ns = 50'000;

}  // namespace

void TakenTimeCounter::start(std::uint64_t ticks, std::int64_t nowNs) noexcept {
  counted_ = {};
  startNs_ = lastNs_ = nowNs;
  ticksBeforeLast_ = ticks;
}

SpinGap TakenTimeCounter::onSpin(std::uint64_t ticksBefore, std::int64_t nowNs,
                                 std::uint64_t ticksAfter) noexcept {
  // The loop (and the neighbour) preempt the spinner for every tick and store their tick
  // count before they sleep again. A tick inside the gap (last, now] stored its count after
  // the read before `last` and before the read after `now`: equal counts, no tick in it.
  // (With the count read once per spin, after the clock, a tick that preempted the spinner
  // between the two reads fell into the next gap as taken time: the keeper reported 750-1100
  // gaps over 20 us a second in 60 s sessions; read this way, 53-350, as the host's share
  // varies by the hour.)
  const SpinGap gap{lastNs_, nowNs - lastNs_, ticksAfter == ticksBeforeLast_};
  if (gap.lengthNs > kGap20Ns && gap.taken) {
    ++counted_.over20us;
    if (gap.lengthNs > kGap50Ns) ++counted_.over50us;
    if (gap.lengthNs > counted_.longestNs) counted_.longestNs = gap.lengthNs;
  }
  ticksBeforeLast_ = ticksBefore;
  lastNs_ = nowNs;
  return gap;
}

StolenTime TakenTimeCounter::result() const noexcept {
  StolenTime r = counted_;
  r.seconds = static_cast<double>(lastNs_ - startNs_) * 1e-9;
  return r;
}

CpuKeeper::~CpuKeeper() {
  stop();
}

StepReport CpuKeeper::start(int cpu, PeriodicThread* loop, PeriodicThread* neighbour,
                            const KeeperOptions& options) {
  if (running_) throw std::logic_error("CpuKeeper::start: already running");
  const std::string what = "CPU " + std::to_string(cpu) + " kept awake (SCHED_IDLE spinner)";
  if (cpu < 0) {
    return {SetupStep::kKeepCpuAwake, StepOutcome::kSkipped, 0, "CPU kept awake: skipped"};
  }
  const auto refuse = [&](int rc, const std::string& why) {
    return StepReport{SetupStep::kKeepCpuAwake, StepOutcome::kFailed, rc,
                      what + ": " + std::generic_category().message(rc) + why};
  };
  if (cpu >= CPU_SETSIZE) return refuse(EINVAL, " (above CPU_SETSIZE)");
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  int rc = pthread_attr_setaffinity_np(&attr, sizeof set, &set);
  if (rc == 0) rc = pthread_attr_setstacksize(&attr, 64 * 1024);
  stop_.store(false, std::memory_order_relaxed);
  spins_.store(0, std::memory_order_relaxed);
  loop_ = loop;
  neighbour_ = neighbour;
  options_ = options;
  stolen_ = {};
  moves_ = {};
  if (rc == 0) rc = pthread_create(&thread_, &attr, &CpuKeeper::spin, this);
  pthread_attr_destroy(&attr);
  if (rc == EINVAL) return refuse(rc, " (no such CPU among those this process may use)");
  if (rc != 0) return refuse(rc, "");
  // glibc's thread attributes take only SCHED_OTHER, FIFO and RR: the policy is set on the
  // running thread (it spins at normal priority for those few microseconds).
  const sched_param param{};  // SCHED_IDLE takes priority 0
  rc = pthread_setschedparam(thread_, SCHED_IDLE, &param);
  if (rc != 0) {
    running_ = true;
    stop();
    return refuse(rc, " (setting SCHED_IDLE)");
  }
  running_ = true;
  return {SetupStep::kKeepCpuAwake, StepOutcome::kSucceeded, 0, what + ": ok"};
}

void CpuKeeper::stop() noexcept {
  if (!running_) return;
  stop_.store(true, std::memory_order_relaxed);
  pthread_join(thread_, nullptr);
  running_ = false;
}

void* CpuKeeper::spin(void* self) noexcept {
  auto& keeper = *static_cast<CpuKeeper*>(self);
  PeriodicThread* loop = keeper.loop_;
  PeriodicThread* neighbour = keeper.neighbour_;
  const KeeperOptions& options = keeper.options_;
  const bool dodge = options.dodgeInterference && loop != nullptr;
  InterferenceMap map(loop != nullptr ? loop->setup().periodNs : 1, options.interference);
  // The ticks of both: one that ran in a gap changes the sum.
  const auto ticksOf = [loop, neighbour]() noexcept {
    return (loop != nullptr ? loop->ticksCompleted() : 0) +
           (neighbour != nullptr ? neighbour->ticksCompleted() : 0);
  };
  std::uint64_t n = 0;
  MonotonicClock clock;  // the vDSO: no system call
  TakenTimeCounter counter;
  counter.start(ticksOf(), clock.nowNs());
  // A gap that a tick ended inside began at the tick's deadline, unless something took the CPU
  // first: then the deadline (the next one of the watched threads on their grids, at their
  // phases) came more than an interruption's length into the gap; the wake-up latency only
  // makes a gap begin later. Without this the keeper missed what matters most to the loop,
  // the interruptions just before its wake-up.
  const auto toNextDeadline = [&](std::int64_t startNs) noexcept {
    std::int64_t lead = INT64_MAX;
    for (const PeriodicThread* t : {static_cast<const PeriodicThread*>(loop),
                                    static_cast<const PeriodicThread*>(neighbour)}) {
      if (t == nullptr) continue;
      const std::int64_t p = t->setup().periodNs;
      lead = std::min(lead, (((t->phaseNs() - startNs) % p) + p) % p);
    }
    return lead;
  };
  const auto observe = [&]() noexcept {
    const std::uint64_t ticksBefore = ticksOf();
    const std::int64_t now = clock.nowNs();
    const SpinGap gap = counter.onSpin(ticksBefore, now, ticksOf());
    if (!dodge || gap.lengthNs <= options.interruptionNs) return now;
    // No tick inside: all of it was taken; a tick inside: the CPU was taken before it if its
    // deadline came well into the gap.
    const std::int64_t lead = gap.taken ? 0 : toNextDeadline(gap.startNs);
    if (gap.taken || (lead > options.interruptionNs && lead < gap.lengthNs)) {
      map.record(gap.startNs);
    }
    return now;
  };
  // Moves the loop away from the interruptions near its wake-up, once the last move is done.
  const auto look = [&]() noexcept {
    const bool moving = loop->pendingPhaseShiftNs() != 0 ||
                        (neighbour != nullptr && neighbour->pendingPhaseShiftNs() != 0);
    const std::int64_t shift = moving ? 0 : map.shiftAwayNs(loop->phaseNs());
    if (shift != 0) {
      loop->shiftPhase(shift);
      if (neighbour != nullptr) neighbour->shiftPhase(shift);
      ++keeper.moves_.count;
      keeper.moves_.totalNs += shift < 0 ? -shift : shift;
    }
    map.halve();
  };
  std::int64_t nextLook = clock.nowNs() + options.lookEveryNs;
  while (!keeper.stop_.load(std::memory_order_relaxed)) {
    cpuRelax();
    keeper.spins_.store(++n, std::memory_order_relaxed);  // a plain store: no locked add
    const std::int64_t now = observe();
    if (dodge && now >= nextLook) {
      look();
      nextLook = now + options.lookEveryNs;
    }
  }
  // The gap in which the stop came: a spinner starved until after stop() (a loaded machine
  // runs anything before a SCHED_IDLE thread) would otherwise leave it uncounted.
  observe();
  keeper.stolen_ = counter.result();
  return nullptr;
}

}  // namespace mimetic::firmware::rt
