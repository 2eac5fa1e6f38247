// One emulated CiA 402 drive: NMT, heartbeat, SDO server, PDOs, SYNC, EMCY.
#include "mimetic/plant/drive_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "mimetic/hal/canopen/drive_config.hpp"
#include "mimetic/hal/canopen/emcy.hpp"
#include "mimetic/hal/canopen/sdo.hpp"

namespace mimetic::plant {

using hal::canopen::classifyCobId;
using hal::canopen::CobKind;
using hal::canopen::getLe;
using hal::canopen::heartbeatFrame;
using hal::canopen::NmtCommand;
using hal::canopen::putLe;
using hal::canopen::SdoAbort;

namespace {

constexpr std::uint32_t kPdoInvalid = 0x80000000u;   // COB-ID bit 31
constexpr std::uint32_t kPdoExtended = 0x20000000u;  // COB-ID bit 29: 29-bit identifier
constexpr std::uint16_t kRpdoComm = 0x1400;
constexpr std::uint16_t kRpdoMap = 0x1600;
constexpr std::uint16_t kTpdoComm = 0x1800;
constexpr std::uint16_t kTpdoMap = 0x1A00;
constexpr std::uint8_t kMaxMapEntries = 8;
constexpr std::uint64_t kNsPerMs = 1'000'000;

constexpr std::uint32_t abort(SdoAbort a) noexcept {
  return static_cast<std::uint32_t>(a);
}

constexpr std::uint16_t idx(std::uint16_t base, unsigned i) noexcept {
  return static_cast<std::uint16_t>(base + i);
}

// Error register 0x1001 bit of an EMCY code's class (bit 0, generic, is always set with it).
std::uint8_t registerBitsFor(std::uint16_t code) noexcept {
  switch (code >> 12) {
    case 0x2:
      return 0x02;  // current
    case 0x3:
      return 0x04;  // voltage
    case 0x4:
      return 0x08;  // temperature
    case 0x8:
      return 0x10;  // communication
    default:
      return (code & 0xFF00) == 0xFF00 ? 0x80 : 0x00;  // manufacturer specific
  }
}

std::int32_t saturatingRound(double v) noexcept {
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  if (!(v == v)) return 0;
  return static_cast<std::int32_t>(std::clamp(std::round(v), kMin, kMax));
}

void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("drive emulator: ") + what + " must be positive, got " +
                                std::to_string(v));
  }
}

}  // namespace

