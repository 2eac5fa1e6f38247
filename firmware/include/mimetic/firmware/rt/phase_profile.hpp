#pragma once
// Where a periodic handler's time goes: for each of its N phases the samples, their sum and
// the longest, in ns. A phase ends at mark() and began where the previous mark (or begin())
// left off. O(1), no allocation, three cache lines for five phases: cheap enough to run on
// every tick, unlike a histogram per phase. Read it while the handler does not run.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

namespace mimetic::firmware::rt {

template <std::size_t N>
class PhaseProfile {
 public:
  /// The handler starts at `nowNs`. Real-time safe.
  void begin(std::int64_t nowNs) noexcept { lastNs_ = nowNs; }
  /// Phase `phase` (< N) ended at `nowNs`. Real-time safe.
  void mark(std::size_t phase, std::int64_t nowNs) noexcept {
    const std::int64_t ns = std::max<std::int64_t>(nowNs - lastNs_, 0);
    lastNs_ = nowNs;
    Phase& p = phases_[phase];
    ++p.count;
    p.sumNs += ns;
    p.maxNs = std::max(p.maxNs, ns);
  }

  std::uint64_t count(std::size_t phase) const noexcept { return phases_[phase].count; }
  /// 0 for a phase without samples.
  double meanNs(std::size_t phase) const noexcept {
    const Phase& p = phases_[phase];
    return p.count == 0 ? 0.0 : static_cast<double>(p.sumNs) / static_cast<double>(p.count);
  }
  std::int64_t maxNs(std::size_t phase) const noexcept { return phases_[phase].maxNs; }

 private:
  struct Phase {
    std::uint64_t count = 0;
    std::int64_t sumNs = 0;
    std::int64_t maxNs = 0;
  };
  std::array<Phase, N> phases_{};
  std::int64_t lastNs_ = 0;
};

}  // namespace mimetic::firmware::rt
