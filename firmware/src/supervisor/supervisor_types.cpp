#include "mimetic/firmware/supervisor/supervisor_types.hpp"

namespace mimetic::firmware::supervisor {

const char* toString(Reaction r) noexcept {
  switch (r) {
    case Reaction::None:
      return "None";
    case Reaction::Warn:
      return "Warn";
    case Reaction::Degrade:
      return "Degrade";
    case Reaction::SafeStop:
      return "SafeStop";
    case Reaction::Fault:
      return "Fault";
  }
  return "?";
}

const char* toString(State s) noexcept {
  switch (s) {
    case State::Boot:
      return "Boot";
    case State::Configuring:
      return "Configuring";
    case State::Homing:
      return "Homing";
    case State::Idle:
      return "Idle";
    case State::Imitation:
      return "Imitation";
    case State::Interaction:
      return "Interaction";
    case State::Teaching:
      return "Teaching";
    case State::SafeStop:
      return "SafeStop";
    case State::Stopping:
      return "Stopping";
    case State::Fault:
      return "Fault";
  }
  return "?";
}

const char* toString(EventType e) noexcept {
  switch (e) {
    case EventType::BootDone:
      return "BootDone";
    case EventType::DrivesConfigured:
      return "DrivesConfigured";
    case EventType::ConfigureFailed:
      return "ConfigureFailed";
    case EventType::HomingDone:
      return "HomingDone";
    case EventType::RequestImitation:
      return "RequestImitation";
    case EventType::RequestInteraction:
      return "RequestInteraction";
    case EventType::RequestTeaching:
      return "RequestTeaching";
    case EventType::RequestIdle:
      return "RequestIdle";
    case EventType::TeachingDone:
      return "TeachingDone";
    case EventType::Estop:
      return "Estop";
    case EventType::Alarm:
      return "Alarm";
    case EventType::ControlledStopDone:
      return "ControlledStopDone";
    case EventType::Reset:
      return "Reset";
  }
  return "?";
}

const char* toString(Condition c) noexcept {
  switch (c) {
    case Condition::None:
      return "None";
    case Condition::ShellArmed:
      return "ShellArmed";
    case Condition::DrivesEnabled:
      return "DrivesEnabled";
    case Condition::AlarmsClear:
      return "AlarmsClear";
    case Condition::MocapFresh:
      return "MocapFresh";
    case Condition::PrimitivesReady:
      return "PrimitivesReady";
    case Condition::FaultsCleared:
      return "FaultsCleared";
    case Condition::EstopReleased:
      return "EstopReleased";
  }
  return "?";
}

const char* failureText(Condition c) noexcept {
  switch (c) {
    case Condition::None:
      return "no guard failed";
    case Condition::ShellArmed:
      return "refused: shell not armed";
    case Condition::DrivesEnabled:
      return "refused: drives not enabled";
    case Condition::AlarmsClear:
      return "refused: an alarm is active";
    case Condition::MocapFresh:
      return "refused: no fresh mocap";
    case Condition::PrimitivesReady:
      return "refused: no trained primitives loaded";
    case Condition::FaultsCleared:
      return "refused: faults not cleared";
    case Condition::EstopReleased:
      return "refused: e-stop pressed";
  }
  return "?";
}

const char* toString(OutcomeKind k) noexcept {
  switch (k) {
    case OutcomeKind::Transitioned:
      return "Transitioned";
    case OutcomeKind::Rejected:
      return "Rejected";
    case OutcomeKind::Ignored:
      return "Ignored";
  }
  return "?";
}

}  // namespace mimetic::firmware::supervisor
