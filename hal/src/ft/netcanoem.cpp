// ATI NETCANOEM codecs, wrench computation, the cyclic reader and the calibration reader.
#include "mimetic/hal/ft/netcanoem.hpp"

#include <bit>
#include <cmath>

#include "mimetic/hal/canopen/bytes.hpp"

namespace mimetic::hal::ft {

using canopen::getBe;
using canopen::putBe;

namespace {

CanFrame frame(std::uint8_t baseId, Opcode op, std::uint8_t length) noexcept {
  CanFrame f;
  f.id = netCanOemId(baseId, op);
  f.length = length;
  return f;
}

FrameStatus check(const CanFrame& f, std::uint8_t baseId, Opcode op, std::uint8_t length) noexcept {
  if (f.extended || f.id != netCanOemId(baseId, op)) return FrameStatus::WrongId;
  if (f.fd || f.remote || f.error) return FrameStatus::WrongFormat;
  if (f.length != length) return FrameStatus::WrongLength;
  return FrameStatus::Ok;
}

std::int16_t i16(const CanFrame& f, std::size_t at) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(getBe(f.data, at, 2)));
}
void putI16(CanFrame& f, std::size_t at, std::int16_t v) noexcept {
  putBe(f.data, at, 2, static_cast<std::uint16_t>(v));
}

}  // namespace

const char* statusName(std::uint16_t status) noexcept {
  if (status == 0) return "ok";
  for (const StatusBit& b : kStatusBits) {
    if (b.mask != 0x8000 && (status & b.mask) != 0) return b.name;
  }
  return "error (summary)";
}

double forceUnitToNewton(std::uint8_t code) noexcept {
  switch (code) {
    case 1:
      return 4.4482216152605;  // lbf
    case 2:
      return 1.0;  // N
    case 3:
      return 4448.2216152605;  // klbf
    case 4:
      return 1000.0;  // kN
    case 5:
      return 9.80665;  // kgf
    case 6:
      return 0.00980665;  // gf
    default:
      return 0.0;
  }
}

double torqueUnitToNewtonMetre(std::uint8_t code) noexcept {
  switch (code) {
    case 1:
      return 0.1129848290276167;  // lbf-in
    case 2:
      return 1.3558179483314004;  // lbf-ft
    case 3:
      return 1.0;  // N-m
    case 4:
      return 0.001;  // N-mm
    case 5:
      return 0.0980665;  // kgf-cm
    case 6:
      return 1000.0;  // kN-m
    default:
      return 0.0;
  }
}

CanFrame readSgRequest(std::uint8_t baseId) noexcept {
  return frame(baseId, Opcode::ReadSg, 0);
}

CanFrame readMatrixRequest(std::uint8_t baseId, std::uint8_t axis) noexcept {
  CanFrame f = frame(baseId, Opcode::ReadMatrix, 1);
  f.data[0] = axis;
  return f;
}

CanFrame simpleRequest(std::uint8_t baseId, Opcode op) noexcept {
  return frame(baseId, op, 0);
}

CanFrame setActiveCalibrationRequest(std::uint8_t baseId, std::uint8_t calibration) noexcept {
  CanFrame f = frame(baseId, Opcode::SetActiveCalibration, 1);
  f.data[0] = calibration;
  return f;
}

FrameStatus decodeSgFirst(const CanFrame& f, std::uint8_t baseId, std::uint16_t& status,
                          Gauges& g) noexcept {
  const FrameStatus s = check(f, baseId, Opcode::ReadSg, 8);
  if (s != FrameStatus::Ok) return s;
  status = static_cast<std::uint16_t>(getBe(f.data, 0, 2));
  g[0] = i16(f, 2);
  g[2] = i16(f, 4);
  g[4] = i16(f, 6);
  return s;
}

