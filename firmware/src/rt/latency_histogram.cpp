#include "mimetic/firmware/rt/latency_histogram.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace mimetic::firmware::rt {

namespace {
std::int64_t ceilUs(std::int64_t ns) noexcept {
  return (ns + 999) / 1000;
}
}  // namespace

void LatencyHistogram::record(std::int64_t ns) noexcept {
  ns = std::clamp<std::int64_t>(ns, 0, kSaturationNs);  // keeps sumNs_ far from overflow
  if (ns <= kMaxUs * 1000) {
    ++buckets_[static_cast<std::size_t>(ceilUs(ns))];
  } else {
    ++overflow_;
  }
  if (count_ == 0 || ns < minNs_) minNs_ = ns;
  if (count_ == 0 || ns > maxNs_) maxNs_ = ns;
  sumNs_ += ns;
  ++count_;
}

double LatencyHistogram::meanNs() const noexcept {
  return count_ == 0 ? 0.0 : static_cast<double>(sumNs_) / static_cast<double>(count_);
}

std::uint64_t LatencyHistogram::bucket(std::int64_t us) const noexcept {
  if (us < 0 || us > kMaxUs) return 0;
  return buckets_[static_cast<std::size_t>(us)];
}

std::int64_t LatencyHistogram::percentileUs(double p) const noexcept {
  if (count_ == 0) return 0;
  p = std::clamp(p, 0.0, 100.0);
  // Rank of the sample we want, 1-based; the epsilon keeps 99.9 % of 30000 at 29970, not 29971.
  const double exact = p / 100.0 * static_cast<double>(count_);
  auto rank = static_cast<std::uint64_t>(std::ceil(exact - 1e-9));
  rank = std::clamp<std::uint64_t>(rank, 1, count_);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBuckets; ++b) {
    seen += buckets_[b];
    if (seen >= rank) return static_cast<std::int64_t>(b);
  }
  return ceilUs(maxNs_);  // in the overflow: the best bound we have is the maximum
}

std::uint64_t LatencyHistogram::countAboveUs(std::int64_t us) const noexcept {
  if (us < 0) return count_;
  us = std::min(us, kMaxUs);  // beyond the last bucket only the overflow total is known
  std::uint64_t above = overflow_;
  for (auto b = static_cast<std::size_t>(us) + 1; b < kBuckets; ++b) above += buckets_[b];
  return above;
}

void LatencyHistogram::reset() noexcept {
  buckets_.fill(0);  // in place: a temporary histogram would put 160 KiB on the stack
  overflow_ = count_ = 0;
  minNs_ = maxNs_ = sumNs_ = 0;
}

void LatencyHistogram::merge(const LatencyHistogram& other) noexcept {
  if (other.count_ == 0) return;
  for (std::size_t b = 0; b < kBuckets; ++b) buckets_[b] += other.buckets_[b];
  minNs_ = count_ == 0 ? other.minNs_ : std::min(minNs_, other.minNs_);
  maxNs_ = count_ == 0 ? other.maxNs_ : std::max(maxNs_, other.maxNs_);
  overflow_ += other.overflow_;
  sumNs_ += other.sumNs_;
  count_ += other.count_;
}

std::string formatSummary(const LatencyHistogram& histogram, std::int64_t thresholdUs) {
  char threshold[32];
  if (thresholdUs % 1000 == 0) {
    std::snprintf(threshold, sizeof threshold, ">%" PRId64 "ms", thresholdUs / 1000);
  } else {
    std::snprintf(threshold, sizeof threshold, ">%" PRId64 "us", thresholdUs);
  }
  char line[160];
  std::snprintf(line, sizeof line,
                "p50 %" PRId64 " us p99 %" PRId64 " us p99.9 %" PRId64 " us max %" PRId64
                " us n=%" PRIu64 " %s: %" PRIu64,
                histogram.percentileUs(50.0), histogram.percentileUs(99.0),
                histogram.percentileUs(99.9), ceilUs(histogram.maxNs()), histogram.count(),
                threshold, histogram.countAboveUs(thresholdUs));
  return line;
}

}  // namespace mimetic::firmware::rt
