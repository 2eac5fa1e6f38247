// One emulated ATI NETCANOEM F/T sensor.
#include "mimetic/plant/ft_sensor_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mimetic/plant/netcanoem_replies.hpp"

namespace mimetic::plant {

using hal::can::CanFrame;
using hal::ft::Opcode;

namespace {

using Matrix = std::array<std::array<double, 6>, 6>;

// Gauss-Jordan with partial pivoting; false when a pivot vanishes (relative to the largest
// entry), i.e. the matrix is numerically singular.
bool invert(Matrix a, Matrix& inverse) noexcept {
  double largest = 0.0;
  for (const auto& row : a) {
    for (double v : row) largest = std::max(largest, std::abs(v));
  }
  Matrix b{};
  for (std::size_t i = 0; i < 6; ++i) b[i][i] = 1.0;
  for (std::size_t c = 0; c < 6; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < 6; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    }
    if (!(std::abs(a[pivot][c]) > 1e-9 * largest)) return false;
    std::swap(a[c], a[pivot]);
    std::swap(b[c], b[pivot]);
    const double d = a[c][c];
    for (std::size_t k = 0; k < 6; ++k) {
      a[c][k] /= d;
      b[c][k] /= d;
    }
    for (std::size_t r = 0; r < 6; ++r) {
      if (r == c) continue;
      const double f = a[r][c];
      for (std::size_t k = 0; k < 6; ++k) {
        a[r][k] -= f * a[c][k];
        b[r][k] -= f * b[c][k];
      }
    }
  }
  inverse = b;
  return true;
}

}  // namespace

std::array<std::array<float, 6>, 6> defaultCalibrationMatrix(std::uint8_t baseId,
                                                             std::int32_t countsPerForce,
                                                             std::int32_t countsPerTorque) {
  // One gauge count is 5 mN of force or 0.25 mNm of torque on the diagonal; the off-diagonal
  // pattern (|entry| <= 0.1 of the diagonal, row sums <= 0.5) keeps the matrix diagonally
  // dominant, hence invertible and well conditioned, while mixing every gauge into every axis.
  std::array<std::array<float, 6>, 6> m{};
  for (std::size_t r = 0; r < 6; ++r) {
    const double scale = r < 3 ? countsPerForce / 200.0 : countsPerTorque / 4000.0;
    for (std::size_t c = 0; c < 6; ++c) {
      const double pattern = r == c ? 1.0
                                    : 0.1 * std::sin(1.3 + 0.7 * static_cast<double>(r) +
                                                     1.9 * static_cast<double>(c) + 0.37 * baseId);
      m[r][c] = static_cast<float>(scale * pattern);
    }
  }
  return m;
}

FtSensorEmulator::FtSensorEmulator(const FtSensorParams& params) : params_(params) {
  if (params.baseId > hal::ft::kMaxBaseId) {
    throw std::invalid_argument("F/T sensor emulator: base id " + std::to_string(params.baseId) +
                                " outside 0..127");
  }
  if (params.countsPerForce <= 0 || params.countsPerTorque <= 0) {
    throw std::invalid_argument("F/T sensor emulator: counts per unit must be positive");
  }
  bool allZero = true;
  for (const auto& row : params.matrix) {
    for (float v : row) allZero = allZero && v == 0.0F;
  }
  if (allZero) {
    params_.matrix =
        defaultCalibrationMatrix(params.baseId, params.countsPerForce, params.countsPerTorque);
  }
  Matrix c{};
  for (std::size_t r = 0; r < 6; ++r) {
    for (std::size_t k = 0; k < 6; ++k) c[r][k] = params_.matrix[r][k];
  }
  if (!invert(c, inverse_)) {
    throw std::invalid_argument("F/T sensor emulator: the calibration matrix is singular");
  }
  if (!params.zeroBias && params.bias == Gauges{}) {
    params_.bias = {300, -540, 780, -1020, 1260, -1500};
  }
  if (params.serialFromBaseId) {
    params_.serial[5] = static_cast<char>('0' + params.baseId / 100);
    params_.serial[6] = static_cast<char>('0' + params.baseId / 10 % 10);
    params_.serial[7] = static_cast<char>('0' + params.baseId % 10);
  }
  setWrench(Wrench{});
}

