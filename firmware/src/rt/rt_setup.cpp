#include "mimetic/firmware/rt/rt_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <system_error>

namespace mimetic::firmware::rt {

namespace {

constexpr std::size_t kPageBytes = 4096;
constexpr std::size_t kStackMarginBytes = 16 * 1024;  // left for the frames below us

std::string errnoText(int error) {
  return std::generic_category().message(error);
}

std::string limitText(rlim_t value) {
  return value == RLIM_INFINITY ? std::string("unlimited") : std::to_string(value);
}

StepReport succeeded(SetupStep step, std::string message) {
  return {step, StepOutcome::kSucceeded, 0, std::move(message)};
}
StepReport failed(SetupStep step, int error, std::string message) {
  return {step, StepOutcome::kFailed, error, std::move(message)};
}

// Touches one byte per page of a fresh alloca block. noinline: the block must be this
// function's frame, released on return, so the pages stay mapped for the loop's frames.
[[gnu::noinline]] void touchStack(std::size_t bytes) {
  auto* block = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += kPageBytes) block[i] = 0;
  block[bytes - 1] = 0;
}

}  // namespace

const char* toString(SetupStep step) noexcept {
  switch (step) {
    case SetupStep::kLockMemory:
      return "mlockall";
    case SetupStep::kPrefaultStack:
      return "stack prefault";
    case SetupStep::kTimerSlack:
      return "timer slack";
    case SetupStep::kSchedFifo:
      return "SCHED_FIFO";
    case SetupStep::kCpuAffinity:
      return "CPU affinity";
    case SetupStep::kThreadAttributes:
      return "thread attributes";
    case SetupStep::kReserveCpu:
      return "CPU reserved for the loop";
    case SetupStep::kKeepCpuAwake:
      return "CPU kept awake";
  }
  return "unknown step";
}

bool SetupReport::allSucceeded() const noexcept {
  return std::none_of(steps.begin(), steps.end(),
                      [](const StepReport& s) { return s.outcome == StepOutcome::kFailed; });
}

bool SetupReport::fatal() const noexcept {
  return policy == SetupFailurePolicy::kFatal && !allSucceeded();
}

std::string SetupReport::describe() const {
  std::string text;
  for (const StepReport& s : steps) {
    if (s.outcome == StepOutcome::kFailed) {
      text += policy == SetupFailurePolicy::kFatal ? "error: " : "warning: ";
    }
    text += s.message;
    text += '\n';
  }
  return text;
}

void SetupReport::append(const SetupReport& other) {
  steps.insert(steps.end(), other.steps.begin(), other.steps.end());
}

StepReport lockAllMemory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    return succeeded(SetupStep::kLockMemory, "mlockall(MCL_CURRENT | MCL_FUTURE): ok");
  }
  const int error = errno;
  std::string message = "mlockall(MCL_CURRENT | MCL_FUTURE): " + errnoText(error);
  rlimit limit{};
  if ((error == ENOMEM || error == EPERM) && getrlimit(RLIMIT_MEMLOCK, &limit) == 0) {
    message += " (RLIMIT_MEMLOCK is " + limitText(limit.rlim_cur) +
               " bytes; raise LimitMEMLOCK=infinity or grant CAP_IPC_LOCK)";
  }
  return failed(SetupStep::kLockMemory, error, std::move(message));
}

StepReport prefaultStack(std::size_t bytes) {
  const std::string what = "stack prefault " + std::to_string(bytes) + " bytes";
  if (bytes == 0) return {SetupStep::kPrefaultStack, StepOutcome::kSkipped, 0, what + ": skipped"};
  pthread_attr_t attr;
  if (const int rc = pthread_getattr_np(pthread_self(), &attr); rc != 0) {
    return failed(SetupStep::kPrefaultStack, rc, what + ": pthread_getattr_np: " + errnoText(rc));
  }
  void* low = nullptr;
  std::size_t size = 0;
  const int rc = pthread_attr_getstack(&attr, &low, &size);
  pthread_attr_destroy(&attr);
  if (rc != 0) {
    return failed(SetupStep::kPrefaultStack, rc,
                  what + ": pthread_attr_getstack: " + errnoText(rc));
  }
  // The stack grows down from low + size; what is left is the distance from our frame to low.
  const auto here = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
  const auto bottom = reinterpret_cast<std::uintptr_t>(low);
  const std::size_t room = here > bottom ? here - bottom : 0;
  if (bytes + kStackMarginBytes > room) {
    return failed(SetupStep::kPrefaultStack, EINVAL,
                  what + ": " + errnoText(EINVAL) + " (only " + std::to_string(room) +
                      " bytes of stack left; raise threadStackBytes)");
  }
  touchStack(bytes);
  return succeeded(SetupStep::kPrefaultStack, what + ": ok");
}

StepReport setMinimalTimerSlack() {
  if (prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) == 0) {
    return succeeded(SetupStep::kTimerSlack, "timer slack 1 ns: ok");
  }
  const int error = errno;
  return failed(SetupStep::kTimerSlack, error, "timer slack 1 ns: " + errnoText(error));
}

