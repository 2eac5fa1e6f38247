#include "mimetic/firmware/rt/cold_cache_clock.hpp"

#include <sys/syscall.h>
#include <unistd.h>

#include <stdexcept>

namespace mimetic::firmware::rt {

namespace {
constexpr std::size_t kLineBytes = 64;
}

ColdCacheClock::ColdCacheClock(std::int64_t startNs, std::size_t evictBytes)
    : time_(startNs), buffer_(evictBytes, 0) {
  if (evictBytes == 0) throw std::invalid_argument("ColdCacheClock: evictBytes must be > 0");
}

void ColdCacheClock::sleepUntilNs(std::int64_t deadlineNs) noexcept {
  // Writes, not reads: dirty lines must go back to memory too, as another tenant's would.
  auto* p = static_cast<volatile std::uint8_t*>(buffer_.data());
  const auto mark = static_cast<std::uint8_t>(evictions_);
  for (std::size_t i = 0; i < buffer_.size(); i += kLineBytes) p[i] = mark;
  // A real system call (glibc caches no result of this one): the kernel entry and exit.
  syscall(SYS_getppid);
  ++evictions_;
  time_.sleepUntilNs(deadlineNs);
}

}  // namespace mimetic::firmware::rt