DriveEmulator::DriveEmulator(const DriveParams& params) : params_(params) {
  const std::uint8_t n = params.node;
  if (!hal::canopen::isValidNodeId(n)) {
    throw std::invalid_argument("drive emulator: node id " + std::to_string(n) + " outside 1..127");
  }
  requirePositive(params.scale.countsPerRev, "counts per revolution");
  requirePositive(params.scale.gearRatio, "gear ratio");
  if (params.scale.direction != 1 && params.scale.direction != -1) {
    throw std::invalid_argument("drive emulator: direction must be 1 or -1");
  }
  requirePositive(params.dynamics.naturalFrequencyRadPerS, "natural frequency");
  requirePositive(params.dynamics.dampingRatio, "damping ratio");
  requirePositive(params.dynamics.maxVelocityRadPerS, "velocity limit");
  if (!(params.dynamics.inertiaKgM2 >= 0.0) || !(params.dynamics.viscousNmsPerRad >= 0.0)) {
    throw std::invalid_argument("drive emulator: inertia and viscous friction must be >= 0");
  }
  std::int32_t counts = 0;
  if (hal::canopen::radiansToCounts(params.initialJointRad, params.scale, counts) !=
      hal::canopen::UnitStatus::Ok) {
    throw std::invalid_argument("drive emulator: initial angle " +
                                std::to_string(params.initialJointRad) +
                                " rad does not fit the int32 position");
  }
  const double cpr = params.scale.countsPerRadian();
  loop_.position = counts;
  loopParams_ = {params.dynamics.naturalFrequencyRadPerS, params.dynamics.dampingRatio,
                 params.dynamics.maxVelocityRadPerS * cpr};
  targetWindowCounts_ = std::max(1.0, 1e-3 * cpr);

  using A = OdAccess;
  using M = OdMappable;
  od_.add(0x1000, 0, 4, A::Const, kDeviceType);
  od_.add(0x1001, 0, 1, A::ReadOnly, 0);
  od_.add(0x1016, 0, 1, A::Const, 1);
  od_.add(0x1016, 1, 4, A::ReadWrite, 0);
  od_.add(0x1017, 0, 2, A::ReadWrite, params.factoryHeartbeatMs);
  od_.add(0x1018, 0, 1, A::Const, 4);
  od_.add(0x1018, 1, 4, A::Const, kVendorId);
  od_.add(0x1018, 2, 4, A::Const, kProductCode);
  od_.add(0x1018, 3, 4, A::Const, kRevision);
  od_.add(0x1018, 4, 4, A::Const, params.serialNumber != 0 ? params.serialNumber : n);
  // The pre-defined connection set of CiA 402: RPDO1 = controlword and TPDO1 = statusword,
  // valid, event-driven (255); the others disabled.
  for (unsigned i = 0; i < 4; ++i) {
    const std::uint32_t rx = hal::canopen::rpdoId(i + 1, n) | (i == 0 ? 0u : kPdoInvalid);
    const std::uint32_t tx = hal::canopen::tpdoId(i + 1, n) | (i == 0 ? 0u : kPdoInvalid);
    od_.add(idx(kRpdoComm, i), 0, 1, A::Const, 2);
    od_.add(idx(kRpdoComm, i), 1, 4, A::ReadWrite, rx);
    od_.add(idx(kRpdoComm, i), 2, 1, A::ReadWrite, 255);
    od_.add(idx(kTpdoComm, i), 0, 1, A::Const, 5);
    od_.add(idx(kTpdoComm, i), 1, 4, A::ReadWrite, tx);
    od_.add(idx(kTpdoComm, i), 2, 1, A::ReadWrite, 255);
    od_.add(idx(kTpdoComm, i), 3, 2, A::ReadWrite, 0);  // inhibit time [100 us]
    od_.add(idx(kTpdoComm, i), 5, 2, A::ReadWrite, 0);  // event timer [ms]
    od_.add(idx(kRpdoMap, i), 0, 1, A::ReadWrite, i == 0 ? 1 : 0);
    od_.add(idx(kTpdoMap, i), 0, 1, A::ReadWrite, i == 0 ? 1 : 0);
    for (std::uint8_t k = 1; k <= kMaxMapEntries; ++k) {
      const bool first = i == 0 && k == 1;
      od_.add(idx(kRpdoMap, i), k, 4, A::ReadWrite,
              first ? hal::canopen::pdoMappingEntry(0x6040, 0, 16) : 0);
      od_.add(idx(kTpdoMap, i), k, 4, A::ReadWrite,
              first ? hal::canopen::pdoMappingEntry(0x6041, 0, 16) : 0);
    }
  }
  od_.add(0x603F, 0, 2, A::ReadOnly, 0);  // error code
  od_.add(0x6040, 0, 2, A::ReadWrite, 0, M::Rpdo);
  od_.add(0x6041, 0, 2, A::ReadOnly, 0, M::Tpdo);
  od_.add(0x6060, 0, 1, A::ReadWrite, 0, M::Rpdo);
  od_.add(0x6061, 0, 1, A::ReadOnly, 0, M::Tpdo);
  od_.add(0x6064, 0, 4, A::ReadOnly, 0, M::Tpdo);
  od_.add(0x606C, 0, 4, A::ReadOnly, 0, M::Tpdo);
  od_.add(0x6076, 0, 4, A::ReadOnly,
          static_cast<std::uint32_t>(std::lround(params.scale.ratedTorqueNm * 1000.0)));
  od_.add(0x6077, 0, 2, A::ReadOnly, 0, M::Tpdo);
  od_.add(0x607A, 0, 4, A::ReadWrite, 0, M::Rpdo);
  od_.add(0x60C2, 0, 1, A::Const, 2);
  od_.add(0x60C2, 1, 1, A::ReadWrite, params.factoryPeriodValue);
  od_.add(0x60C2, 2, 1, A::ReadWrite, static_cast<std::uint8_t>(params.factoryPeriodIndex));
  od_.seal();
  device_.reset();
  updateProcessValues();
}

// ---------------------------------------------------------------------------------------------
// observation

std::int32_t DriveEmulator::positionCounts() const noexcept {
  return saturatingRound(loop_.position);
}

