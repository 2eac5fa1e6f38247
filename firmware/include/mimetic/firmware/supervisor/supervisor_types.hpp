#pragma once
// The vocabulary of the supervisor state machine: states, events, guard conditions and the
// outcome of handling an event. Plain values; every function here is real-time safe (noexcept,
// no allocation) and every name is a pointer to static storage.

#include <cstddef>
#include <cstdint>

#include "mimetic/firmware/supervisor/reaction.hpp"

namespace mimetic::firmware::supervisor {

/// The supervisor's states. See supervisor.hpp for the diagram and what each state commands.
enum class State : std::uint8_t {
  Boot,         ///< process setup (mlockall, scheduling, HAL open); drives untouched
  Configuring,  ///< configuring the drives (SDOs, PDO mapping, CiA 402 enable)
  Homing,       ///< smooth trajectory from wherever the joints are to the home pose
  Idle,         ///< holding position, waiting for an operator mode request
  Imitation,    ///< following the live markers (sec. 3, direct marker control)
  Interaction,  ///< mimetic communication: recognized primitives, reshaped motion (secs. 4-5)
  Teaching,     ///< recording demonstrations by imitation and training primitives (sec. 4)
  SafeStop,     ///< compliant hold; drives stay enabled
  Stopping,     ///< controlled stop in progress on the way to Fault (drives still enabled)
  Fault,        ///< drives disabled after the controlled stop
};
inline constexpr std::size_t kStateCount = 10;

/// Event kinds. Operator mode requests come from the shell; the others from the daemon.
enum class EventType : std::uint8_t {
  BootDone,            ///< process setup finished
  DrivesConfigured,    ///< every drive configured and enabled
  ConfigureFailed,     ///< a drive could not be configured
  HomingDone,          ///< the homing trajectory reached home
  RequestImitation,    ///< operator: start imitation
  RequestInteraction,  ///< operator: start interaction
  RequestTeaching,     ///< operator: start teaching
  RequestIdle,         ///< operator: back to Idle (never refused where it exists)
  TeachingDone,        ///< recording and training finished
  Estop,               ///< e-stop pressed (hardware input or shell `estop`)
  Alarm,               ///< a monitor raised an alarm; Event::severity says how bad
  ControlledStopDone,  ///< the controlled stop reached standstill (or its timeout elapsed)
  Reset,               ///< operator: recover from SafeStop or Fault
};
inline constexpr std::size_t kEventTypeCount = 13;

/// One event. `severity` and `alarmCode` are meaningful for EventType::Alarm only.
struct Event {
  EventType type = EventType::BootDone;
  Reaction severity = Reaction::None;  ///< Alarm: the worst reaction raised this tick
  std::uint8_t alarmCode = 0;          ///< Alarm: the AlarmCode (monitors.hpp) of that alarm

  static constexpr Event of(EventType t) noexcept { return Event{t, Reaction::None, 0}; }
  static constexpr Event alarm(Reaction severity, std::uint8_t code = 0) noexcept {
    return Event{EventType::Alarm, severity, code};
  }
};

/// The atomic guard conditions. A transition's guard is a set of them (GuardMask); all must
/// hold. When some fail, the first failing one in this order is reported.
enum class Condition : std::uint8_t {
  None,             ///< no condition (used for "nothing failed")
  ShellArmed,       ///< the operator armed the shell
  DrivesEnabled,    ///< every drive reports CiA 402 "Operation enabled"
  AlarmsClear,      ///< no SafeStop- or Fault-level alarm raised this tick
  MocapFresh,       ///< live mocap frames, young enough, with enough usable markers
  PrimitivesReady,  ///< trained motion and interaction primitives are loaded
  FaultsCleared,    ///< no Fault-level alarm and no drive in CiA 402 Fault
  EstopReleased,    ///< the e-stop circuit is closed
};
inline constexpr std::size_t kConditionCount = 8;

/// The facts the guards are evaluated on, filled by the daemon each tick it calls handle().
/// All fields are positive ("true" = the condition holds) so a default Guards{} permits nothing.
struct Guards {
  bool shellArmed = false;
  bool drivesEnabled = false;
  bool alarmsClear = false;  ///< see alarmsClear(const Alarms&) in monitors.hpp
  bool mocapFresh = false;
  bool primitivesReady = false;
  bool faultsCleared = false;  ///< see faultsCleared(const Alarms&) in monitors.hpp
  bool estopReleased = false;
};

/// Bit set of Conditions (bit i = Condition with value i).
using GuardMask = std::uint16_t;

/// The guard requiring all of `cs`. constexpr.
template <class... C>
constexpr GuardMask needs(C... cs) noexcept {
  return static_cast<GuardMask>((0U | ... | (1U << static_cast<unsigned>(cs))));
}
inline constexpr GuardMask kNoGuard = 0;

/// Whether `mask` contains `c`.
constexpr bool contains(GuardMask mask, Condition c) noexcept {
  return (mask & (1U << static_cast<unsigned>(c))) != 0;
}

/// Whether condition `c` holds in `g` (Condition::None always holds). Real-time safe.
constexpr bool holds(Condition c, const Guards& g) noexcept {
  switch (c) {
    case Condition::None:
      return true;
    case Condition::ShellArmed:
      return g.shellArmed;
    case Condition::DrivesEnabled:
      return g.drivesEnabled;
    case Condition::AlarmsClear:
      return g.alarmsClear;
    case Condition::MocapFresh:
      return g.mocapFresh;
    case Condition::PrimitivesReady:
      return g.primitivesReady;
    case Condition::FaultsCleared:
      return g.faultsCleared;
    case Condition::EstopReleased:
      return g.estopReleased;
  }
  return false;
}

/// The first condition of `mask` that does not hold in `g`, or Condition::None.
constexpr Condition firstFailing(GuardMask mask, const Guards& g) noexcept {
  for (unsigned i = 1; i < kConditionCount; ++i) {
    const auto c = static_cast<Condition>(i);
    if (contains(mask, c) && !holds(c, g)) return c;
  }
  return Condition::None;
}

/// What handle() did with an event.
enum class OutcomeKind : std::uint8_t {
  Transitioned,  ///< a table row matched and its guard held (from may equal to)
  Rejected,      ///< a table row matched but its guard failed; state unchanged
  Ignored,       ///< no table row for (state, event); state unchanged
};

/// Static names. Real-time safe.
const char* toString(State s) noexcept;
const char* toString(EventType e) noexcept;
const char* toString(Condition c) noexcept;
const char* toString(OutcomeKind k) noexcept;
/// Why a guard with this failing condition refused ("shell not armed", ...).
const char* failureText(Condition c) noexcept;

}  // namespace mimetic::firmware::supervisor