void FtSensorEmulator::setWrench(const Wrench& wrench) noexcept {
  for (std::size_t i = 0; i < 6; ++i) {
    if (std::isfinite(wrench[i])) wrench_[i] = wrench[i];
  }
  // gauges = bias + C^-1 (cpf F, cpt T): the inverse of computeWrench in hal/ft/netcanoem.
  std::array<double, 6> counts{};
  for (std::size_t i = 0; i < 6; ++i) {
    counts[i] = wrench_[i] * (i < 3 ? params_.countsPerForce : params_.countsPerTorque);
  }
  for (std::size_t r = 0; r < 6; ++r) {
    double g = params_.bias[r];
    for (std::size_t k = 0; k < 6; ++k) g += inverse_[r][k] * counts[k];
    rawGauges_[r] = g;
  }
}

Gauges FtSensorEmulator::gauges() const noexcept {
  Gauges g{};
  for (std::size_t i = 0; i < 6; ++i) {
    const double v = std::clamp(std::round(rawGauges_[i]), -32768.0, 32767.0);
    g[i] = static_cast<std::int16_t>(v);
    if (forcedSaturation_) g[i] = rawGauges_[i] >= 0.0 ? std::int16_t{32767} : std::int16_t{-32768};
  }
  return g;
}

bool FtSensorEmulator::saturated() const noexcept {
  return hal::ft::saturatedGauges(gauges()) != 0;
}

hal::ft::FtCalibration FtSensorEmulator::calibration() const noexcept {
  hal::ft::FtCalibration cal;
  for (std::size_t r = 0; r < 6; ++r) {
    for (std::size_t k = 0; k < 6; ++k) cal.matrix[r][k] = params_.matrix[r][k];
  }
  cal.countsPerForce = params_.countsPerForce;
  cal.countsPerTorque = params_.countsPerTorque;
  cal.forceToNewton = 1.0;        // unit code 2: N
  cal.torqueToNewtonMetre = 1.0;  // unit code 3: Nm
  return cal;
}

void FtSensorEmulator::replyMatrixRow(std::uint8_t axis, FrameSink& out) const noexcept {
  for (int part = 0; part < 3; ++part) {
    out.emit(hal::ft::encodeMatrixPart(params_.baseId, part, params_.matrix[axis]));
  }
}

void FtSensorEmulator::onFrame(const CanFrame& frame, FrameSink& out) noexcept {
  if (frame.extended || frame.fd || frame.remote || frame.error) return;
  if ((frame.id >> 4) != params_.baseId) return;
  const std::uint8_t base = params_.baseId;
  switch (static_cast<Opcode>(frame.id & 0xF)) {
    case Opcode::ReadSg:
      if (frame.length == 0) {
        ++reads_;
        const Gauges g = gauges();
        out.emit(hal::ft::encodeSgFirst(base, statusWord_, g));
        out.emit(hal::ft::encodeSgSecond(base, g));
      }
      break;
    case Opcode::ReadMatrix:
      if (frame.length == 1 && frame.data[0] < 6) replyMatrixRow(frame.data[0], out);
      break;
    case Opcode::ReadSerial:
      if (frame.length == 0) out.emit(encodeSerial(base, params_.serial));
      break;
    case Opcode::SetActiveCalibration:
      if (frame.length == 1) {
        activeCalibration_ = frame.data[0];
        out.emit(encodeActiveCalibration(base, activeCalibration_));
      }
      break;
    case Opcode::ReadCountsPerUnit:
      if (frame.length == 0) {
        out.emit(
            hal::ft::encodeCountsPerUnit(base, params_.countsPerForce, params_.countsPerTorque));
      }
      break;
    case Opcode::ReadUnitCodes:
      if (frame.length == 0) out.emit(hal::ft::encodeUnitCodes(base, 2, 3));  // N, Nm
      break;
    case Opcode::ReadDiagnostic:
      if (frame.length == 1) out.emit(encodeDiagnostic(base, 2048));  // mid-scale ADC
      break;
    case Opcode::ReadFirmware:
      if (frame.length == 0) {
        out.emit(encodeFirmware(base, params_.firmwareMajor, params_.firmwareMinor,
                                params_.firmwareBuild));
      }
      break;
    default:
      break;  // RESET, SET_BASE_ID, SET_BAUD and reply identifiers: ignored
  }
}

}  // namespace mimetic::plant
