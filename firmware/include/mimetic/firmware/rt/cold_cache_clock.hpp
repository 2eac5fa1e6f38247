#pragma once
// Virtual time whose every wait leaves the caches and the TLB cold: sleepUntilNs() writes a
// buffer larger than any last-level cache and enters the kernel once (on a kernel with page
// table isolation and no PCID that also empties the TLB). The tick after it pays for every
// line and page it touches, as a real tick does after the host or another tenant ran on its
// CPU in between. Timed with these waits, a tick's compute is the worst case that noise makes
// of it (the upper tail of a real session) and, unlike that tail, is reproducible from run to
// run: the measure for the tick's memory footprint. Not real-time: a benchmark's clock.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mimetic/firmware/rt/tick_clock.hpp"

namespace mimetic::firmware::rt {

class ColdCacheClock final : public TickClock {
 public:
  /// `evictBytes` (> 0) is written at every wait; the default is twice a 32 MiB L3.
  explicit ColdCacheClock(std::int64_t startNs = 0, std::size_t evictBytes = 64u << 20);

  std::int64_t nowNs() noexcept override { return time_.nowNs(); }
  /// Empties the caches and the TLB, then moves the time to the deadline.
  void sleepUntilNs(std::int64_t deadlineNs) noexcept override;

  /// The waits so far (each one evicted).
  std::uint64_t evictions() const noexcept { return evictions_; }

 private:
  VirtualClock time_;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t evictions_ = 0;
};

}  // namespace mimetic::firmware::rt