FrameStatus decodeSgSecond(const CanFrame& f, std::uint8_t baseId, Gauges& g) noexcept {
  const FrameStatus s = check(f, baseId, Opcode::ReadSgSecond, 6);
  if (s != FrameStatus::Ok) return s;
  g[1] = i16(f, 0);
  g[3] = i16(f, 2);
  g[5] = i16(f, 4);
  return s;
}

CanFrame encodeSgFirst(std::uint8_t baseId, std::uint16_t status, const Gauges& g) noexcept {
  CanFrame f = frame(baseId, Opcode::ReadSg, 8);
  putBe(f.data, 0, 2, status);
  putI16(f, 2, g[0]);
  putI16(f, 4, g[2]);
  putI16(f, 6, g[4]);
  return f;
}

CanFrame encodeSgSecond(std::uint8_t baseId, const Gauges& g) noexcept {
  CanFrame f = frame(baseId, Opcode::ReadSgSecond, 6);
  putI16(f, 0, g[1]);
  putI16(f, 2, g[3]);
  putI16(f, 4, g[5]);
  return f;
}

FrameStatus decodeMatrixPart(const CanFrame& f, std::uint8_t baseId, int& part,
                             std::array<double, 6>& row) noexcept {
  if (f.extended || (f.id >> 4) != baseId) return FrameStatus::WrongId;
  const std::uint32_t op = f.id & 0xF;
  if (op < 0x2 || op > 0x4) return FrameStatus::WrongId;
  if (f.fd || f.remote || f.error) return FrameStatus::WrongFormat;
  if (f.length != 8) return FrameStatus::WrongLength;
  const float a = std::bit_cast<float>(getBe(f.data, 0, 4));
  const float b = std::bit_cast<float>(getBe(f.data, 4, 4));
  if (!std::isfinite(a) || !std::isfinite(b)) return FrameStatus::BadContent;
  part = static_cast<int>(op) - 2;
  const std::size_t first = 2 * (op - 2);
  row[first] = a;
  row[first + 1] = b;
  return FrameStatus::Ok;
}

CanFrame encodeMatrixPart(std::uint8_t baseId, int part, const std::array<float, 6>& row) noexcept {
  CanFrame f = frame(baseId, static_cast<Opcode>(0x2 + part), 8);
  const std::size_t first = 2 * static_cast<std::size_t>(part);
  putBe(f.data, 0, 4, std::bit_cast<std::uint32_t>(row[first]));
  putBe(f.data, 4, 4, std::bit_cast<std::uint32_t>(row[first + 1]));
  return f;
}

FrameStatus decodeCountsPerUnit(const CanFrame& f, std::uint8_t baseId, std::int32_t& perForce,
                                std::int32_t& perTorque) noexcept {
  const FrameStatus s = check(f, baseId, Opcode::ReadCountsPerUnit, 8);
  if (s != FrameStatus::Ok) return s;
  const auto cpf = static_cast<std::int32_t>(getBe(f.data, 0, 4));
  const auto cpt = static_cast<std::int32_t>(getBe(f.data, 4, 4));
  if (cpf <= 0 || cpt <= 0) return FrameStatus::BadContent;
  perForce = cpf;
  perTorque = cpt;
  return s;
}

CanFrame encodeCountsPerUnit(std::uint8_t baseId, std::int32_t perForce,
                             std::int32_t perTorque) noexcept {
  CanFrame f = frame(baseId, Opcode::ReadCountsPerUnit, 8);
  putBe(f.data, 0, 4, static_cast<std::uint32_t>(perForce));
  putBe(f.data, 4, 4, static_cast<std::uint32_t>(perTorque));
  return f;
}

FrameStatus decodeUnitCodes(const CanFrame& f, std::uint8_t baseId, std::uint8_t& force,
                            std::uint8_t& torque) noexcept {
  const FrameStatus s = check(f, baseId, Opcode::ReadUnitCodes, 2);
  if (s != FrameStatus::Ok) return s;
  if (forceUnitToNewton(f.data[0]) == 0.0 || torqueUnitToNewtonMetre(f.data[1]) == 0.0) {
    return FrameStatus::BadContent;
  }
  force = f.data[0];
  torque = f.data[1];
  return s;
}

