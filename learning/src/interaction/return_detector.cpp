#include "mimetic/learning/interaction/return_detector.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mimetic/learning/mocap/features.hpp"

namespace mimetic::interaction {

ReturnDetector::ReturnDetector(const mocap::MarkerSet& set, const ReturnOptions& options)
    : options_(options) {
  if (!(options.hangBelow > 0.0) || !(options.minPeak > 0.0) || !(options.minDrop > 0.0) ||
      !(options.minSpeed > 0.0) || !(options.rateHz > 0.0) || options.speedFrames < 1 ||
      options.speedFrames > kMaxSpeedFrames || options.minFrames < 0) {
    throw std::invalid_argument(
        "return detector: hangBelow, minPeak, minDrop, minSpeed, rateHz "
        "> 0, speedFrames 1.." +
        std::to_string(kMaxSpeedFrames) + ", minFrames >= 0");
  }
  hands_[0].hand = mocap::upperBodyFeatureOffset(set, "r_hand");
  hands_[0].shoulder = mocap::upperBodyFeatureOffset(set, "r_shoulder");
  hands_[1].hand = mocap::upperBodyFeatureOffset(set, "l_hand");
  hands_[1].shoulder = mocap::upperBodyFeatureOffset(set, "l_shoulder");
}

void ReturnDetector::reset() noexcept {
  for (Hand& h : hands_) {
    h.peak = 0.0;
    h.returned = false;
  }
  filled_ = next_ = holding_ = 0;
  returning_ = false;
}

bool ReturnDetector::update(const double* values, const std::uint8_t* mask) noexcept {
  const auto seen = [&](int i) {
    return (mask == nullptr || mask[i] != 0) && std::isfinite(values[i]);
  };
  returning_ = false;
  std::array<double, 2> extension{};
  for (std::size_t k = 0; k < 2; ++k) {
    const Hand& h = hands_[k];
    for (int a = 0; a < 3; ++a) {
      if (!seen(h.hand + a) || !seen(h.shoulder + a)) return returning_;  // a hand unseen
    }
    // From where the hand hangs: under the shoulder, in the base frame (z up, x forward).
    const double dx = values[h.hand] - values[h.shoulder];
    const double dy = values[h.hand + 1] - values[h.shoulder + 1];
    const double dz = values[h.hand + 2] - (values[h.shoulder + 2] - options_.hangBelow);
    extension[k] = std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  const int window = options_.speedFrames;
  const bool full = filled_ >= window;
  const double drop = options_.minSpeed * static_cast<double>(window) / options_.rateHz;
  for (std::size_t k = 0; k < 2; ++k) {
    Hand& h = hands_[k];
    const double e = extension[k];
    const double before = h.history[static_cast<std::size_t>(next_)];  // window frames ago
    h.history[static_cast<std::size_t>(next_)] = e;
    const bool movingBack = full && before - e > drop;
    if (h.returned && !movingBack) {
      // That return is over: the hand's next raise is measured from where it came back to.
      h.returned = false;
      h.peak = e;
    }
    if (e > h.peak) h.peak = e;
    if (movingBack && h.peak >= options_.minPeak && h.peak - e >= options_.minDrop) {
      h.returned = true;
      returning_ = true;
      holding_ = options_.minFrames;
    }
  }
  if (holding_ > 0) {
    returning_ = true;
    --holding_;
  }
  next_ = (next_ + 1) % window;
  if (filled_ < window) ++filled_;
  return returning_;
}

}  // namespace mimetic::interaction
