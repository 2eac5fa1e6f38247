#include "mimetic/control/homing_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mimetic {

namespace {

// The minimum-jerk blend s(u) = 10u^3 - 15u^4 + 6u^5, u in [0, 1]; its peak slope is 15/8.
constexpr double kPeakSlope = 15.0 / 8.0;

double blend(double u) noexcept {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

}  // namespace

void HomingTrajectory::plan(const Eigen::VectorXd& from, const Eigen::VectorXd& to,
                            const Eigen::VectorXd& velocityLimit, const HomingOptions& options) {
  if (from.size() != to.size() || from.size() != velocityLimit.size()) {
    throw std::invalid_argument("homing: from, to and velocity limits have " +
                                std::to_string(from.size()) + ", " + std::to_string(to.size()) +
                                " and " + std::to_string(velocityLimit.size()) + " entries");
  }
  if (!(options.speedFraction > 0.0 && options.speedFraction <= 1.0) ||
      !(options.minSeconds >= 0.0)) {
    throw std::invalid_argument("homing: speedFraction must be in (0, 1] and minSeconds >= 0");
  }
  if (!from.allFinite() || !to.allFinite()) {
    throw std::invalid_argument("homing: a start or home position is not finite");
  }
  double duration = options.minSeconds;
  for (Eigen::Index j = 0; j < from.size(); ++j) {
    const double limit = velocityLimit[j];
    if (!(limit > 0.0) || !std::isfinite(limit)) continue;
    duration = std::max(duration,
                        kPeakSlope * std::abs(to[j] - from[j]) / (options.speedFraction * limit));
  }
  from_ = from;
  to_ = to;
  duration_ = duration;
}

void HomingTrajectory::sample(double t, Eigen::VectorXd& q) const noexcept {
  const double s = duration_ > 0.0 ? blend(t / duration_) : 1.0;
  q = from_ + s * (to_ - from_);  // same size as planned: no reallocation
}

double HomingTrajectory::peakRate(int j) const noexcept {
  if (j < 0 || j >= from_.size() || duration_ <= 0.0) return 0.0;
  return kPeakSlope * std::abs(to_[j] - from_[j]) / duration_;
}

}  // namespace mimetic