double DriveEmulator::positionRad() const noexcept {
  return hal::canopen::countsToRadians(positionCounts(), params_.scale);
}

std::int32_t DriveEmulator::targetCounts() const noexcept {
  return static_cast<std::int32_t>(od_.get(0x607A, 0));
}

std::uint16_t DriveEmulator::statusword() const noexcept {
  std::uint16_t sw = device_.statusword();
  if (device_.state() == Cia402State::OperationEnabled) {
    const bool csp = static_cast<std::int8_t>(od_.get(0x6061, 0)) == hal::canopen::kModeCsp;
    if (csp) sw |= statusbits::kFollowsTarget;
    if (loop_.limited) sw |= statusbits::kInternalLimit;
    if (std::abs(static_cast<double>(targetCounts()) - loop_.position) <= targetWindowCounts_) {
      sw |= statusbits::kTargetReached;
    }
  }
  return sw;
}

void DriveEmulator::updateProcessValues() noexcept {
  od_.set(0x6041, 0, statusword());
  od_.set(0x6064, 0, static_cast<std::uint32_t>(positionCounts()));
  od_.set(0x606C, 0, static_cast<std::uint32_t>(saturatingRound(loop_.velocity)));
  od_.set(0x6077, 0, static_cast<std::uint16_t>(torque_));
}

double DriveEmulator::periodSeconds() const noexcept {
  const double value = od_.get(0x60C2, 1);
  const auto exponent = static_cast<std::int8_t>(od_.get(0x60C2, 2));
  const double dt = value * std::pow(10.0, exponent);
  return dt > 0.0 ? dt : 0.002;  // both are validated on write; never 0 in practice
}

bool DriveEmulator::pdoValid(std::uint16_t communicationIndex) const noexcept {
  return (od_.get(communicationIndex, 1) & kPdoInvalid) == 0;
}

unsigned DriveEmulator::mappedBytes(std::uint16_t mappingIndex) const noexcept {
  const std::uint32_t count = od_.get(mappingIndex, 0);
  unsigned bits = 0;
  for (std::uint32_t k = 1; k <= count && k <= kMaxMapEntries; ++k) {
    bits += od_.get(mappingIndex, static_cast<std::uint8_t>(k)) & 0xFF;
  }
  return bits / 8;
}

// ---------------------------------------------------------------------------------------------
// time-based events

void DriveEmulator::boot(std::uint64_t nowNs, FrameSink& out) noexcept {
  bootPending_ = false;
  if (!heartbeatStopped_) out.emit(heartbeatFrame(params_.node, NmtState::BootUp));
  nmt_ = NmtState::PreOperational;
  heartbeatPeriodMs_ = static_cast<std::uint16_t>(od_.get(0x1017, 0));
  nextHeartbeatNs_ = nowNs + heartbeatPeriodMs_ * kNsPerMs;
  consumerArmed_ = false;
  consumerFired_ = false;
  for (PendingRpdo& r : rpdo_) r.pending = false;
  tpdoSyncCount_.fill(0);
  updateProcessValues();
}

void DriveEmulator::poll(std::uint64_t nowNs, FrameSink& out) noexcept {
  if (bootPending_) boot(nowNs, out);
  if (nmt_ == NmtState::BootUp) return;
  // Heartbeat producer: one every period, without bursts after a long gap between polls.
  if (heartbeatPeriodMs_ != 0 && nowNs >= nextHeartbeatNs_) {
    if (!heartbeatStopped_) out.emit(heartbeatFrame(params_.node, nmt_));
    const std::uint64_t period = heartbeatPeriodMs_ * kNsPerMs;
    nextHeartbeatNs_ += period;
    if (nextHeartbeatNs_ <= nowNs) nextHeartbeatNs_ = nowNs + period;
  }
  // Heartbeat consumer: the monitored node's heartbeat is overdue.
  const std::uint32_t consumer = od_.get(0x1016, 1);
  const std::uint64_t timeNs = (consumer & 0xFFFF) * kNsPerMs;
  if (((consumer >> 16) & 0xFF) != 0 && timeNs != 0 && consumerArmed_ && !consumerFired_ &&
      nowNs > lastMasterHeartbeatNs_ && nowNs - lastMasterHeartbeatNs_ > timeNs) {
    consumerFired_ = true;
    enterFault(kEmcyHeartbeat, registerBitsFor(kEmcyHeartbeat), out);
  }
}

