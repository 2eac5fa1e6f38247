#pragma once
// Real-time setup of the process and of the loop thread, done once at start: lock memory,
// pre-fault the stack, shrink the timer slack, SCHED_FIFO, CPU pinning. Each step reports
// success or the reason it failed (errno text plus a hint at the limit to raise), and a policy
// says whether a failure stops the firmware (on the robot) or is only a warning (development
// machines, CI containers). Nothing here is real-time safe: it runs before the loop starts.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mimetic::firmware::rt {

enum class SetupFailurePolicy : std::uint8_t {
  kFatal,    ///< the robot: a loop without its real-time guarantees must not drive motors
  kWarning,  ///< development: run anyway, report what is missing
};

/// Options of the loop thread and the process (defaults: 2 ms, no privileges needed).
struct RtSetup {
  std::int64_t periodNs = 2'000'000;           ///< loop period, ns (> 0)
  int fifoPriority = 0;                        ///< SCHED_FIFO priority 1..99; 0: don't
  int cpu = -1;                                ///< CPU to pin the loop thread to; -1: none
  bool lockMemory = true;                      ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefaultStackBytes = 64 * 1024;  ///< stack touched before the loop; 0: don't
  bool minimalTimerSlack = true;               ///< prctl(PR_SET_TIMERSLACK, 1 ns)
  std::size_t threadStackBytes = 512 * 1024;   ///< stack of the loop thread; 0: the default
  std::uint32_t overrunFaultAfter = 3;         ///< consecutive overruns that are a fault
  SetupFailurePolicy onFailure = SetupFailurePolicy::kWarning;
  /// With cpu >= 0: the process's other threads stay off that CPU (reserveCpuForLoop), so
  /// their work neither delays the loop nor evicts its data from the CPU's caches.
  bool reserveCpu = false;
  /// With cpu >= 0: a SCHED_IDLE thread spins on that CPU between ticks (cpu_keeper.hpp).
  bool keepCpuAwake = false;
};

enum class SetupStep : std::uint8_t {
  kLockMemory,
  kPrefaultStack,
  kTimerSlack,
  kSchedFifo,
  kCpuAffinity,
  kThreadAttributes,  ///< creating the loop thread with SCHED_FIFO / affinity attributes
  kReserveCpu,        ///< the other threads kept off the loop's CPU
  kKeepCpuAwake,      ///< the loop's CPU kept out of its idle state (cpu_keeper.hpp)
};
/// e.g. "mlockall", "SCHED_FIFO". Static storage.
const char* toString(SetupStep step) noexcept;

enum class StepOutcome : std::uint8_t { kSkipped, kSucceeded, kFailed };

struct StepReport {
  SetupStep step = SetupStep::kLockMemory;
  StepOutcome outcome = StepOutcome::kSkipped;
  int error = 0;        ///< errno of the failure; 0 otherwise
  std::string message;  ///< e.g. "SCHED_FIFO 80: Operation not permitted (RLIMIT_RTPRIO is 0;
                        ///< raise LimitRTPRIO or grant CAP_SYS_NICE)"
};

struct SetupReport {
  SetupFailurePolicy policy = SetupFailurePolicy::kWarning;
  std::vector<StepReport> steps;

  /// No step failed (skipped steps are fine).
  bool allSucceeded() const noexcept;
  /// A step failed and the policy is kFatal: the caller must not start the loop.
  bool fatal() const noexcept;
  /// One line per step, failures prefixed "error: " (fatal) or "warning: ".
  std::string describe() const;
  /// Appends `other`'s steps (keeps this policy).
  void append(const SetupReport& other);
};

// Single steps (each returns its report, never throws except std::bad_alloc).

/// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults from swapped-out or lazily mapped memory.
StepReport lockAllMemory();
/// Touches `bytes` of the calling thread's stack so the loop never faults it in (with memory
/// locked the pages stay). Fails with EINVAL if the stack has less room left.
StepReport prefaultStack(std::size_t bytes);
/// prctl(PR_SET_TIMERSLACK, 1): the calling thread's sleeps end 1 ns, not 50 us, late.
StepReport setMinimalTimerSlack();
/// SCHED_FIFO at `priority` (1..99) for the calling thread.
StepReport setFifoPriority(int priority);
/// Pins the calling thread to `cpu`.
StepReport pinToCpu(int cpu);

/// Keeps every thread the calling thread creates from now on off `cpu`: its affinity becomes
/// the CPUs it may use less `cpu` (threads inherit it). Call from main before creating the
/// daemon's threads; the loop thread pins itself to `cpu` afterwards. Fails with EINVAL when
/// `cpu` is not among the allowed CPUs (nothing to reserve) or is the only one.
StepReport reserveCpuForLoop(int cpu);

/// The hint after the errno text of a refused SCHED_FIFO request, e.g. " (RLIMIT_RTPRIO is 0;
/// raise LimitRTPRIO or grant CAP_SYS_NICE)" for EPERM; empty when there is none. Shared with
/// PeriodicThread's thread-attribute path.
std::string fifoFailureHint(int priority, int error);

/// The process-wide steps (mlockall when setup.lockMemory, the loop's CPU reserved when
/// setup.reserveCpu); call once from main before creating threads.
SetupReport setupProcess(const RtSetup& setup);
/// The per-thread steps for the calling thread: timer slack, SCHED_FIFO, CPU pinning, stack
/// pre-fault (each only when requested).
SetupReport setupCurrentThread(const RtSetup& setup);

}  // namespace mimetic::firmware::rt
