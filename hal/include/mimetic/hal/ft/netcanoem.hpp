#pragma once
// ATI Industrial Automation NETCANOEM ("Net CAN OEM") six-axis F/T sensor protocol, as used by
// the wrist sensors (sec. 5.1). Classic CAN, 11-bit identifiers:
//
//   identifier = base_id << 4 | opcode        base_id 0x00..0x7F (7 bits), opcode 0x0..0xF
//
//   opcode  request (master)          reply (sensor, same identifier unless noted)
//   0x0     READ_SG, 0 bytes          0x0: status u16, SG0, SG2, SG4 (int16)   8 bytes
//                                     0x1: SG1, SG3, SG5 (int16)              6 bytes
//   0x2     READ_MATRIX, 1 byte axis  0x2, 0x3, 0x4: row `axis` (Fx..Tz) of the calibration
//                                     matrix, two float32 per frame (SG0 SG1 | SG2 SG3 | SG4 SG5)
//   0x5     READ_SERIAL, 0 bytes      8 ASCII bytes
//   0x6     SET_ACTIVE_CAL, 1 byte    1 byte: the calibration now active
//   0x7     READ_COUNTS_PER_UNIT      counts per force int32, counts per torque int32
//   0x8     READ_UNIT_CODES           force unit u8, torque unit u8
//   0x9     READ_DIAGNOSTIC, 1 byte   int16 ADC reading
//   0xC     RESET, 0 bytes            (none)
//   0xD     SET_BASE_ID, 1 byte       1 byte
//   0xE     SET_BAUD, 1 byte          1 byte (divisor code)
//   0xF     READ_FIRMWARE, 0 bytes    major u8, minor u8, build u16
// All multi-byte fields are big-endian. One wrench read is three frames (request + 2 replies).
// wrench = diag(1/cpf x3, 1/cpt x3) . C . (gauges - bias), times the unit-code factor to SI.
//
// Assumptions (from ATI document 9620-05-NET CANOEM and open-source drivers that follow it;
// to be checked against the sensor): the opcode table above; the gauge interleaving of the two
// READ_SG replies; status word bits as in kStatusBits below (bit 15 = any error); unit codes
// as on the ATI Net F/T (force 1 lbf, 2 N, 3 klbf, 4 kN, 5 kgf, 6 gf; torque 1 lbf-in,
// 2 lbf-ft, 3 Nm, 4 Nmm, 5 kgf-cm, 6 kNm). The protocol has no saturation flag of its own: a
// gauge at the int16 limits (+-32767, -32768) is reported as saturated.
//
// Real-time safe: codecs and NetCanOemReader are noexcept and allocation-free.

#include <array>
#include <cstdint>

#include "mimetic/hal/can/can_frame.hpp"
#include "mimetic/hal/canopen/frame_status.hpp"