CanFrame encodeUnitCodes(std::uint8_t baseId, std::uint8_t force, std::uint8_t torque) noexcept {
  CanFrame f = frame(baseId, Opcode::ReadUnitCodes, 2);
  f.data[0] = force;
  f.data[1] = torque;
  return f;
}

FrameStatus decodeSerial(const CanFrame& f, std::uint8_t baseId,
                         std::array<char, 9>& serial) noexcept {
  const FrameStatus s = check(f, baseId, Opcode::ReadSerial, 8);
  if (s != FrameStatus::Ok) return s;
  for (std::size_t i = 0; i < 8; ++i) {
    const std::uint8_t c = f.data[i];
    if (c != 0 && (c < 0x20 || c > 0x7E)) return FrameStatus::BadContent;
  }
  for (std::size_t i = 0; i < 8; ++i) serial[i] = static_cast<char>(f.data[i]);
  serial[8] = '\0';
  return s;
}

std::uint8_t saturatedGauges(const Gauges& g) noexcept {
  std::uint8_t mask = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g[i] >= 32767 || g[i] <= -32767) mask = static_cast<std::uint8_t>(mask | (1u << i));
  }
  return mask;
}

Wrench computeWrench(const FtCalibration& cal, const Gauges& g, const GaugeBias& bias) noexcept {
  Wrench w{};
  for (std::size_t r = 0; r < 6; ++r) {
    double sum = 0.0;
    for (std::size_t c = 0; c < 6; ++c) sum += cal.matrix[r][c] * (g[c] - bias[c]);
    w[r] = r < 3 ? sum / cal.countsPerForce * cal.forceToNewton
                 : sum / cal.countsPerTorque * cal.torqueToNewtonMetre;
  }
  return w;
}

NetCanOemReader::NetCanOemReader(std::uint8_t baseId, const FtCalibration& calibration,
                                 std::uint64_t timeoutNs) noexcept
    : baseId_(baseId), cal_(calibration), timeoutNs_(timeoutNs) {}

CanFrame NetCanOemReader::start(std::uint64_t nowNs) noexcept {
  startNs_ = nowNs;
  status_ = Status::Waiting;
  haveFirst_ = false;
  haveSecond_ = false;
  return readSgRequest(baseId_);
}

NetCanOemReader::Status NetCanOemReader::onFrame(const CanFrame& f) noexcept {
  if (status_ != Status::Waiting) return status_;
  // Our own request (0 bytes, opcode 0) may be looped back by the channel: not a reply.
  if (!f.extended && f.id == netCanOemId(baseId_, Opcode::ReadSg) && f.length == 0 && !f.remote &&
      !f.error) {
    return status_;
  }
  FrameStatus s = decodeSgFirst(f, baseId_, pendingStatus_, pending_);
  if (s == FrameStatus::Ok) {
    haveFirst_ = true;
  } else if (s == FrameStatus::WrongId) {
    s = decodeSgSecond(f, baseId_, pending_);
    if (s == FrameStatus::Ok) haveSecond_ = true;
  }
  if (s != FrameStatus::Ok && s != FrameStatus::WrongId) {
    status_ = Status::ProtocolError;
    return status_;
  }
  if (haveFirst_ && haveSecond_) complete();
  return status_;
}

void NetCanOemReader::complete() noexcept {
  gauges_ = pending_;
  statusWord_ = pendingStatus_;
  haveReading_ = true;
  saturated_ = saturatedGauges(gauges_);
  wrench_ = computeWrench(cal_, gauges_, bias_);
  status_ = statusWord_ != 0  ? Status::StatusError
            : saturated_ != 0 ? Status::Saturated
                              : Status::Ok;
}

