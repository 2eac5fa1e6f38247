#include "mimetic/hal/canopen/csp_bus.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mimetic/hal/canopen/emcy.hpp"
#include "mimetic/hal/canopen/pdo.hpp"

namespace mimetic::hal::canopen {

const char* driveFaultName(std::uint16_t bit) noexcept {
  switch (bit) {
    case drive_fault::kEmergency:
      return "EMCY";
    case drive_fault::kHeartbeatLost:
      return "heartbeat lost";
    case drive_fault::kNmtState:
      return "left NMT Operational";
    case drive_fault::kDriveFault:
      return "CiA 402 Fault";
    case drive_fault::kTransitionTimeout:
      return "CiA 402 transition timeout";
    case drive_fault::kFeedbackStale:
      return "feedback stale";
    case drive_fault::kBadFrame:
      return "malformed PDO";
    case drive_fault::kBadCommand:
      return "invalid target";
    default:
      return "unknown fault bit";
  }
}

CspBus::CspBus(can::CanChannel& channel, std::vector<CspDriveSpec> drives,
               const CspBusParams& params)
    : channel_(channel), params_(params) {
  driveOfNode_.fill(-1);
  drives_.reserve(drives.size());
  for (const CspDriveSpec& spec : drives) {
    if (!isValidNodeId(spec.node)) {
      throw std::invalid_argument("bus " + std::string(channel.name()) + ": node id " +
                                  std::to_string(spec.node) + " outside 1..127");
    }
    if (driveOfNode_[spec.node] >= 0) {
      throw std::invalid_argument("bus " + std::string(channel.name()) + ": node id " +
                                  std::to_string(spec.node) + " given twice");
    }
    driveOfNode_[spec.node] = static_cast<std::int16_t>(drives_.size());
    Drive d{spec, Cia402Drive(params.transitionTimeoutNs), {}, {}, {}};
    drives_.push_back(d);
  }
  tx_.resize(drives_.size() + 2);  // the RPDOs, SYNC and the master's heartbeat
}

void CspBus::enable(std::uint64_t nowNs) noexcept {
  for (Drive& d : drives_) {
    // A drive with a latched fault stays down until clearFaults(): no automatic fault reset.
    if (d.faults.bits == 0) d.control.setTarget(Cia402Target::OperationEnabled, nowNs);
  }
}

void CspBus::disable(std::uint64_t nowNs) noexcept {
  for (Drive& d : drives_) {
    d.control.setTarget(Cia402Target::SwitchOnDisabled, nowNs);
  }
}

void CspBus::clearFaults() noexcept {
  for (Drive& d : drives_) {
    d.faults.bits = 0;
    d.faults.firstFaultNs = 0;
    d.feedback.staleCycles = 0;
  }
}

void CspBus::armHeartbeatConsumer(std::uint64_t nowNs) noexcept {
  for (Drive& d : drives_) {
    d.heartbeatSeen = true;
    d.faults.lastHeartbeatNs = nowNs;
  }
}

void CspBus::latch(Drive& d, std::uint16_t bit, std::uint64_t nowNs) noexcept {
  if (d.faults.bits == 0) d.faults.firstFaultNs = nowNs;
  d.faults.bits = static_cast<std::uint16_t>(d.faults.bits | bit);
  // Any fault takes the drive down (Switch on disabled: no torque, brakes per drive setup);
  // the supervisor decides about a controlled stop of the others.
  if (bit != drive_fault::kFeedbackStale && bit != drive_fault::kBadCommand) {
    d.control.setTarget(Cia402Target::SwitchOnDisabled, nowNs);
  }
}

bool CspBus::onFrame(const can::CanFrame& frame, std::uint64_t nowNs) noexcept {
  const CobId cob = classifyCobId(frame.extended ? 0xFFFFFFFFu : frame.id);
  if (!frame.error &&
      (cob.kind == CobKind::Unknown || cob.kind == CobKind::Nmt || cob.kind == CobKind::Sync)) {
    return false;  // not ours: the caller routes it further
  }
  ++counters_.framesReceived;
  if (frame.error) {
    ++counters_.errorFrames;
    return true;
  }
  const std::int16_t index = cob.node < driveOfNode_.size() ? driveOfNode_[cob.node] : -1;
  if (index < 0) {
    ++counters_.unexpectedFrames;
    return true;
  }
  Drive& d = drives_[static_cast<std::size_t>(index)];
  switch (cob.kind) {
    case CobKind::Tpdo: {
      if (cob.pdoNumber == 1) {
        Tpdo1 p;
        if (decodeTpdo1(frame, d.spec.node, p) != FrameStatus::Ok) break;
        const Cia402State before = d.feedback.state;
        d.feedback.statusword = p.statusword;
        d.feedback.state = decodeStatusword(p.statusword);
        d.feedback.positionCounts = p.positionActual;
        d.feedback.position = countsToRadians(p.positionActual, d.spec.scale);
        d.feedback.timestampNs = frame.timestampNs != 0 ? frame.timestampNs : nowNs;
        d.tpdo1 = true;
        // Latched on entering Fault, so that after clearFaults() a fault reset can proceed.
        const auto faulty = [](Cia402State s) {
          return s == Cia402State::Fault || s == Cia402State::FaultReactionActive;
        };
        if (faulty(d.feedback.state) && !faulty(before)) latch(d, drive_fault::kDriveFault, nowNs);
      } else if (cob.pdoNumber == 2) {
        Tpdo2 p;
        if (decodeTpdo2(frame, d.spec.node, p) != FrameStatus::Ok) break;
        d.feedback.velocity = countsPerSecondToRadiansPerSecond(p.velocityActual, d.spec.scale);
        d.feedback.torque = perMilleToNewtonMetres(p.torqueActual, d.spec.scale);
        d.tpdo2 = true;
      } else {
        break;  // TPDO3/4 are disabled at configure: a drive sending them is misconfigured
      }
      d.feedback.fresh = d.tpdo1 && d.tpdo2;
      if (d.feedback.fresh) d.feedback.received = true;
      return true;
    }
    case CobKind::Heartbeat: {
      Heartbeat hb;
      if (decodeHeartbeat(frame, hb) != FrameStatus::Ok) break;
      d.heartbeatSeen = true;
      d.faults.lastHeartbeatNs = nowNs;
      d.faults.nmtState = hb.state;
      if (hb.state != NmtState::Operational) latch(d, drive_fault::kNmtState, nowNs);
      return true;
    }
    case CobKind::Emcy: {
      Emergency e;
      if (decodeEmcy(frame, e) != FrameStatus::Ok) break;
      ++d.faults.emcyCount;
      if (e.errorCode != 0) {
        d.faults.emcyCode = e.errorCode;
        d.faults.emcyRegister = e.errorRegister;
        latch(d, drive_fault::kEmergency, nowNs);
      }
      return true;
    }
    default:  // SDO leftovers from configure, another client or master: not for the cycle
      ++counters_.unexpectedFrames;
      return true;
  }
  // A frame with one of the drive's ids that did not decode.
  ++counters_.badFrames;
  latch(d, drive_fault::kBadFrame, nowNs);
  return true;
}

void CspBus::closeFeedbackWindow(std::uint64_t nowNs) noexcept {
  if (counters_.cycles == 0) return;  // no SYNC yet: nothing was due
  for (Drive& d : drives_) {
    if (d.tpdo1 && d.tpdo2) {
      d.feedback.staleCycles = 0;
    } else {
      ++d.feedback.staleCycles;
      ++d.feedback.staleTotal;
      if (params_.staleLimit > 0 && d.feedback.staleCycles >= params_.staleLimit) {
        latch(d, drive_fault::kFeedbackStale, nowNs);
      }
    }
    if (params_.heartbeatTimeoutNs > 0 && d.heartbeatSeen &&
        nowNs - d.faults.lastHeartbeatNs > params_.heartbeatTimeoutNs) {
      latch(d, drive_fault::kHeartbeatLost, nowNs);
    }
  }
}

void CspBus::send(std::span<const double> targets, std::uint64_t nowNs) noexcept {
  closeFeedbackWindow(nowNs);
  std::error_code ec;
  for (std::size_t i = 0; i < drives_.size(); ++i) {
    Drive& d = drives_[i];
    std::int32_t commanded = d.command.targetCounts;
    const double q = i < targets.size() ? targets[i] : std::nan("");
    std::int32_t counts = 0;
    if (std::isfinite(q) && radiansToCounts(q, d.spec.scale, counts) == UnitStatus::Ok) {
      commanded = counts;
    } else if (d.feedback.state == Cia402State::OperationEnabled) {
      latch(d, drive_fault::kBadCommand, nowNs);  // hold the previous target
    }
    const Cia402Drive::Output out =
        d.control.step(d.feedback.statusword, d.feedback.positionCounts, commanded, nowNs);
    if (out.status == Cia402Drive::Status::Timeout) {
      latch(d, drive_fault::kTransitionTimeout, nowNs);
    }
    d.command.controlword = out.controlword;
    d.command.targetCounts = out.targetPosition;
    d.command.status = out.status;
    d.command.reseeded = out.reseeded;
    tx_[i] = encodeRpdo1(d.spec.node, {out.controlword, out.targetPosition});
    d.tpdo1 = d.tpdo2 = false;
    d.feedback.fresh = false;
  }
  std::size_t count = drives_.size();
  tx_[count++] = syncFrame();  // after every RPDO: the drives act on this cycle's targets
  if (params_.masterNodeId != 0 && params_.masterHeartbeatPeriodNs > 0 &&
      (!masterHeartbeatSent_ ||
       nowNs - lastMasterHeartbeatNs_ >= params_.masterHeartbeatPeriodNs)) {
    tx_[count++] = heartbeatFrame(params_.masterNodeId, NmtState::Operational);
    lastMasterHeartbeatNs_ = nowNs;
    masterHeartbeatSent_ = true;
  }
  // One batch: a single system call per bus and cycle on SocketCAN.
  const std::size_t sent =
      channel_.sendBatch(std::span<const can::CanFrame>(tx_.data(), count), ec);
  counters_.sendFailures += count - sent;
  ++counters_.cycles;
}

bool CspBus::feedbackComplete() const noexcept {
  for (const Drive& d : drives_) {
    if (!(d.tpdo1 && d.tpdo2)) return false;
  }
  return true;
}

bool CspBus::healthy() const noexcept {
  for (const Drive& d : drives_) {
    if (d.faults.bits != 0) return false;
  }
  return true;
}

bool CspBus::allEnabled() const noexcept {
  for (const Drive& d : drives_) {
    if (d.feedback.state != Cia402State::OperationEnabled) return false;
  }
  return true;
}

}  // namespace mimetic::hal::canopen