// ---------------------------------------------------------------------------------------------
// faults and EMCY

void DriveEmulator::emcy(std::uint16_t code, std::uint8_t extraRegisterBits,
                         FrameSink& out) noexcept {
  lastEmcy_ = code;
  // CiA 301: EMCY is not sent in Stopped (nor before boot-up).
  if (nmt_ != NmtState::PreOperational && nmt_ != NmtState::Operational) return;
  hal::canopen::Emergency e;
  e.node = params_.node;
  e.errorCode = code;
  e.errorRegister = static_cast<std::uint8_t>(od_.get(0x1001, 0) | extraRegisterBits);
  out.emit(hal::canopen::encodeEmcy(e));
}

void DriveEmulator::enterFault(std::uint16_t code, std::uint8_t registerBits,
                               FrameSink& out) noexcept {
  od_.set(0x1001, 0, od_.get(0x1001, 0) | 0x01u | registerBits);
  od_.set(0x603F, 0, code);
  device_.fault();
  loop_.velocity = 0.0;
  loop_.acceleration = 0.0;
  loop_.limited = false;
  torque_ = 0;
  updateProcessValues();
  emcy(code, 0, out);
}

void DriveEmulator::injectFault(std::uint16_t errorCode, FrameSink& out) noexcept {
  enterFault(errorCode, registerBitsFor(errorCode), out);
}

