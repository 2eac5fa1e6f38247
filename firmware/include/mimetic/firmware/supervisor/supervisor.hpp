#pragma once
// The supervisor state machine of mimeticd: which mode the robot is in, which events move it,
// under which guards, and what each state commands the layers below. The transitions are data
// (kTransitions); Supervisor::handle() only looks rows up. Real-time safe throughout: noexcept,
// no allocation, no locks, no exceptions; every text is a pointer to static storage.
//
// State diagram (this table is kTransitions; a test walks every row). "Stop" = Estop, or Alarm
// of severity Fault; "SafeStop alarm" = Alarm of severity SafeStop. Guards (supervisor_types.hpp):
//   mode  = ShellArmed, DrivesEnabled, AlarmsClear
//   reset = ShellArmed, DrivesEnabled, AlarmsClear, EstopReleased        (from SafeStop)
//   clear = ShellArmed, FaultsCleared, EstopReleased                      (from Fault)
//
//   from         event                guard                    to
//   Boot         BootDone             -                        Configuring
//   Boot         Stop                 -                        Fault     (drives not enabled yet)
//   Configuring  DrivesConfigured     DrivesEnabled            Homing
//   Configuring  ConfigureFailed      -                        Fault
//   Configuring  Stop                 -                        Fault     (drives not enabled yet)
//   Homing       HomingDone           -                        Idle
//   Idle         RequestImitation     mode, MocapFresh         Imitation
//   Idle         RequestInteraction   mode, MocapFresh,        Interaction
//                                     PrimitivesReady
//   Idle         RequestTeaching      mode, MocapFresh         Teaching
//   Imitation    RequestIdle          -                        Idle
//   Interaction  RequestIdle          -                        Idle
//   Teaching     TeachingDone         -                        Idle
//   Teaching     RequestIdle          -                        Idle      (teaching aborted)
//   Homing, Idle, Imitation,
//   Interaction, Teaching
//                SafeStop alarm       -                        SafeStop
//                Stop                 -                        Stopping
//   SafeStop     Reset                reset                    Homing
//   SafeStop     Stop                 -                        Stopping
//   Stopping     ControlledStopDone   -                        Fault
//   Fault        Reset                clear                    Configuring
//
// Everything else is ignored: notably Warn/Degrade alarms (the daemon applies Degrade reactions
// without a state change), SafeStop alarms before the drives are enabled and while already
// stopped, repeated stops while Stopping or in Fault, and direct mode-to-mode switches (go
// through Idle, where the guards are checked). Leaving a mode for Idle is never refused.
//
// Daemon contract: call handle(Event::alarm(worst)) every tick the monitors report a SafeStop
// or Fault alarm (level, not edge: a repeat is ignored, so an alarm can never be missed);
// send ControlledStopDone when all joints are at standstill or the stop timeout elapsed.
//
// What each state commands (kStateCommands; the daemon reads commands(), it does not switch on
// states):
//   state        drives  controller        impedance  markers  F/T  record
//   Boot         off     None              -          -        -    -
//   Configuring  off     None              -          -        -    -   (configure owns them)
//   Homing       on      HomingTrajectory  stiff      -        -    -
//   Idle         on      HoldPosition      stiff      -        -    -
//   Imitation    on      MarkerImitation   stiff      yes      -    -
//   Interaction  on      Interaction       soft       yes      yes  -
//   Teaching     on      MarkerImitation   soft       yes      yes  yes (active involvement)
//   SafeStop     on      CompliantHold     soft       -        -    -
//   Stopping     on      CompliantHold     soft       -        -    -   (decelerate, then off)
//   Fault        off     None              -          -        -    -
// Fault disables the drives: on the robot that assumes the safety gantry holds the body.

#include <array>
#include <cstddef>
#include <cstdint>

#include "mimetic/firmware/supervisor/supervisor_types.hpp"
#include "mimetic/firmware/supervisor/transition_log.hpp"

