#pragma once
// Per-tick monitors of the 2 ms loop: pure functions of a plain input struct, a configuration
// and a small debounce state. evaluateMonitors() is real-time safe (noexcept, no allocation)
// and returns the set of alarms raised this tick, each with its reaction. Monitors do not
// latch: an alarm is raised while its (debounced) condition holds; latching is the
// supervisor's job (SafeStop and Fault are only left by an operator Reset).
//
// Reaction table (the tests raise each row on its own from the nominal input):
//   alarm             condition                                  reaction  why
//   DriveFault        a drive reports CiA 402 Fault              Fault     that joint has lost
//                                                                          torque; stop the rest
//   DriveEmcy         an EMCY frame arrived (no Fault state)     Warn      EMCY warnings do not
//                                                                          stop a drive; a real
//                                                                          fault shows as Fault
//   HeartbeatLost     a drive's heartbeat consumer timed out     Fault     a silent drive cannot
//                                                                          be controlled
//   StaleFeedback     >= staleFeedbackCycles cycles without      Fault     the controllers are
//                     new feedback from a drive                            blind on that joint
//   FtSaturated       a wrist F/T gauge saturated for            SafeStop  the contact force is
//                     >= ftSaturatedDebounceTicks                (Warn if  unknown, eq. 7 can't
//                                                                F/T not   be trusted to limit it
//                                                                in use)
//   FtSilent          no new sample from a wrist F/T for         SafeStop  tau_ext (sec. 5.1)
//                     >= ftSilentDebounceTicks                   (Warn if  unavailable
//                                                                not used)
//   MocapDegraded     markers in use, mocap age > mocapDegradeMs Degrade   hold the last marker
//                                                                          frame (a few frames
//                                                                          lost is normal)
//   MocapLost         markers in use, age > mocapLossLimitMs     SafeStop  no reference to follow
//   MarkersExcluded   markers in use, the safety layer excluded  Degrade   drop them from the sum
//                     some markers                                         of eq. 3 (sec. 3.1)
//   TooFewMarkers     markers in use, usable < minUsableMarkers  SafeStop  too few springs to
//                     for >= markerDebounceTicks                           define the pose
//   LoopOverrun       the loop raised its overrun fault          Fault     timing can't be trusted
//   DampingStale      markers in use, damping age >              Degrade   keep the last valid
//                     staleDampingLimitMs                                  D(q) (positive
//                                                                          definite, just older)
//   JointNearLimit    q within jointLimitMarginRad of a limit    Warn      eq. 4's repellent
//                                                                          torque handles it
//   JointBeyondLimit  q outside [qMin, qMax] for                 SafeStop  hold compliantly;
//                     >= jointLimitDebounceTicks                           homing brings it back
//   JointOverspeed    |qd| > velocityLimitFactor * qdMax for     SafeStop  compliant hold slows
//                     >= velocityDebounceTicks                             it down
//   InvalidFeedback   a non-finite joint value or limit, an      Fault     nothing downstream can
//                     inverted limit, qdMax <= 0, or a count               be trusted
//                     above the max (that group is then skipped)
//
// Debouncing: a single sample must not trip where one bad sample is normal and harmless:
// F/T saturation (one spike at impact), F/T silence (the sensor's period may exceed 2 ms),
// joint limit and velocity (velocity is differentiated and noisy; one encoder glitch), and too
// few markers (occlusions come and go at the 10 ms mocap rate). Not debounced: drive faults,
// heartbeat (the CANopen consumer has its own timeout), stale feedback (the input already is a
// cycle count), the loop's overrun fault (already the loop's decision), mocap and damping age
// (already durations), near-limit warnings, and invalid feedback (never harmless).

#include <array>
#include <cstddef>
#include <cstdint>

#include "mimetic/firmware/supervisor/reaction.hpp"
#include "mimetic/firmware/supervisor/supervisor_types.hpp"