bool DriveEmulator::injectSdoAbort(std::uint16_t index, std::uint8_t subIndex,
                                   std::uint32_t code) noexcept {
  for (SdoInjection& s : sdoInjections_) {
    if (!s.active) {
      s = {odKey(index, subIndex), code, true};
      return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// received frames

void DriveEmulator::onFrame(const CanFrame& frame, std::uint64_t nowNs, FrameSink& out) noexcept {
  if (!hal::canopen::isClassicData(frame) || nmt_ == NmtState::BootUp) return;
  const hal::canopen::CobId cob = classifyCobId(frame.id);
  switch (cob.kind) {
    case CobKind::Nmt:
      onNmt(frame, nowNs, out);
      return;
    case CobKind::Sync:
      if (frame.length <= 1) onSync(out);  // with or without the SYNC counter byte
      return;
    case CobKind::Heartbeat:
      if (frame.length == 1 && cob.node == ((od_.get(0x1016, 1) >> 16) & 0xFF)) {
        lastMasterHeartbeatNs_ = nowNs;
        consumerArmed_ = true;
        consumerFired_ = false;
      }
      return;
    case CobKind::SdoRx:
      if (cob.node == params_.node && frame.length == 8 &&
          (nmt_ == NmtState::PreOperational || nmt_ == NmtState::Operational)) {
        onSdo(frame, nowNs, out);
      }
      return;
    default:
      break;
  }
  if (nmt_ != NmtState::Operational) return;
  for (unsigned i = 0; i < 4; ++i) {
    const std::uint32_t cobId = od_.get(idx(kRpdoComm, i), 1);
    if ((cobId & kPdoInvalid) == 0 && (cobId & 0x7FF) == frame.id) {
      onRpdo(i, frame, out);
      return;
    }
  }
}

void DriveEmulator::onNmt(const CanFrame& frame, std::uint64_t nowNs, FrameSink& out) noexcept {
  if (frame.length != 2 || (frame.data[1] != 0 && frame.data[1] != params_.node)) return;
  switch (static_cast<NmtCommand>(frame.data[0])) {
    case NmtCommand::Start:
      nmt_ = NmtState::Operational;
      break;
    case NmtCommand::Stop:
      nmt_ = NmtState::Stopped;
      break;
    case NmtCommand::EnterPreOperational:
      nmt_ = NmtState::PreOperational;
      break;
    case NmtCommand::ResetNode:
      od_.reset(0x1000, 0xFFFF);
      device_.reset();
      loop_.velocity = 0.0;
      loop_.acceleration = 0.0;
      loop_.limited = false;
      torque_ = 0;
      boot(nowNs, out);
      break;
    case NmtCommand::ResetCommunication: {
      // The error register belongs to the application's fault state, which a communication
      // reset leaves alone.
      const std::uint32_t errorRegister = od_.get(0x1001, 0);
      od_.reset(0x1000, 0x1FFF);
      od_.set(0x1001, 0, errorRegister);
      boot(nowNs, out);
      break;
    }
    default:
      break;  // unknown command specifier: ignored, as CiA 301 devices do
  }
}

void DriveEmulator::onRpdo(unsigned pdo, const CanFrame& frame, FrameSink& out) noexcept {
  if (frame.length < mappedBytes(idx(kRpdoMap, pdo))) {
    emcy(kEmcyPdoLength, 0x10, out);  // CiA 301: PDO not processed due to length error
    return;
  }
  // Longer frames are used up to the mapped length (CiA 301 allows this or EMCY 0x8220).
  const std::uint32_t type = od_.get(idx(kRpdoComm, pdo), 2);
  if (type <= 240) {
    rpdo_[pdo].data = frame.data;
    rpdo_[pdo].pending = true;  // synchronous: acted on at the next SYNC
  } else {
    applyRpdo(pdo, frame.data, out);
    applyControlword(out);
  }
}

void DriveEmulator::applyRpdo(unsigned pdo, const hal::canopen::FrameData& data,
                              FrameSink& /*out*/) noexcept {
  const std::uint16_t map = idx(kRpdoMap, pdo);
  const std::uint32_t count = od_.get(map, 0);
  std::size_t offset = 0;
  for (std::uint32_t k = 1; k <= count && k <= kMaxMapEntries; ++k) {
    const std::uint32_t entry = od_.get(map, static_cast<std::uint8_t>(k));
    const std::size_t bytes = (entry & 0xFF) / 8;
    od_.set(static_cast<std::uint16_t>(entry >> 16), static_cast<std::uint8_t>(entry >> 8),
            getLe(data, offset, bytes));
    offset += bytes;
  }
}

void DriveEmulator::applyControlword(FrameSink& out) noexcept {
  const Cia402State before = device_.state();
  const Cia402Device::Event event = device_.apply(static_cast<std::uint16_t>(od_.get(0x6040, 0)));
  if (event == Cia402Device::Event::FaultReset) {
    od_.set(0x1001, 0, 0);
    od_.set(0x603F, 0, 0);
    emcy(0x0000, 0, out);  // "error reset or no error"
  }
  if (device_.state() != before) {
    // Every transition starts from rest: the servo holds where the joint is.
    loop_.velocity = 0.0;
    loop_.acceleration = 0.0;
    loop_.limited = false;
    torque_ = 0;
  }
  updateProcessValues();
}

void DriveEmulator::onSync(FrameSink& out) noexcept {
  if (nmt_ != NmtState::Operational) return;
  ++syncs_;
  for (unsigned i = 0; i < 4; ++i) {
    if (rpdo_[i].pending) {
      rpdo_[i].pending = false;
      applyRpdo(i, rpdo_[i].data, out);
    }
  }
  applyControlword(out);
  const bool csp = static_cast<std::int8_t>(od_.get(0x6061, 0)) == hal::canopen::kModeCsp;
  if (device_.state() == Cia402State::OperationEnabled && csp) {
    stepPositionLoop(loopParams_, loop_, static_cast<double>(targetCounts()), periodSeconds());
    // Torque model on the joint side, tau = J qdd + b qd, reported in per mille of the motor's
    // rated torque: tau = direction * gear * rated * per_mille / 1000 (joint_units.hpp).
    const hal::canopen::JointScale& s = params_.scale;
    const double cpr = s.countsPerRadian();
    const double qd = s.direction * loop_.velocity / cpr;
    const double qdd = s.direction * loop_.acceleration / cpr;
    const double tau = params_.dynamics.inertiaKgM2 * qdd + params_.dynamics.viscousNmsPerRad * qd;
    const double perMille =
        s.ratedTorqueNm > 0.0 ? tau * 1000.0 / (s.direction * s.gearRatio * s.ratedTorqueNm) : 0.0;
    torque_ = static_cast<std::int16_t>(std::clamp(std::round(perMille), -32767.0, 32767.0));
  } else {
    loop_.velocity = 0.0;  // outside Operation enabled (or in another mode) the joint holds
    loop_.acceleration = 0.0;
    loop_.limited = false;
    torque_ = 0;
  }
  updateProcessValues();
  for (unsigned i = 0; i < 4; ++i) {
    const std::uint16_t comm = idx(kTpdoComm, i);
    if (!pdoValid(comm)) continue;
    const std::uint32_t type = od_.get(comm, 2);
    if (type > 240) continue;  // event-driven: not emulated
    const std::uint32_t every = std::max<std::uint32_t>(type, 1);
    if (++tpdoSyncCount_[i] >= every) {
      tpdoSyncCount_[i] = 0;
      sendTpdo(i, out);
    }
  }
}

void DriveEmulator::sendTpdo(unsigned pdo, FrameSink& out) noexcept {
  const std::uint16_t map = idx(kTpdoMap, pdo);
  CanFrame f;
  f.id = od_.get(idx(kTpdoComm, pdo), 1) & 0x7FF;
  const std::uint32_t count = od_.get(map, 0);
  std::size_t offset = 0;
  for (std::uint32_t k = 1; k <= count && k <= kMaxMapEntries; ++k) {
    const std::uint32_t entry = od_.get(map, static_cast<std::uint8_t>(k));
    const std::size_t bytes = (entry & 0xFF) / 8;
    putLe(f.data, offset, bytes,
          od_.get(static_cast<std::uint16_t>(entry >> 16), static_cast<std::uint8_t>(entry >> 8)));
    offset += bytes;
  }
  f.length = static_cast<std::uint8_t>(offset);
  out.emit(f);
}

// ---------------------------------------------------------------------------------------------
// SDO server

void DriveEmulator::onSdo(const CanFrame& frame, std::uint64_t nowNs, FrameSink& out) noexcept {
  const std::uint8_t cmd = frame.data[0];
  const auto index = static_cast<std::uint16_t>(getLe(frame.data, 1, 2));
  const std::uint8_t sub = frame.data[3];
  const std::uint32_t txId = hal::canopen::sdoTxId(params_.node);
  const unsigned ccs = cmd >> 5;
  if (ccs == 4) return;  // the client aborted: nothing to answer
  auto sendAbort = [&](std::uint32_t code) {
    ++sdoAborts_;
    out.emit(hal::canopen::sdoAbortFrame(txId, index, sub, code));
  };
  if (ccs != 1 && ccs != 2) {
    sendAbort(abort(SdoAbort::UnknownCommand));
    return;
  }
  for (SdoInjection& s : sdoInjections_) {
    if (s.active && s.key == odKey(index, sub)) {
      s.active = false;
      sendAbort(s.code);
      return;
    }
  }
  if (ccs == 2) {  // upload (read)
    const std::uint32_t problem = od_.checkRead(index, sub);
    if (problem != 0) {
      sendAbort(problem);
      return;
    }
    const OdEntry* e = od_.find(index, sub);
    out.emit(hal::canopen::sdoUploadResponse(params_.node, index, sub, e->value, e->size));
    return;
  }
  // download (write): expedited only
  if ((cmd & 0x02) == 0) {
    sendAbort(abort(SdoAbort::UnsupportedAccess));  // segmented transfers are not emulated
    return;
  }
  const auto size = static_cast<std::uint8_t>((cmd & 0x01) != 0 ? 4 - ((cmd >> 2) & 0x03) : 0);
  const std::uint32_t problem = sdoWrite(index, sub, getLe(frame.data, 4, 4), size, nowNs, out);
  if (problem != 0) {
    sendAbort(problem);
    return;
  }
  out.emit(hal::canopen::sdoDownloadResponse(params_.node, index, sub));
}

std::uint32_t DriveEmulator::sdoWrite(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                      std::uint8_t size, std::uint64_t nowNs,
                                      FrameSink& out) noexcept {
  std::uint32_t problem = od_.checkWrite(index, sub, size);
  if (problem != 0) return problem;
  const OdEntry* e = od_.find(index, sub);
  const std::uint32_t masked = e->size >= 4 ? value : value & ((1u << (8u * e->size)) - 1u);
  problem = validateWrite(index, sub, masked);
  if (problem != 0) return problem;
  od_.set(index, sub, masked);
  afterWrite(index, sub, nowNs, out);
  return 0;
}

std::uint32_t DriveEmulator::validateWrite(std::uint16_t index, std::uint8_t sub,
                                           std::uint32_t value) const noexcept {
  const bool rpdoComm = index >= kRpdoComm && index < kRpdoComm + 4;
  const bool tpdoComm = index >= kTpdoComm && index < kTpdoComm + 4;
  const bool rpdoMap = index >= kRpdoMap && index < kRpdoMap + 4;
  const bool tpdoMap = index >= kTpdoMap && index < kTpdoMap + 4;
  if ((rpdoComm || tpdoComm) && sub == 1) {
    const std::uint32_t current = od_.get(index, 1);
    const bool nowValid = (value & kPdoInvalid) == 0;
    if ((value & kPdoExtended) != 0) return abort(SdoAbort::ValueRange);
    if (nowValid && (value & 0x7FF) == 0) return abort(SdoAbort::ValueRange);
    // CiA 301: the identifier of a valid PDO cannot change; disable it first.
    if (nowValid && (current & kPdoInvalid) == 0 && (value & 0x7FF) != (current & 0x7FF)) {
      return abort(SdoAbort::ValueRange);
    }
    return 0;
  }
  if ((rpdoComm || tpdoComm) && sub == 2) {
    return value >= 241 && value <= 253 ? abort(SdoAbort::ValueRange) : 0;  // reserved
  }
  if (rpdoMap || tpdoMap) {
    // CiA 301 7.4.8: the mapping of a valid PDO is read-only, and the entries only change while
    // sub-index 0 is 0 (the same abort codes as CANopenNode's PDO module).
    if (pdoValid(static_cast<std::uint16_t>(index - 0x200))) {
      return abort(SdoAbort::UnsupportedAccess);
    }
    const OdMappable direction = rpdoMap ? OdMappable::Rpdo : OdMappable::Tpdo;
    auto mappable = [&](std::uint32_t entry) {
      const OdEntry* target =
          od_.find(static_cast<std::uint16_t>(entry >> 16), static_cast<std::uint8_t>(entry >> 8));
      return target != nullptr && target->mappable == direction &&
             (entry & 0xFF) == 8u * target->size;
    };
    if (sub == 0) {
      if (value > kMaxMapEntries) return abort(SdoAbort::PdoLengthExceeded);
      unsigned bits = 0;
      for (std::uint32_t k = 1; k <= value; ++k) {
        const std::uint32_t entry = od_.get(index, static_cast<std::uint8_t>(k));
        if (!mappable(entry)) return abort(SdoAbort::CannotMap);
        bits += entry & 0xFF;
      }
      return bits > 64 ? abort(SdoAbort::PdoLengthExceeded) : 0;
    }
    if (od_.get(index, 0) != 0) return abort(SdoAbort::UnsupportedAccess);
    return value == 0 || mappable(value) ? 0 : abort(SdoAbort::CannotMap);
  }
  switch (index) {
    case 0x1016:  // node id in bits 16..23 (1..127 or 0 = unused), bits 24..31 reserved
      return (value >> 24) != 0 || ((value >> 16) & 0xFF) > 127 ? abort(SdoAbort::ValueRange) : 0;
    case 0x6060:  // this drive implements cyclic synchronous position only
      return static_cast<std::int8_t>(value) == hal::canopen::kModeCsp
                 ? 0
                 : abort(SdoAbort::ValueRange);
    case 0x60C2: {
      if (sub == 1) return value == 0 ? abort(SdoAbort::ValueRange) : 0;
      const auto exponent = static_cast<std::int8_t>(value);
      return exponent < -6 || exponent > 0 ? abort(SdoAbort::ValueRange) : 0;
    }
    default:
      return 0;
  }
}

void DriveEmulator::afterWrite(std::uint16_t index, std::uint8_t sub, std::uint64_t nowNs,
                               FrameSink& out) noexcept {
  switch (index) {
    case 0x1016:
      consumerArmed_ = false;  // monitoring restarts with the next heartbeat of that node
      consumerFired_ = false;
      break;
    case 0x1017:
      heartbeatPeriodMs_ = static_cast<std::uint16_t>(od_.get(0x1017, 0));
      nextHeartbeatNs_ = nowNs + heartbeatPeriodMs_ * kNsPerMs;
      break;
    case 0x6040:
      applyControlword(out);
      break;
    case 0x6060:
      od_.set(0x6061, 0, od_.get(0x6060, 0));
      updateProcessValues();
      break;
    default:
      if (index >= kTpdoComm && index < kTpdoComm + 4 && sub <= 2) {
        tpdoSyncCount_[index - kTpdoComm] = 0;
      }
      break;
  }
}

}  // namespace mimetic::plant
