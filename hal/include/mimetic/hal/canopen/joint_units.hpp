#pragma once
// Drive units <-> joint units, per joint from the bus configuration (config/can/README.md):
//
//   q [rad]        = offset + direction * 2 pi * counts / (counts_per_rev * gear_ratio)
//   qdot [rad/s]   = direction * 2 pi * counts_per_s / (counts_per_rev * gear_ratio)
//   tau [Nm]       = direction * gear_ratio * rated_torque * per_mille / 1000
//
// counts_per_rev is the motor encoder's counts per motor revolution, gear_ratio motor turns per
// joint turn (> 0), direction +1 or -1, offset the joint angle at zero counts, rated_torque the
// motor's rated torque 0x6076 in Nm. Real-time safe.
//
// 32-bit wrap-around: the drives report the multi-turn position as an int32 that wraps. With
// 2^17 counts/rev and gear 100 a joint turn is 13.1 M counts, so a joint stays inside +-163
// turns: a limited-range joint never wraps if its offset is set near zero counts. For
// continuous joints PositionUnwrapper extends the counts to 64 bits (modular differences,
// valid while the drive moves less than 2^31 counts between two samples).

#include <cstdint>

namespace mimetic::hal::canopen {

struct JointScale {
  double countsPerRev = 1.0;
  double gearRatio = 1.0;
  int direction = 1;  ///< +1 or -1
  double offsetRad = 0.0;
  double ratedTorqueNm = 0.0;  ///< motor rated torque (0x6076); 0: torque unknown

  double countsPerRadian() const noexcept;
};

double countsToRadians(std::int64_t counts, const JointScale& s) noexcept;
double countsPerSecondToRadiansPerSecond(std::int32_t countsPerS, const JointScale& s) noexcept;
double perMilleToNewtonMetres(std::int16_t perMille, const JointScale& s) noexcept;

enum class UnitStatus : std::uint8_t { Ok, OutOfRange /* the result does not fit int32 */ };
/// radians -> counts, rounded to nearest; saturates at the int32 limits and reports OutOfRange
/// (also for a non-finite angle, which gives the offset's counts, i.e. 0).
UnitStatus radiansToCounts(double q, const JointScale& s, std::int32_t& counts) noexcept;

/// Extends int32 drive counts to a continuous int64 across wrap-arounds.
class PositionUnwrapper {
 public:
  std::int64_t update(std::int32_t raw) noexcept;
  void reset() noexcept { started_ = false; }

 private:
  std::int32_t last_ = 0;
  std::int64_t total_ = 0;
  bool started_ = false;
};

}  // namespace mimetic::hal::canopen
