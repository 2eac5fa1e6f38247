#pragma once
// Where in the loop's period the platform interrupts the loop's CPU, and where the loop should
// wake instead: the CPU keeper (cpu_keeper.hpp) records the start of every interruption it sees
// while the loop sleeps, by its phase modulo the loop period, and asks the loop to move its
// deadlines away when one comes close to the loop's wake-up.
//
// Why: on the 2-core development VM the loop's CPU is interrupted once every millisecond, for
// 5-20 us, at a phase that drifts against the guest's clock by 1-12 us a second (the host's own
// timer), besides the guest kernel's scheduler tick at a fixed phase (loop.phase_ms). A session
// whose loop woke where the drifting interruptions passed had its compute p99.9 at 50-55 us
// where the others read 37-47 us.
//
// Pure bookkeeping on plain numbers: no clock, no thread. The keeper's thread owns it.

#include <array>
#include <cstdint>

namespace mimetic::firmware::rt {

struct InterferenceParams {
  /// Bins at least this full (interruptions recorded, halved every evaluation) are noisy: with
  /// one evaluation a second a bin holds about twice its rate. The host's 1 kHz interruptions
  /// fill one or two 25 us bins with about 1000 a second, the kernel's tick its bin with 250,
  /// the rest 10-70 a second a bin.
  std::uint32_t noisyCount = 150;
  std::int64_t guardBeforeNs = 100'000;  ///< no noisy bin this long before the wake-up ...
  std::int64_t guardAfterNs = 150'000;   ///< ... or this long after it (latency, compute)
};

class InterferenceMap {
 public:
  static constexpr int kBins = 80;  ///< 25 us bins for a 2 ms period

  /// For a loop of period `periodNs` (> 0); empty.
  explicit InterferenceMap(std::int64_t periodNs, InterferenceParams params = {}) noexcept;

  /// An interruption began at `startNs` (monotonic clock). Real-time safe.
  void record(std::int64_t startNs) noexcept;
  /// Halves every bin: the map forgets at half-life of one evaluation (the interruptions drift).
  void halve() noexcept;

  /// How far to move a loop that wakes at phase `phaseNs` (deadline modulo the period), in
  /// (-period/2, period/2]: 0 when no noisy bin is within its guard (or no better place is
  /// known), else to the middle of the longest run of quiet bins.
  std::int64_t shiftAwayNs(std::int64_t phaseNs) const noexcept;

  std::uint32_t count(int bin) const noexcept { return bins_[static_cast<std::size_t>(bin)]; }
  std::int64_t binNs() const noexcept { return binNs_; }

 private:
  std::int64_t phaseOf(std::int64_t ns) const noexcept;  // in [0, period)
  int binOf(std::int64_t phaseNs) const noexcept;
  bool noisy(int bin) const noexcept;

  std::int64_t periodNs_;
  std::int64_t binNs_;
  InterferenceParams params_;
  std::array<std::uint32_t, kBins> bins_{};
};

}  // namespace mimetic::firmware::rt
