// Device-side CiA 402 state machine (IEC 61800-7-201 6.3.2).
#include "mimetic/plant/cia402_device.hpp"

namespace mimetic::plant {

namespace {

enum class Command : std::uint8_t {
  Shutdown,
  SwitchOn,         // 0111 (= disable operation)
  EnableOperation,  // 1111 (= switch on + enable operation)
  DisableVoltage,
  QuickStop,
};

// Bits 3..0 of the controlword (table 4 of IEC 61800-7-201): bit 1 clear is disable voltage,
// bit 2 clear with bit 1 set quick stop, bits 2,1 set shutdown unless bit 0 is set too.
Command decode(std::uint16_t cw) noexcept {
  if ((cw & 0x0002) == 0) return Command::DisableVoltage;
  if ((cw & 0x0004) == 0) return Command::QuickStop;
  if ((cw & 0x0001) == 0) return Command::Shutdown;
  return (cw & 0x0008) != 0 ? Command::EnableOperation : Command::SwitchOn;
}

}  // namespace

Cia402Device::Event Cia402Device::apply(std::uint16_t controlword) noexcept {
  const bool risingReset = (controlword & 0x0080) != 0 && (lastControlword_ & 0x0080) == 0;
  lastControlword_ = controlword;
  if ((controlword & 0x0080) != 0) {
    // Fault reset has priority over the other bits while bit 7 is set.
    if (risingReset && state_ == Cia402State::Fault) {
      state_ = Cia402State::SwitchOnDisabled;  // 15
      return Event::FaultReset;
    }
    return Event::None;
  }
  const Cia402State before = state_;
  const Command c = decode(controlword);
  switch (state_) {
    case Cia402State::SwitchOnDisabled:
      if (c == Command::Shutdown) state_ = Cia402State::ReadyToSwitchOn;  // 2
      break;
    case Cia402State::ReadyToSwitchOn:
      if (c == Command::SwitchOn || c == Command::EnableOperation) {
        state_ = Cia402State::SwitchedOn;  // 3
      } else if (c == Command::DisableVoltage || c == Command::QuickStop) {
        state_ = Cia402State::SwitchOnDisabled;  // 7
      }
      break;
    case Cia402State::SwitchedOn:
      if (c == Command::EnableOperation) {
        state_ = Cia402State::OperationEnabled;  // 4
      } else if (c == Command::Shutdown) {
        state_ = Cia402State::ReadyToSwitchOn;  // 6
      } else if (c == Command::DisableVoltage || c == Command::QuickStop) {
        state_ = Cia402State::SwitchOnDisabled;  // 10
      }
      break;
    case Cia402State::OperationEnabled:
      if (c == Command::SwitchOn) {
        state_ = Cia402State::SwitchedOn;  // 5
      } else if (c == Command::Shutdown) {
        state_ = Cia402State::ReadyToSwitchOn;  // 8
      } else if (c == Command::DisableVoltage) {
        state_ = Cia402State::SwitchOnDisabled;  // 9
      } else if (c == Command::QuickStop) {
        state_ = Cia402State::QuickStopActive;  // 11
      }
      break;
    case Cia402State::QuickStopActive:
      if (c == Command::DisableVoltage) {
        state_ = Cia402State::SwitchOnDisabled;  // 12
      } else if (c == Command::EnableOperation) {
        state_ = Cia402State::OperationEnabled;  // 16
      }
      break;
    case Cia402State::NotReadyToSwitchOn:  // left at power-up (1)
    case Cia402State::FaultReactionActive:
      state_ = Cia402State::SwitchOnDisabled;
      break;
    case Cia402State::Fault:  // only the rising edge of bit 7 leaves it (above)
    case Cia402State::Unknown:
      break;
  }
  return state_ != before ? Event::Transition : Event::None;
}

std::uint16_t Cia402Device::statusword() const noexcept {
  using namespace statusbits;
  switch (state_) {
    case Cia402State::NotReadyToSwitchOn:
      return kRemote;
    case Cia402State::SwitchOnDisabled:
      return 0x0040 | kRemote;
    case Cia402State::ReadyToSwitchOn:
      return 0x0021 | kVoltageEnabled | kRemote;
    case Cia402State::SwitchedOn:
      return 0x0023 | kVoltageEnabled | kRemote;
    case Cia402State::OperationEnabled:
      return 0x0027 | kVoltageEnabled | kRemote;
    case Cia402State::QuickStopActive:
      return 0x0007 | kVoltageEnabled | kRemote;
    case Cia402State::FaultReactionActive:
      return 0x000F | kRemote;
    case Cia402State::Fault:
    case Cia402State::Unknown:
      return 0x0008 | kRemote;
  }
  return 0x0008 | kRemote;
}

}  // namespace mimetic::plant
