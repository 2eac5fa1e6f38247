#include "mimetic/firmware/rt/interference_map.hpp"

#include <algorithm>
#include <cstdlib>

namespace mimetic::firmware::rt {

InterferenceMap::InterferenceMap(std::int64_t periodNs, InterferenceParams params) noexcept
    : periodNs_(std::max<std::int64_t>(periodNs, kBins)),
      binNs_(periodNs_ / kBins),
      params_(params) {}

std::int64_t InterferenceMap::phaseOf(std::int64_t ns) const noexcept {
  return ((ns % periodNs_) + periodNs_) % periodNs_;
}

int InterferenceMap::binOf(std::int64_t phaseNs) const noexcept {
  return static_cast<int>(std::min<std::int64_t>(phaseOf(phaseNs) / binNs_, kBins - 1));
}

bool InterferenceMap::noisy(int bin) const noexcept {
  return bins_[static_cast<std::size_t>(((bin % kBins) + kBins) % kBins)] >= params_.noisyCount;
}

void InterferenceMap::record(std::int64_t startNs) noexcept {
  std::uint32_t& b = bins_[static_cast<std::size_t>(binOf(startNs))];
  if (b < UINT32_MAX) ++b;
}

void InterferenceMap::halve() noexcept {
  for (std::uint32_t& b : bins_) b /= 2;
}

std::int64_t InterferenceMap::shiftAwayNs(std::int64_t phaseNs) const noexcept {
  const auto binsOf = [this](std::int64_t ns) {
    return static_cast<int>((ns + binNs_ - 1) / binNs_);
  };
  const int wake = binOf(phaseNs), before = binsOf(params_.guardBeforeNs),
            after = binsOf(params_.guardAfterNs);
  bool threatened = false;
  for (int b = wake - before; b <= wake + after; ++b) threatened = threatened || noisy(b);
  if (!threatened) return 0;
  // The longest run of quiet bins, going round from a noisy one (the guard holds one).
  int first = 0;
  while (!noisy(first)) ++first;
  int bestStart = -1, bestLength = 0, start = -1;
  for (int i = 1; i <= kBins; ++i) {
    const int b = first + i;
    if (!noisy(b)) {
      if (start < 0) start = b;
      if (b - start + 1 > bestLength) {
        bestLength = b - start + 1;
        bestStart = start;
      }
    } else {
      start = -1;
    }
  }
  if (bestLength == 0) return 0;  // noise everywhere: nowhere better to go
  // The guard centred in the run when it fits, else the run's middle.
  const int guard = before + after + 1;
  const int target = bestLength >= guard ? bestStart + before + (bestLength - guard) / 2
                                         : bestStart + bestLength / 2;
  const std::int64_t targetNs = (target % kBins) * binNs_ + binNs_ / 2;
  std::int64_t shift = targetNs - phaseOf(phaseNs);
  if (shift > periodNs_ / 2) shift -= periodNs_;
  if (shift <= -periodNs_ / 2) shift += periodNs_;
  return std::abs(shift) < binNs_ ? 0 : shift;
}

}  // namespace mimetic::firmware::rt
