#include "mimetic/learning/interaction/rest_detector.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "mimetic/learning/mocap/features.hpp"

namespace mimetic::interaction {

RestDetector::RestDetector(const mocap::MarkerSet& set, const RestOptions& options)
    : options_(options) {
  if (options.window < 2 || !(options.stillRange > 0.0) || !(options.handsNearBody > 0.0)) {
    throw std::invalid_argument("rest detector: window >= 2, stillRange and handsNearBody > 0");
  }
  dims_ = mocap::kBaseFeatureDims + 3 * static_cast<int>(set.upperBody.size());
  rh_ = mocap::upperBodyFeatureOffset(set, "r_hand");
  lh_ = mocap::upperBodyFeatureOffset(set, "l_hand");
  rs_ = mocap::upperBodyFeatureOffset(set, "r_shoulder");
  ls_ = mocap::upperBodyFeatureOffset(set, "l_shoulder");
  ring_.assign(static_cast<std::size_t>(options.window) * static_cast<std::size_t>(dims_),
               std::numeric_limits<double>::quiet_NaN());
}

void RestDetector::reset() noexcept {
  for (double& v : ring_) v = std::numeric_limits<double>::quiet_NaN();
  filled_ = next_ = 0;
  rest_ = false;
}

bool RestDetector::update(const double* values, const std::uint8_t* mask) noexcept {
  double* row = ring_.data() + static_cast<std::ptrdiff_t>(next_) * dims_;
  for (int i = 0; i < dims_; ++i) {
    const bool seen = mask == nullptr || mask[i] != 0;
    row[i] = seen ? values[i] : std::numeric_limits<double>::quiet_NaN();
  }
  next_ = (next_ + 1) % options_.window;
  if (filled_ < options_.window) ++filled_;
  rest_ = false;
  if (filled_ < options_.window) return rest_;

  // Hands down by the body, in the latest frame (z up, base frame at the pelvis).
  const auto ok = [](double v) { return std::isfinite(v); };
  for (int hand : {rh_, lh_}) {
    const double hx = row[hand], hy = row[hand + 1], hz = row[hand + 2];
    const double shoulder = std::isfinite(row[rs_ + 2]) && std::isfinite(row[ls_ + 2])
                                ? 0.5 * (row[rs_ + 2] + row[ls_ + 2])
                                : std::numeric_limits<double>::quiet_NaN();
    if (!ok(hx) || !ok(hy) || !ok(hz) || !ok(shoulder)) return rest_;
    if (hz > shoulder - options_.handsBelowShoulders) return rest_;
    if (std::hypot(hx, hy) > options_.handsNearBody) return rest_;
    if (hx > options_.handsForward) return rest_;  // held out in front: a low five or low ten
  }
  // Still: every upper-body coordinate within stillRange over the window.
  for (int i = mocap::kBaseFeatureDims; i < dims_; ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int k = 0; k < options_.window; ++k) {
      const double v = ring_[static_cast<std::size_t>(k) * static_cast<std::size_t>(dims_) +
                             static_cast<std::size_t>(i)];
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > options_.stillRange) return rest_;
  }
  rest_ = true;
  return rest_;
}

}  // namespace mimetic::interaction
