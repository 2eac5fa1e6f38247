// CiA 402 device control (IEC 61800-7-201 figure "state machine", transitions 0-16).
#include "mimetic/hal/canopen/cia402.hpp"

namespace mimetic::hal::canopen {

using namespace controlword;

const char* toString(Cia402State state) noexcept {
  switch (state) {
    case Cia402State::NotReadyToSwitchOn:
      return "Not ready to switch on";
    case Cia402State::SwitchOnDisabled:
      return "Switch on disabled";
    case Cia402State::ReadyToSwitchOn:
      return "Ready to switch on";
    case Cia402State::SwitchedOn:
      return "Switched on";
    case Cia402State::OperationEnabled:
      return "Operation enabled";
    case Cia402State::QuickStopActive:
      return "Quick stop active";
    case Cia402State::FaultReactionActive:
      return "Fault reaction active";
    case Cia402State::Fault:
      return "Fault";
    case Cia402State::Unknown:
      return "unknown state";
  }
  return "?";
}

Cia402State decodeStatusword(std::uint16_t sw) noexcept {
  switch (sw & 0x004F) {
    case 0x0000:
      return Cia402State::NotReadyToSwitchOn;
    case 0x0040:
      return Cia402State::SwitchOnDisabled;
    case 0x000F:
      return Cia402State::FaultReactionActive;
    case 0x0008:
      return Cia402State::Fault;
    default:
      break;
  }
  switch (sw & 0x006F) {
    case 0x0021:
      return Cia402State::ReadyToSwitchOn;
    case 0x0023:
      return Cia402State::SwitchedOn;
    case 0x0027:
      return Cia402State::OperationEnabled;
    case 0x0007:
      return Cia402State::QuickStopActive;
    default:
      return Cia402State::Unknown;
  }
}

std::uint16_t nextControlword(Cia402State state, Cia402Target target,
                              std::uint16_t previous) noexcept {
  if (target == Cia402Target::OperationEnabled) {
    switch (state) {
      case Cia402State::SwitchOnDisabled:
        return kShutdown;  // transition 2
      case Cia402State::ReadyToSwitchOn:
        return kSwitchOn;                  // 3
      case Cia402State::SwitchedOn:        // 4
      case Cia402State::OperationEnabled:  // hold
        return kEnableOperation;
      case Cia402State::QuickStopActive:
        return kDisableVoltage;  // 12, then up again
      case Cia402State::Fault:   // 15, on the rising edge of bit 7: 0x80 after 0x00, then held
        return previous == kDisableVoltage || (previous & kFaultReset) != 0 ? kFaultReset
                                                                            : kDisableVoltage;
      case Cia402State::NotReadyToSwitchOn:   // 1 is automatic
      case Cia402State::FaultReactionActive:  // 14 is automatic
      case Cia402State::Unknown:
        return kDisableVoltage;
    }
  }
  switch (state) {
    case Cia402State::OperationEnabled:
      return kDisableOperation;  // 5
    case Cia402State::SwitchedOn:
      return kShutdown;  // 6
    default:  // 7 from Ready to switch on, 12 from Quick stop; Fault stays Fault (no reset)
      return kDisableVoltage;
  }
}

void Cia402Drive::setTarget(Cia402Target target, std::uint64_t nowNs) noexcept {
  target_ = target;
  stateSinceNs_ = nowNs;
  timeouts_ = 0;
  fresh_ = true;
}

Cia402Drive::Output Cia402Drive::step(std::uint16_t statusword, std::int32_t measured,
                                      std::int32_t commanded, std::uint64_t nowNs) noexcept {
  const Cia402State s = decodeStatusword(statusword);
  if (s != state_ || fresh_) {
    if (s != state_) stateSinceNs_ = nowNs;
    state_ = s;
    fresh_ = false;
  }
  Output out;
  out.state = s;

  const bool reached = (target_ == Cia402Target::OperationEnabled)
                           ? s == Cia402State::OperationEnabled
                           : s == Cia402State::SwitchOnDisabled;
  std::uint16_t cw = nextControlword(s, target_, lastControlword_);
  if (reached) {
    out.status = Status::Reached;
  } else if (target_ == Cia402Target::SwitchOnDisabled && s == Cia402State::Fault) {
    out.status = Status::Faulted;
  } else if (nowNs - stateSinceNs_ > timeoutNs_) {
    out.status = Status::Timeout;
    ++timeouts_;
    stateSinceNs_ = nowNs;                              // retry: a new timeout window
    if (s == Cia402State::Fault) cw = kDisableVoltage;  // bit 7 low: the next reset is an edge
  }

  // Re-seeding: the target follows the measurement until one full cycle in Operation enabled.
  if (s == Cia402State::OperationEnabled) {
    if (!enabledSeen_) {
      seed_ = measured;
      out.reseeded = true;
      enabledSeen_ = true;
      out.targetPosition = measured;
    } else {
      out.targetPosition = commanded;
    }
  } else {
    enabledSeen_ = false;
    seed_ = measured;
    out.targetPosition = measured;
  }
  out.controlword = cw;
  lastControlword_ = cw;
  return out;
}

const char* toString(Cia402Drive::Status status) noexcept {
  switch (status) {
    case Cia402Drive::Status::InProgress:
      return "in progress";
    case Cia402Drive::Status::Reached:
      return "reached";
    case Cia402Drive::Status::Timeout:
      return "transition timeout";
    case Cia402Drive::Status::Faulted:
      return "faulted";
  }
  return "?";
}

}  // namespace mimetic::hal::canopen