namespace mimetic::firmware::supervisor {

inline constexpr std::size_t kMaxJoints = 32;
inline constexpr std::size_t kMaxDrives = 32;
inline constexpr std::size_t kWristCount = 2;  ///< 0 right, 1 left

/// Everything the monitors look at, filled by the daemon each tick. Bit d of a drive mask is
/// drive d (< driveCount); joint arrays hold jointCount entries.
struct MonitorInputs {
  // Drives (CANopen / CiA 402).
  std::size_t driveCount = 0;
  std::uint32_t driveFaultMask = 0;     ///< drives in Fault or Fault reaction active
  std::uint32_t emcyMask = 0;           ///< drives that sent an EMCY frame this tick
  std::uint32_t heartbeatLostMask = 0;  ///< drives whose heartbeat consumer timed out
  /// Consecutive cycles without a new feedback PDO, per drive [cycles].
  std::array<std::uint16_t, kMaxDrives> staleFeedbackCycles{};
  // Wrist force/torque sensors.
  std::array<bool, kWristCount> ftSaturated{};  ///< a gauge at the end of its range
  std::array<bool, kWristCount> ftSilent{};     ///< no new sample this tick
  // Motion capture and the marker safety layer (marker_plausibility.hpp).
  double mocapAgeMs = 0.0;               ///< age of the newest mocap frame [ms]
  std::uint64_t markerExcludedMask = 0;  ///< ExclusionMask::excluded
  std::uint32_t markersUsable = 0;       ///< visible and not excluded
  // The loop.
  bool loopOverrunFault = false;  ///< the loop's own overrun fault (already debounced there)
  // The damping design of the marker controller (50 ms rate, sec. 6).
  double dampingAgeMs = 0.0;  ///< age of the damping matrix in use [ms]
  // Joints [rad], [rad/s].
  std::size_t jointCount = 0;
  std::array<double, kMaxJoints> q{};
  std::array<double, kMaxJoints> qd{};
  std::array<double, kMaxJoints> qMin{};
  std::array<double, kMaxJoints> qMax{};
  std::array<double, kMaxJoints> qdMax{};  ///< > 0
  // Context, from Supervisor::commands().
  bool markersInUse = false;  ///< Commands::usesMarkers
  bool ftInUse = false;       ///< Commands::usesForceTorque
};

/// Thresholds. Defaults suit the paper's setup: mocap at 10 ms, damping design at 50 ms,
/// 20 markers used for control (sec. 6.1).
struct MonitorConfig {
  double mocapDegradeMs = 30.0;                ///< [ms] > 0; three lost mocap frames
  double mocapLossLimitMs = 200.0;             ///< [ms] >= mocapDegradeMs
  double staleDampingLimitMs = 150.0;          ///< [ms] > 0; three missed 50 ms designs
  std::uint16_t staleFeedbackCycles = 3;       ///< [cycles] >= 1
  double jointLimitMarginRad = 0.05;           ///< [rad] >= 0
  double velocityLimitFactor = 1.1;            ///< > 0; trips above factor * qdMax
  std::uint32_t minUsableMarkers = 10;         ///< <= 64
  std::uint16_t jointLimitDebounceTicks = 2;   ///< >= 1 (1: trip on the first sample)
  std::uint16_t velocityDebounceTicks = 3;     ///< >= 1
  std::uint16_t ftSaturatedDebounceTicks = 2;  ///< >= 1
  std::uint16_t ftSilentDebounceTicks = 5;     ///< >= 1 (10 ms)
  std::uint16_t markerDebounceTicks = 25;      ///< >= 1 (50 ms, five mocap frames)
};

/// nullptr if `config` is valid, else a static text naming the bad field. Not needed on the RT
/// path (call it when loading the configuration), but real-time safe.
const char* validate(const MonitorConfig& config) noexcept;

enum class AlarmCode : std::uint8_t {
  DriveFault,
  DriveEmcy,
  HeartbeatLost,
  StaleFeedback,
  FtSaturated,
  FtSilent,
  MocapDegraded,
  MocapLost,
  MarkersExcluded,
  TooFewMarkers,
  LoopOverrun,
  DampingStale,
  JointNearLimit,
  JointBeyondLimit,
  JointOverspeed,
  InvalidFeedback,
};
inline constexpr std::size_t kAlarmCodeCount = 16;
const char* toString(AlarmCode code) noexcept;

/// One raised alarm.
struct Alarm {
  AlarmCode code = AlarmCode::DriveFault;
  Reaction reaction = Reaction::None;
  /// Which drives / wrists / joints / markers (bit i = index i); 0 where not applicable.
  std::uint64_t mask = 0;
};

/// The fixed-size set of alarms raised in one tick (at most one per code).
class Alarms {
 public:
  /// Raises `code` (merging the mask and keeping the worse reaction if already raised).
  void raise(AlarmCode code, Reaction reaction, std::uint64_t mask = 0) noexcept;
  bool any() const noexcept { return raised_ != 0; }
  bool has(AlarmCode code) const noexcept { return (raised_ & bit(code)) != 0; }
  std::size_t count() const noexcept;
  /// The alarm for `code`; meaningful if has(code) (else reaction None).
  const Alarm& get(AlarmCode code) const noexcept {
    return byCode_[static_cast<std::size_t>(code)];
  }
  /// The worst reaction raised (None if none) and the first code raising it.
  Reaction worst() const noexcept;
  AlarmCode worstCode() const noexcept;
  /// Bit c set = AlarmCode c raised.
  std::uint32_t raisedMask() const noexcept { return raised_; }

 private:
  static constexpr std::uint32_t bit(AlarmCode c) noexcept {
    return 1U << static_cast<unsigned>(c);
  }
  std::array<Alarm, kAlarmCodeCount> byCode_{};
  std::uint32_t raised_ = 0;
};

/// Debounce counters (consecutive ticks a condition held). Zero-initialized; reset() when the
/// loop (re)starts.
struct MonitorState {
  std::array<std::uint16_t, kMaxJoints> beyondLimit{};
  std::array<std::uint16_t, kMaxJoints> overspeed{};
  std::array<std::uint16_t, kWristCount> ftSaturated{};
  std::array<std::uint16_t, kWristCount> ftSilent{};
  std::uint16_t tooFewMarkers = 0;
  void reset() noexcept { *this = MonitorState{}; }
};

/// Evaluates every monitor of the table above for one tick and updates the debounce state.
/// `config` must be valid (validate()). Real-time safe: noexcept, no allocation.
Alarms evaluateMonitors(const MonitorConfig& config, const MonitorInputs& inputs,
                        MonitorState& state) noexcept;

/// Guards::alarmsClear: nothing at SafeStop or worse.
inline bool alarmsClear(const Alarms& a) noexcept {
  return !atLeast(a.worst(), Reaction::SafeStop);
}
/// Guards::faultsCleared: nothing at Fault (drive faults are acknowledged by the shell's
/// fault-reset in the Fault state, after which DriveFault clears).
inline bool faultsCleared(const Alarms& a) noexcept {
  return !atLeast(a.worst(), Reaction::Fault);
}
/// The event the daemon hands the supervisor for this tick's worst alarm.
inline Event alarmEvent(const Alarms& a) noexcept {
  return Event::alarm(a.worst(), static_cast<std::uint8_t>(a.worstCode()));
}

}  // namespace mimetic::firmware::supervisor