namespace mimetic::hal::ft {

using can::CanFrame;
using canopen::FrameStatus;

enum class Opcode : std::uint8_t {
  ReadSg = 0x0,
  ReadSgSecond = 0x1,  ///< the second READ_SG reply
  ReadMatrix = 0x2,    ///< replies 0x2, 0x3, 0x4
  ReadSerial = 0x5,
  SetActiveCalibration = 0x6,
  ReadCountsPerUnit = 0x7,
  ReadUnitCodes = 0x8,
  ReadDiagnostic = 0x9,
  Reset = 0xC,
  SetBaseId = 0xD,
  SetBaudRate = 0xE,
  ReadFirmware = 0xF,
};

inline constexpr std::uint8_t kMaxBaseId = 0x7F;

constexpr std::uint32_t netCanOemId(std::uint8_t baseId, Opcode op) noexcept {
  return static_cast<std::uint32_t>(baseId) << 4 | static_cast<std::uint32_t>(op);
}

using Gauges = std::array<std::int16_t, 6>;  ///< SG0..SG5 [counts]
using GaugeBias = std::array<double, 6>;     ///< [counts]
using Wrench = std::array<double, 6>;        ///< Fx Fy Fz [N], Tx Ty Tz [Nm], sensor frame

/// Status word bits (reply 0x0 bytes 0-1).
struct StatusBit {
  std::uint16_t mask;
  const char* name;
};
inline constexpr std::array<StatusBit, 14> kStatusBits{{
    {0x0001, "watchdog reset"},
    {0x0002, "DAC/ADC check too high"},
    {0x0004, "DAC/ADC check too low"},
    {0x0008, "artificial analog ground out of range"},
    {0x0010, "power supply too high"},
    {0x0020, "power supply too low"},
    {0x0040, "bad active calibration"},
    {0x0080, "EEPROM failure"},
    {0x0100, "configuration invalid"},
    {0x0800, "sensor temperature too high"},
    {0x1000, "sensor temperature too low"},
    {0x2000, "reserved status bit 13"},
    {0x4000, "CAN bus error"},
    {0x8000, "error (summary)"},
}};
/// The name of the lowest set bit of `status` other than the summary bit 15 ("error (summary)"
/// if only bit 15 or an unnamed bit is set, "ok" for 0). Static strings.
const char* statusName(std::uint16_t status) noexcept;

struct FtCalibration {
  std::array<std::array<double, 6>, 6> matrix{};  ///< rows Fx..Tz, columns SG0..SG5
  double countsPerForce = 1.0;                    ///< counts per force unit
  double countsPerTorque = 1.0;                   ///< counts per torque unit
  double forceToNewton = 1.0;                     ///< from the force unit code
  double torqueToNewtonMetre = 1.0;               ///< from the torque unit code
};

/// SI factor of an ATI unit code; 0 for an unknown code.
double forceUnitToNewton(std::uint8_t code) noexcept;
double torqueUnitToNewtonMetre(std::uint8_t code) noexcept;

// Requests.
CanFrame readSgRequest(std::uint8_t baseId) noexcept;
CanFrame readMatrixRequest(std::uint8_t baseId, std::uint8_t axis) noexcept;
CanFrame simpleRequest(std::uint8_t baseId, Opcode op) noexcept;  ///< 0 data bytes
CanFrame setActiveCalibrationRequest(std::uint8_t baseId, std::uint8_t calibration) noexcept;

// Replies (decoders for the master; encoders for the emulator and tests).
FrameStatus decodeSgFirst(const CanFrame& f, std::uint8_t baseId, std::uint16_t& status,
                          Gauges& gauges) noexcept;  ///< fills SG0, SG2, SG4
FrameStatus decodeSgSecond(const CanFrame& f, std::uint8_t baseId,
                           Gauges& gauges) noexcept;  ///< fills SG1, SG3, SG5
CanFrame encodeSgFirst(std::uint8_t baseId, std::uint16_t status, const Gauges& g) noexcept;
CanFrame encodeSgSecond(std::uint8_t baseId, const Gauges& g) noexcept;
/// Matrix reply part 0..2 (opcode 0x2..0x4): fills row[2 part], row[2 part + 1]; `part` out.
FrameStatus decodeMatrixPart(const CanFrame& f, std::uint8_t baseId, int& part,
                             std::array<double, 6>& row) noexcept;
CanFrame encodeMatrixPart(std::uint8_t baseId, int part, const std::array<float, 6>& row) noexcept;
/// BadContent: a count of zero or below.
FrameStatus decodeCountsPerUnit(const CanFrame& f, std::uint8_t baseId, std::int32_t& perForce,
                                std::int32_t& perTorque) noexcept;
CanFrame encodeCountsPerUnit(std::uint8_t baseId, std::int32_t perForce,
                             std::int32_t perTorque) noexcept;
/// BadContent: an unknown unit code.
FrameStatus decodeUnitCodes(const CanFrame& f, std::uint8_t baseId, std::uint8_t& force,
                            std::uint8_t& torque) noexcept;
CanFrame encodeUnitCodes(std::uint8_t baseId, std::uint8_t force, std::uint8_t torque) noexcept;
/// 8 ASCII characters, NUL-terminated in `serial`.
FrameStatus decodeSerial(const CanFrame& f, std::uint8_t baseId,
                         std::array<char, 9>& serial) noexcept;

/// Gauges at the int16 limits, one bit per gauge (bit i = SG i).
std::uint8_t saturatedGauges(const Gauges& g) noexcept;
/// wrench = unit . diag(1/cpf, 1/cpt) . C . (g - bias)
Wrench computeWrench(const FtCalibration& cal, const Gauges& g, const GaugeBias& bias) noexcept;

/// One sensor's cyclic read: start() gives the READ_SG request, onFrame() takes the two
/// replies (in either order), poll() applies the deadline.
class NetCanOemReader {
 public:
  enum class Status : std::uint8_t {
    Idle,
    Waiting,
    Ok,
    Saturated,      ///< complete, but a gauge is at its limit: the wrench is not trustworthy
    StatusError,    ///< complete, the sensor's status word is non-zero: see statusWord()
    Timeout,        ///< not both replies before the deadline
    ProtocolError,  ///< a reply with the sensor's identifiers but the wrong length or format
  };

