#include "mimetic/firmware/rt/tick_clock.hpp"

#include <time.h>

#include <cerrno>

namespace mimetic::firmware::rt {

namespace {
constexpr std::int64_t kNsPerSecond = 1'000'000'000;
}

std::int64_t MonotonicClock::nowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // vDSO: no system call, cannot fail for this clock
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

void MonotonicClock::sleepUntilNs(std::int64_t deadlineNs) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadlineNs / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(deadlineNs % kNsPerSecond);
  // A signal interrupts the sleep (EINTR); the deadline is absolute, so sleeping again is exact.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace mimetic::firmware::rt