std::string fifoFailureHint(int priority, int error) {
  std::string message;
  rlimit limit{};
  if (error == EPERM && getrlimit(RLIMIT_RTPRIO, &limit) == 0) {
    if (limit.rlim_cur == RLIM_INFINITY || limit.rlim_cur >= static_cast<rlim_t>(priority)) {
      message += " (RLIMIT_RTPRIO is " + limitText(limit.rlim_cur) +
                 "; the cgroup may have no real-time budget: check cpu.rt_runtime_us)";
    } else {
      message += " (RLIMIT_RTPRIO is " + limitText(limit.rlim_cur) +
                 "; raise LimitRTPRIO or grant CAP_SYS_NICE)";
    }
  } else if (error == EINVAL) {
    message += " (priority must be " + std::to_string(sched_get_priority_min(SCHED_FIFO)) + ".." +
               std::to_string(sched_get_priority_max(SCHED_FIFO)) + ")";
  }
  return message;
}

StepReport setFifoPriority(int priority) {
  const std::string what = "SCHED_FIFO " + std::to_string(priority);
  if (priority == 0) return {SetupStep::kSchedFifo, StepOutcome::kSkipped, 0, what + ": skipped"};
  sched_param param{};
  param.sched_priority = priority;
  // pthread_setschedparam returns the error instead of setting errno.
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0) {
    return failed(SetupStep::kSchedFifo, rc,
                  what + ": " + errnoText(rc) + fifoFailureHint(priority, rc));
  }
  return succeeded(SetupStep::kSchedFifo, what + ": ok");
}

StepReport pinToCpu(int cpu) {
  const std::string what = "CPU affinity " + std::to_string(cpu);
  if (cpu < 0) return {SetupStep::kCpuAffinity, StepOutcome::kSkipped, 0, "CPU affinity: skipped"};
  if (cpu >= CPU_SETSIZE) {
    return failed(SetupStep::kCpuAffinity, EINVAL,
                  what + ": " + errnoText(EINVAL) + " (above CPU_SETSIZE)");
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set); rc != 0) {
    std::string message = what + ": " + errnoText(rc);
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (rc == EINVAL && sched_getaffinity(0, sizeof allowed, &allowed) == 0) {
      message += " (not among the " + std::to_string(CPU_COUNT(&allowed)) +
                 " CPUs this process may use; see taskset / the cpuset)";
    }
    return failed(SetupStep::kCpuAffinity, rc, std::move(message));
  }
  return succeeded(SetupStep::kCpuAffinity, what + ": ok");
}

StepReport reserveCpuForLoop(int cpu) {
  const std::string what = "CPU " + std::to_string(cpu) + " reserved for the loop";
  if (cpu < 0) {
    return {SetupStep::kReserveCpu, StepOutcome::kSkipped, 0, "CPU reservation: skipped"};
  }
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (pthread_getaffinity_np(pthread_self(), sizeof allowed, &allowed) != 0 || cpu >= CPU_SETSIZE ||
      !CPU_ISSET(static_cast<std::size_t>(cpu), &allowed)) {
    return failed(SetupStep::kReserveCpu, EINVAL,
                  what + ": " + errnoText(EINVAL) + " (not among the " +
                      std::to_string(CPU_COUNT(&allowed)) + " CPUs this process may use)");
  }
  if (CPU_COUNT(&allowed) < 2) {
    return failed(SetupStep::kReserveCpu, EINVAL,
                  what + ": " + errnoText(EINVAL) +
                      " (the only CPU this process may use; the other threads need another)");
  }
  CPU_CLR(static_cast<std::size_t>(cpu), &allowed);
  if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof allowed, &allowed); rc != 0) {
    return failed(SetupStep::kReserveCpu, rc, what + ": " + errnoText(rc));
  }
  return succeeded(SetupStep::kReserveCpu, what + ": ok (the other threads on " +
                                               std::to_string(CPU_COUNT(&allowed)) + " CPUs)");
}

SetupReport setupProcess(const RtSetup& setup) {
  SetupReport report;
  report.policy = setup.onFailure;
  if (setup.lockMemory) {
    report.steps.push_back(lockAllMemory());
  } else {
    report.steps.push_back({SetupStep::kLockMemory, StepOutcome::kSkipped, 0, "mlockall: skipped"});
  }
  if (setup.reserveCpu) report.steps.push_back(reserveCpuForLoop(setup.cpu));
  return report;
}

SetupReport setupCurrentThread(const RtSetup& setup) {
  SetupReport report;
  report.policy = setup.onFailure;
  if (setup.minimalTimerSlack) {
    report.steps.push_back(setMinimalTimerSlack());
  } else {
    report.steps.push_back(
        {SetupStep::kTimerSlack, StepOutcome::kSkipped, 0, "timer slack: skipped"});
  }
  report.steps.push_back(setFifoPriority(setup.fifoPriority));
  report.steps.push_back(pinToCpu(setup.cpu));
  report.steps.push_back(prefaultStack(setup.prefaultStackBytes));
  return report;
}

}  // namespace mimetic::firmware::rt
