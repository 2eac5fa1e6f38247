// Drive counts <-> joint radians.
#include "mimetic/hal/canopen/joint_units.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace mimetic::hal::canopen {

double JointScale::countsPerRadian() const noexcept {
  return countsPerRev * gearRatio / (2.0 * std::numbers::pi);
}

double countsToRadians(std::int64_t counts, const JointScale& s) noexcept {
  return s.offsetRad +
         static_cast<double>(s.direction) * static_cast<double>(counts) / s.countsPerRadian();
}

double countsPerSecondToRadiansPerSecond(std::int32_t countsPerS, const JointScale& s) noexcept {
  return static_cast<double>(s.direction) * static_cast<double>(countsPerS) / s.countsPerRadian();
}

double perMilleToNewtonMetres(std::int16_t perMille, const JointScale& s) noexcept {
  return static_cast<double>(s.direction) * s.gearRatio * s.ratedTorqueNm *
         static_cast<double>(perMille) / 1000.0;
}

UnitStatus radiansToCounts(double q, const JointScale& s, std::int32_t& counts) noexcept {
  const double c =
      std::round((q - s.offsetRad) * s.countsPerRadian() * static_cast<double>(s.direction));
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  if (!std::isfinite(c)) {
    counts = 0;
    return UnitStatus::OutOfRange;
  }
  if (c > kMax) {
    counts = std::numeric_limits<std::int32_t>::max();
    return UnitStatus::OutOfRange;
  }
  if (c < kMin) {
    counts = std::numeric_limits<std::int32_t>::min();
    return UnitStatus::OutOfRange;
  }
  counts = static_cast<std::int32_t>(c);
  return UnitStatus::Ok;
}

std::int64_t PositionUnwrapper::update(std::int32_t raw) noexcept {
  if (!started_) {
    started_ = true;
    last_ = raw;
    total_ = raw;
    return total_;
  }
  // Modular difference: wraps correctly across INT32_MAX -> INT32_MIN.
  const auto delta = static_cast<std::int32_t>(static_cast<std::uint32_t>(raw) -
                                               static_cast<std::uint32_t>(last_));
  last_ = raw;
  total_ += delta;
  return total_;
}

}  // namespace mimetic::hal::canopen
