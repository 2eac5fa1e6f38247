#pragma once
// One emulated ATI NETCANOEM wrist F/T sensor (hal/ft/netcanoem.hpp) at one base id.
//
// It answers READ_SG (reply 0x0: status + SG0 SG2 SG4, then 0x1: SG1 SG3 SG5), READ_MATRIX
// (the three parts 0x2..0x4 of the requested row), READ_SERIAL, READ_COUNTS_PER_UNIT,
// READ_UNIT_CODES (N, Nm), READ_FIRMWARE, SET_ACTIVE_CAL (echoed) and READ_DIAGNOSTIC; RESET,
// SET_BASE_ID and SET_BAUD are ignored (they would move the sensor off the configured plan).
// A frame is a request only with the request's length (READ_MATRIX, SET_ACTIVE_CAL and
// READ_DIAGNOSTIC 1 byte, the others 0), so replies of other sensors are never mistaken.
//
// The gauges follow the set wrench through the inverse of the sensor's calibration matrix,
//
//   gauges = bias + C^-1 . (cpf Fx, cpf Fy, cpf Fz, cpt Tx, cpt Ty, cpt Tz)   (rounded)
//
// so the master's computeWrench(C, gauges, bias) gives the wrench back (to the rounding of a
// gauge count: about 5 mN and 0.25 mNm with the default scale). The default matrix is
// non-diagonal, well conditioned (diagonally dominant, a fixed pattern that differs per base
// id) and stored as float32, as sent; the inverse is of the float matrix. The constant gauge
// bias makes a master that does not tare read a wrong wrench. A gauge outside int16 clamps at
// the limit (saturation, as a real overload); setSaturated() forces every gauge to its limit.
//
// Construction allocates nothing after the matrix inverse; onFrame is noexcept and
// allocation-free.

#include <array>
#include <cstdint>

#include "mimetic/hal/ft/netcanoem.hpp"
#include "mimetic/plant/frame_sink.hpp"

namespace mimetic::plant {

using hal::ft::Gauges;
using hal::ft::Wrench;

struct FtSensorParams {
  std::uint8_t baseId = 1;  ///< 0..127
  /// Calibration matrix rows Fx..Tz, columns SG0..SG5 [calibrated counts per gauge count];
  /// all zero: defaultCalibrationMatrix(baseId).
  std::array<std::array<float, 6>, 6> matrix{};
  std::int32_t countsPerForce = 1'000'000;   ///< calibrated counts per N
  std::int32_t countsPerTorque = 1'000'000;  ///< calibrated counts per Nm
  /// Constant gauge offset [counts]; the all-zero default is replaced by a fixed pattern
  /// (about 300..1500 counts) unless `zeroBias` is set.
  Gauges bias{};
  bool zeroBias = false;
  std::array<char, 8> serial{'F', 'T', '0', '0', '0', '0', '0', '0'};  ///< "FT000001" for base 1
  bool serialFromBaseId = true;  ///< the last digits of `serial` become the base id
  std::uint8_t firmwareMajor = 2;
  std::uint8_t firmwareMinor = 1;
  std::uint16_t firmwareBuild = 7;
};

/// The default matrix: diag(cpf / 200 x3, cpt / 4000 x3) -- one gauge count is 5 mN or
/// 0.25 mNm -- times (I + 0.1 M), M a fixed pattern of entries in [-1, 1] (zero diagonal)
/// that depends on the base id. Configure time.
std::array<std::array<float, 6>, 6> defaultCalibrationMatrix(std::uint8_t baseId,
                                                             std::int32_t countsPerForce,
                                                             std::int32_t countsPerTorque);

class FtSensorEmulator {
 public:
  /// Throws std::invalid_argument for a base id above 127, non-positive counts per unit or a
  /// singular matrix.
  explicit FtSensorEmulator(const FtSensorParams& params);

  /// One received frame; requests to this sensor are answered in `out` at once. Real-time safe.
  void onFrame(const hal::can::CanFrame& frame, FrameSink& out) noexcept;

  /// The wrench the sensor feels: Fx Fy Fz [N], Tx Ty Tz [Nm], sensor frame. Non-finite
  /// components are ignored (the previous wrench stays). Real-time safe.
  void setWrench(const Wrench& wrench) noexcept;
  /// Forces every gauge to its int16 limit (on) or back to the wrench's gauges (off).
  void setSaturated(bool on) noexcept { forcedSaturation_ = on; }
  /// The status word of READ_SG reply 0x0 (0: ok; non-zero: a status error, bit 15 = summary).
  void setStatusWord(std::uint16_t word) noexcept { statusWord_ = word; }

  const Wrench& wrench() const noexcept { return wrench_; }
  /// The gauges the next READ_SG reports (saturation applied).
  Gauges gauges() const noexcept;
  bool saturated() const noexcept;
  std::uint16_t statusWord() const noexcept { return statusWord_; }
  std::uint8_t baseId() const noexcept { return params_.baseId; }
  const FtSensorParams& params() const noexcept { return params_; }
  /// The calibration as the master reads it (float matrix widened to double, unit codes N/Nm).
  hal::ft::FtCalibration calibration() const noexcept;
  std::uint64_t readCount() const noexcept { return reads_; }

 private:
  void replyMatrixRow(std::uint8_t axis, FrameSink& out) const noexcept;

  FtSensorParams params_;
  std::array<std::array<double, 6>, 6> inverse_{};
  Wrench wrench_{};
  std::array<double, 6> rawGauges_{};  // bias + C^-1 w, before rounding and clamping
  std::uint16_t statusWord_ = 0;
  std::uint8_t activeCalibration_ = 0;
  bool forcedSaturation_ = false;
  std::uint64_t reads_ = 0;
};

}  // namespace mimetic::plant