NetCanOemReader::Status NetCanOemReader::poll(std::uint64_t nowNs) noexcept {
  if (status_ == Status::Waiting && nowNs >= startNs_ && nowNs - startNs_ > timeoutNs_) {
    status_ = Status::Timeout;
  }
  return status_;
}

bool NetCanOemReader::tare() noexcept {
  if (!haveReading_) return false;
  for (std::size_t i = 0; i < 6; ++i) bias_[i] = gauges_[i];
  wrench_ = computeWrench(cal_, gauges_, bias_);
  return true;
}

const char* toString(NetCanOemReader::Status status) noexcept {
  switch (status) {
    case NetCanOemReader::Status::Idle:
      return "idle";
    case NetCanOemReader::Status::Waiting:
      return "waiting";
    case NetCanOemReader::Status::Ok:
      return "ok";
    case NetCanOemReader::Status::Saturated:
      return "saturated";
    case NetCanOemReader::Status::StatusError:
      return "status error";
    case NetCanOemReader::Status::Timeout:
      return "timeout";
    case NetCanOemReader::Status::ProtocolError:
      return "protocol error";
  }
  return "?";
}

namespace {
constexpr const char* kRowNames[6] = {"read matrix row Fx", "read matrix row Fy",
                                      "read matrix row Fz", "read matrix row Tx",
                                      "read matrix row Ty", "read matrix row Tz"};
}

CanFrame CalibrationReader::request() const noexcept {
  switch (step_) {
    case 0:
      return simpleRequest(baseId_, Opcode::ReadSerial);
    case 1:
      return simpleRequest(baseId_, Opcode::ReadCountsPerUnit);
    case 2:
      return simpleRequest(baseId_, Opcode::ReadUnitCodes);
    default:
      return readMatrixRequest(baseId_, static_cast<std::uint8_t>(step_ - 3));
  }
}

const char* CalibrationReader::stepName() const noexcept {
  switch (step_) {
    case 0:
      return "read serial number";
    case 1:
      return "read counts per unit";
    case 2:
      return "read unit codes";
    default:
      return step_ < kSteps ? kRowNames[step_ - 3] : "done";
  }
}

FrameStatus CalibrationReader::onFrame(const CanFrame& f) noexcept {
  if (done()) return FrameStatus::WrongId;
  // Our own request looped back (same identifier, the request's length) is not a reply.
  const CanFrame req = request();
  if (!f.extended && f.id == req.id && f.length == req.length) return FrameStatus::WrongId;
  FrameStatus s = FrameStatus::WrongId;
  switch (step_) {
    case 0:
      s = decodeSerial(f, baseId_, serial_);
      break;
    case 1: {
      std::int32_t cpf = 0;
      std::int32_t cpt = 0;
      s = decodeCountsPerUnit(f, baseId_, cpf, cpt);
      if (s == FrameStatus::Ok) {
        cal_.countsPerForce = cpf;
        cal_.countsPerTorque = cpt;
      }
      break;
    }
    case 2: {
      std::uint8_t fu = 0;
      std::uint8_t tu = 0;
      s = decodeUnitCodes(f, baseId_, fu, tu);
      if (s == FrameStatus::Ok) {
        cal_.forceToNewton = forceUnitToNewton(fu);
        cal_.torqueToNewtonMetre = torqueUnitToNewtonMetre(tu);
      }
      break;
    }
    default: {
      int part = 0;
      s = decodeMatrixPart(f, baseId_, part, row_);
      if (s != FrameStatus::Ok) return s;
      partsSeen_ = static_cast<std::uint8_t>(partsSeen_ | (1u << part));
      if (partsSeen_ != 0x7) return s;
      cal_.matrix[static_cast<std::size_t>(step_ - 3)] = row_;
      partsSeen_ = 0;
      break;
    }
  }
  if (s == FrameStatus::Ok) ++step_;
  return s;
}

}  // namespace mimetic::hal::ft
