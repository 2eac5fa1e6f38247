#pragma once
// A cyclictest-style latency histogram: 1 us buckets up to kMaxUs plus an overflow count, and
// the exact minimum, maximum and sum. record() is what the loop calls every tick (O(1), no
// allocation); the statistics walk the buckets and belong on the non-real-time side.
//
// Bucket convention: a sample of t ns goes into bucket ceil(t / 1000) us, so bucket b holds
// samples in (b - 1, b] us and "p99 = 52 us" means 99 % of the samples took at most 52 us.
// This makes countAboveUs() exact (no sample on a bucket edge is miscounted).

#include <array>
#include <cstdint>
#include <string>

namespace mimetic::firmware::rt {

class LatencyHistogram {
 public:
  /// Largest latency with its own bucket, in us (20 ms: ten 2 ms periods).
  static constexpr std::int64_t kMaxUs = 20'000;
  static constexpr std::size_t kBuckets = kMaxUs + 1;  // 0 .. kMaxUs us

  /// Samples above this (1000 s, no longer a latency) are stored as this, so the sum cannot
  /// overflow before 9 million of them.
  static constexpr std::int64_t kSaturationNs = 1'000'000'000'000;

  /// Adds one sample in ns; negative values (a clock read out of order) count as 0.
  /// Real-time safe.
  void record(std::int64_t ns) noexcept;

  /// Samples recorded. Real-time safe.
  std::uint64_t count() const noexcept { return count_; }
  /// Smallest / largest sample in ns (exact, not bucketed); 0 when empty. Real-time safe.
  std::int64_t minNs() const noexcept { return count_ == 0 ? 0 : minNs_; }
  std::int64_t maxNs() const noexcept { return count_ == 0 ? 0 : maxNs_; }
  /// Mean in ns (exact); 0 when empty. Real-time safe.
  double meanNs() const noexcept;
  /// Samples above kMaxUs (they still count in min, max, mean and percentiles). Real-time safe.
  std::uint64_t overflow() const noexcept { return overflow_; }
  /// Samples in bucket `us` (0 .. kMaxUs); 0 outside. Real-time safe.
  std::uint64_t bucket(std::int64_t us) const noexcept;

  /// The p-th percentile (p in [0, 100]) in us: the smallest b such that at least p % of the
  /// samples took at most b us (p = 0 gives the bucket of the minimum). A percentile that falls
  /// in the overflow reports the maximum, rounded up to us. 0 when empty.
  /// O(kBuckets), no allocation: call from the non-real-time side.
  std::int64_t percentileUs(double p) const noexcept;
  /// Samples strictly longer than `us` microseconds (exact; thresholds above kMaxUs are taken
  /// as kMaxUs, i.e. the overflow count). O(kBuckets); non-real-time side.
  std::uint64_t countAboveUs(std::int64_t us) const noexcept;

  /// Forgets every sample. O(kBuckets); not for the tick path.
  void reset() noexcept;
  /// Adds `other`'s samples to this one (e.g. per-run histograms into a lifetime one).
  /// O(kBuckets); not for the tick path.
  void merge(const LatencyHistogram& other) noexcept;

 private:
  std::array<std::uint64_t, kBuckets> buckets_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  std::int64_t minNs_ = 0;
  std::int64_t maxNs_ = 0;
  std::int64_t sumNs_ = 0;
};

/// One line for logs and the shell, e.g.
/// "p50 35 us p99 52 us p99.9 125 us max 2100 us n=30000 >1ms: 2" (">1ms" is samples above
/// `thresholdUs`, printed in ms when it is a whole number of ms). Allocates: not real-time safe.
std::string formatSummary(const LatencyHistogram& histogram, std::int64_t thresholdUs = 1000);

}  // namespace mimetic::firmware::rt