namespace mimetic::firmware::supervisor {

/// One row of the transition table.
struct Transition {
  State from;
  EventType event;
  Reaction severity;  ///< Alarm rows: the severity matched exactly; other rows: None (unused)
  GuardMask guard;    ///< conditions that must all hold
  State to;
  const char* why;  ///< static reason, logged with the transition
};

inline constexpr GuardMask kModeGuard =
    needs(Condition::ShellArmed, Condition::DrivesEnabled, Condition::AlarmsClear);
inline constexpr GuardMask kImitationGuard = kModeGuard | needs(Condition::MocapFresh);
inline constexpr GuardMask kInteractionGuard =
    kModeGuard | needs(Condition::MocapFresh, Condition::PrimitivesReady);
inline constexpr GuardMask kTeachingGuard = kModeGuard | needs(Condition::MocapFresh);
inline constexpr GuardMask kResetSafeStopGuard = kModeGuard | needs(Condition::EstopReleased);
inline constexpr GuardMask kResetFaultGuard =
    needs(Condition::ShellArmed, Condition::FaultsCleared, Condition::EstopReleased);

namespace detail {
using S = State;
using E = EventType;
using R = Reaction;
}  // namespace detail

/// The transition table (see the diagram above). At most one row per (from, event, severity).
inline constexpr auto kTransitions = std::to_array<Transition>({
    // start-up
    {detail::S::Boot, detail::E::BootDone, detail::R::None, kNoGuard, detail::S::Configuring,
     "process set up: configure the drives"},
    {detail::S::Boot, detail::E::Estop, detail::R::None, kNoGuard, detail::S::Fault,
     "e-stop before the drives are enabled"},
    {detail::S::Boot, detail::E::Alarm, detail::R::Fault, kNoGuard, detail::S::Fault,
     "fault alarm before the drives are enabled"},
    {detail::S::Configuring, detail::E::DrivesConfigured, detail::R::None,
     needs(Condition::DrivesEnabled), detail::S::Homing,
     "drives enabled: home from where the joints are"},
    {detail::S::Configuring, detail::E::ConfigureFailed, detail::R::None, kNoGuard,
     detail::S::Fault, "drive configuration failed"},
    {detail::S::Configuring, detail::E::Estop, detail::R::None, kNoGuard, detail::S::Fault,
     "e-stop while configuring the drives"},
    {detail::S::Configuring, detail::E::Alarm, detail::R::Fault, kNoGuard, detail::S::Fault,
     "fault alarm while configuring the drives"},
    // homing
    {detail::S::Homing, detail::E::HomingDone, detail::R::None, kNoGuard, detail::S::Idle,
     "home reached"},
    {detail::S::Homing, detail::E::Alarm, detail::R::SafeStop, kNoGuard, detail::S::SafeStop,
     "safe-stop alarm while homing: compliant hold"},
    {detail::S::Homing, detail::E::Alarm, detail::R::Fault, kNoGuard, detail::S::Stopping,
     "fault alarm while homing: controlled stop"},
    {detail::S::Homing, detail::E::Estop, detail::R::None, kNoGuard, detail::S::Stopping,
     "e-stop while homing: controlled stop"},
    // idle: the operator's mode requests
    {detail::S::Idle, detail::E::RequestImitation, detail::R::None, kImitationGuard,
     detail::S::Imitation, "operator: imitate the live markers"},
    {detail::S::Idle, detail::E::RequestInteraction, detail::R::None, kInteractionGuard,
     detail::S::Interaction, "operator: mimetic interaction"},
    {detail::S::Idle, detail::E::RequestTeaching, detail::R::None, kTeachingGuard,
     detail::S::Teaching, "operator: teach by imitation"},
    {detail::S::Idle, detail::E::Alarm, detail::R::SafeStop, kNoGuard, detail::S::SafeStop,
     "safe-stop alarm in idle: compliant hold"},
    {detail::S::Idle, detail::E::Alarm, detail::R::Fault, kNoGuard, detail::S::Stopping,
     "fault alarm in idle: controlled stop"},
    {detail::S::Idle, detail::E::Estop, detail::R::None, kNoGuard, detail::S::Stopping,
     "e-stop in idle: controlled stop"},
    // imitation
    {detail::S::Imitation, detail::E::RequestIdle, detail::R::None, kNoGuard, detail::S::Idle,
     "operator: stop imitating"},
    {detail::S::Imitation, detail::E::Alarm, detail::R::SafeStop, kNoGuard, detail::S::SafeStop,
     "safe-stop alarm while imitating: compliant hold"},
    {detail::S::Imitation, detail::E::Alarm, detail::R::Fault, kNoGuard, detail::S::Stopping,
     "fault alarm while imitating: controlled stop"},
    {detail::S::Imitation, detail::E::Estop, detail::R::None, kNoGuard, detail::S::Stopping,
     "e-stop while imitating: controlled stop"},
    // interaction
    {detail::S::Interaction, detail::E::RequestIdle, detail::R::None, kNoGuard, detail::S::Idle,
     "operator: stop interacting"},
    {detail::S::Interaction, detail::E::Alarm, detail::R::SafeStop, kNoGuard, detail::S::SafeStop,
     "safe-stop alarm while interacting: compliant hold"},
    {detail::S::Interaction, detail::E::Alarm, detail::R::Fault, kNoGuard, detail::S::Stopping,
     "fault alarm while interacting: controlled stop"},
    {detail::S::Interaction, detail::E::Estop, detail::R::None, kNoGuard, detail::S::Stopping,
     "e-stop while interacting: controlled stop"},
    // teaching
    {detail::S::Teaching, detail::E::TeachingDone, detail::R::None, kNoGuard, detail::S::Idle,
     "demonstrations recorded, primitives trained"},
    {detail::S::Teaching, detail::E::RequestIdle, detail::R::None, kNoGuard, detail::S::Idle,
     "operator: teaching aborted"},
    {detail::S::Teaching, detail::E::Alarm, detail::R::SafeStop, kNoGuard, detail::S::SafeStop,
     "safe-stop alarm while teaching: compliant hold"},
    {detail::S::Teaching, detail::E::Alarm, detail::R::Fault, kNoGuard, detail::S::Stopping,
     "fault alarm while teaching: controlled stop"},
    {detail::S::Teaching, detail::E::Estop, detail::R::None, kNoGuard, detail::S::Stopping,
     "e-stop while teaching: controlled stop"},
    // recovery
    {detail::S::SafeStop, detail::E::Reset, detail::R::None, kResetSafeStopGuard, detail::S::Homing,
     "operator reset: home again from the hold pose"},
    {detail::S::SafeStop, detail::E::Alarm, detail::R::Fault, kNoGuard, detail::S::Stopping,
     "fault alarm in safe stop: controlled stop"},
    {detail::S::SafeStop, detail::E::Estop, detail::R::None, kNoGuard, detail::S::Stopping,
     "e-stop in safe stop: controlled stop"},
    {detail::S::Stopping, detail::E::ControlledStopDone, detail::R::None, kNoGuard,
     detail::S::Fault, "controlled stop done: drives disabled"},
    {detail::S::Fault, detail::E::Reset, detail::R::None, kResetFaultGuard, detail::S::Configuring,
     "operator reset: faults cleared, configure the drives again"},
});
static_assert(kTransitions.size() < 255, "LogEntry packs the row index into 8 bits");

/// Whether a row applies to `event` (Alarm rows match the severity exactly).
constexpr bool matches(const Transition& row, const Event& event) noexcept {
  return row.event == event.type &&
         (event.type != EventType::Alarm || row.severity == event.severity);
}

/// Index of the row for (from, event), or -1. constexpr; real-time safe.
constexpr int findRow(State from, const Event& event) noexcept {
  for (std::size_t i = 0; i < kTransitions.size(); ++i) {
    if (kTransitions[i].from == from && matches(kTransitions[i], event)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

namespace detail {
constexpr bool tableIsWellFormed() noexcept {
  for (std::size_t i = 0; i < kTransitions.size(); ++i) {
    const Transition& a = kTransitions[i];
    if (a.why == nullptr) return false;
    // Alarm rows name a state-changing severity; other rows carry none.
    const bool alarm = a.event == EventType::Alarm;
    if (alarm != (a.severity == Reaction::SafeStop || a.severity == Reaction::Fault)) {
      return false;
    }
    if (!alarm && a.severity != Reaction::None) return false;
    // Unique (from, event, severity): the first match is the only match.
    for (std::size_t j = i + 1; j < kTransitions.size(); ++j) {
      const Transition& b = kTransitions[j];
      if (a.from == b.from && a.event == b.event && a.severity == b.severity) return false;
    }
  }
  return true;
}
}  // namespace detail
static_assert(detail::tableIsWellFormed(), "kTransitions: duplicate key or malformed row");

/// The controller the daemon runs for a state.
enum class Controller : std::uint8_t {
  None,              ///< nothing commanded (drives disabled)
  HoldPosition,      ///< hold the current position, nominal impedance
  HomingTrajectory,  ///< smooth trajectory from the current position to home
  MarkerImitation,   ///< direct marker control on live markers (sec. 3)
  Interaction,       ///< marker control on generated trajectories + hand springs (secs. 4-5)
  CompliantHold,     ///< hold where the joints are with soft impedance (safe stop)
};
const char* toString(Controller c) noexcept;

/// What a state commands the layers below.
struct Commands {
  bool drivesEnabled = false;  ///< command CiA 402 Operation enabled (false: disable voltage)
  Controller controller = Controller::None;
  bool softImpedance = false;         ///< the soft (contact) impedance gains instead of nominal
  bool usesMarkers = false;           ///< the controller consumes live mocap (monitors: mocap)
  bool usesForceTorque = false;       ///< the wrist F/T sensors matter (monitors: F/T)
  bool recordDemonstrations = false;  ///< record the tracked motion for training
};

/// Commands per state, indexed by State (see the table above).
inline constexpr std::array<Commands, kStateCount> kStateCommands{{
    {false, Controller::None, false, false, false, false},             // Boot
    {false, Controller::None, false, false, false, false},             // Configuring
    {true, Controller::HomingTrajectory, false, false, false, false},  // Homing
    {true, Controller::HoldPosition, false, false, false, false},      // Idle
    {true, Controller::MarkerImitation, false, true, false, false},    // Imitation
    {true, Controller::Interaction, true, true, true, false},          // Interaction
    {true, Controller::MarkerImitation, true, true, true, true},       // Teaching
    {true, Controller::CompliantHold, true, false, false, false},      // SafeStop
    {true, Controller::CompliantHold, true, false, false, false},      // Stopping
    {false, Controller::None, false, false, false, false},             // Fault
}};

/// Commands for state `s`. constexpr; real-time safe.
constexpr const Commands& commandsFor(State s) noexcept {
  return kStateCommands[static_cast<std::size_t>(s)];
}

/// The result of Supervisor::handle().
struct Outcome {
  OutcomeKind kind = OutcomeKind::Ignored;
  State from = State::Boot;
  State to = State::Boot;              ///< the state after handling (== from unless Transitioned)
  Condition failed = Condition::None;  ///< Rejected: the first failing guard condition
  int row = -1;                        ///< matched row of kTransitions, -1 if Ignored
  const char* why = "";                ///< static text (row reason, guard failure, or ignored)
};

/// The state machine. Starts in Boot. Single-threaded use from the RT loop; log() may be read
/// from other threads (TransitionLog is lock-free).
///
/// Logging: transitions and rejections are appended to the log; ignored events are only
/// counted (ignoredEvents()). Ignored events are expected in normal operation (the daemon
/// repeats an active alarm every tick, a late HomingDone, a Warn alarm); logging them would
/// evict the transitions the black box needs within a second.
class Supervisor {
 public:
  Supervisor() noexcept = default;
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Handles one event against the table with the given guard facts at loop tick `tick`.
  /// Transitioned and Rejected outcomes are logged. Real-time safe.
  Outcome handle(const Event& event, const Guards& guards, std::uint64_t tick) noexcept;

  State state() const noexcept { return state_; }
  /// What the current state commands. Real-time safe.
  const Commands& commands() const noexcept { return commandsFor(state_); }
  /// Tick of the last transition into the current state (0 for the initial Boot).
  std::uint64_t enteredAt() const noexcept { return enteredAt_; }
  /// Events ignored so far (not logged).
  std::uint64_t ignoredEvents() const noexcept { return ignored_; }
  const TransitionLog& log() const noexcept { return log_; }

 private:
  State state_ = State::Boot;
  std::uint64_t enteredAt_ = 0;
  std::uint64_t ignored_ = 0;
  TransitionLog log_;
};

}  // namespace mimetic::firmware::supervisor