  NetCanOemReader(std::uint8_t baseId, const FtCalibration& calibration,
                  std::uint64_t timeoutNs) noexcept;

  CanFrame start(std::uint64_t nowNs) noexcept;
  Status onFrame(const CanFrame& frame) noexcept;
  Status poll(std::uint64_t nowNs) noexcept;

  /// Bias (tare): the last complete gauge reading becomes the zero. False without one.
  bool tare() noexcept;
  void setBias(const GaugeBias& bias) noexcept { bias_ = bias; }
  const GaugeBias& bias() const noexcept { return bias_; }

  Status status() const noexcept { return status_; }
  const Wrench& wrench() const noexcept { return wrench_; }  ///< of the last complete read
  const Gauges& gauges() const noexcept { return gauges_; }
  std::uint16_t statusWord() const noexcept { return statusWord_; }
  std::uint8_t saturatedMask() const noexcept { return saturated_; }
  std::uint8_t baseId() const noexcept { return baseId_; }

 private:
  void complete() noexcept;

  std::uint8_t baseId_;
  FtCalibration cal_;
  std::uint64_t timeoutNs_;
  std::uint64_t startNs_ = 0;
  Status status_ = Status::Idle;
  bool haveFirst_ = false;
  bool haveSecond_ = false;
  bool haveReading_ = false;
  Gauges pending_{};
  Gauges gauges_{};
  std::uint16_t pendingStatus_ = 0;
  std::uint16_t statusWord_ = 0;
  std::uint8_t saturated_ = 0;
  GaugeBias bias_{};
  Wrench wrench_{};
};
const char* toString(NetCanOemReader::Status status) noexcept;

/// Configure-time read of a sensor's calibration: serial, counts per unit, unit codes and the
/// six matrix rows, one request at a time. request() is the frame to send for the current step;
/// onFrame() returns Ok when it advanced a step; done() when everything is read.
class CalibrationReader {
 public:
  explicit CalibrationReader(std::uint8_t baseId) noexcept : baseId_(baseId) {}
  bool done() const noexcept { return step_ >= kSteps; }
  /// The step under way, 0..8 (9 when done): serial, counts, units, then the six matrix rows.
  unsigned step() const noexcept { return static_cast<unsigned>(step_); }
  CanFrame request() const noexcept;
  FrameStatus onFrame(const CanFrame& frame) noexcept;
  /// "read counts per unit", "read matrix row Tz", ... (static strings).
  const char* stepName() const noexcept;
  const FtCalibration& calibration() const noexcept { return cal_; }
  const std::array<char, 9>& serial() const noexcept { return serial_; }

 private:
  static constexpr int kSteps = 9;  // serial, counts, units, 6 rows
  std::uint8_t baseId_;
  int step_ = 0;
  std::uint8_t partsSeen_ = 0;
  std::array<double, 6> row_{};
  FtCalibration cal_{};
  std::array<char, 9> serial_{};
};

}  // namespace mimetic::hal::ft
