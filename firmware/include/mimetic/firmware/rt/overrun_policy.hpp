#pragma once
// Decides when late ticks become a fault. An overrun is a tick whose compute finished after
// the next deadline; the loop then skips the deadlines already past (missed periods). One
// overrun is an outlier (a page fault, an SMI) and only counted; a configured number of
// CONSECUTIVE overruns means the loop cannot keep its period and is a fault.

#include <cstdint>

namespace mimetic::firmware::rt {

enum class OverrunVerdict : std::uint8_t {
  kOnTime,   ///< finished before the next deadline
  kOverrun,  ///< late, but the streak is below the fault threshold
  kFault,    ///< late for the faultAfter-th time in a row (and every later tick of the streak)
};

class OverrunPolicy {
 public:
  /// `faultAfterConsecutive`: overruns in a row that make a fault; 0 is taken as 1.
  explicit OverrunPolicy(std::uint32_t faultAfterConsecutive = 3) noexcept
      : faultAfter_(faultAfterConsecutive == 0 ? 1 : faultAfterConsecutive) {}

  /// Called once per tick by the loop: `overrun` whether it finished after the next deadline,
  /// `missedPeriods` deadlines skipped to resync (0 when on time). Real-time safe.
  OverrunVerdict onTick(bool overrun, std::uint64_t missedPeriods) noexcept {
    ++ticks_;
    if (!overrun) {
      currentStreak_ = 0;
      return OverrunVerdict::kOnTime;
    }
    ++totalOverruns_;
    missedPeriods_ += missedPeriods;
    ++currentStreak_;
    if (currentStreak_ > longestStreak_) longestStreak_ = currentStreak_;
    if (currentStreak_ < faultAfter_) return OverrunVerdict::kOverrun;
    faulted_ = true;
    return OverrunVerdict::kFault;
  }

  /// Counters since construction or reset(). Real-time safe.
  std::uint64_t ticks() const noexcept { return ticks_; }
  std::uint64_t totalOverruns() const noexcept { return totalOverruns_; }
  std::uint64_t missedPeriods() const noexcept { return missedPeriods_; }
  std::uint64_t currentStreak() const noexcept { return currentStreak_; }
  std::uint64_t longestStreak() const noexcept { return longestStreak_; }
  std::uint32_t faultAfterConsecutive() const noexcept { return faultAfter_; }
  /// Latched: true once any streak reached the threshold, until reset().
  bool faulted() const noexcept { return faulted_; }

  /// Clears the counters and the latch (keeps the threshold). Real-time safe.
  void reset() noexcept { *this = OverrunPolicy(faultAfter_); }

 private:
  std::uint32_t faultAfter_;
  std::uint64_t ticks_ = 0;
  std::uint64_t totalOverruns_ = 0;
  std::uint64_t missedPeriods_ = 0;
  std::uint64_t currentStreak_ = 0;
  std::uint64_t longestStreak_ = 0;
  bool faulted_ = false;
};

}  // namespace mimetic::firmware::rt
