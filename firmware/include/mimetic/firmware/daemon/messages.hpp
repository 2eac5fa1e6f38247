#pragma once
// What the firmware's threads hand each other (rt/spsc_ring.hpp, rt/latest_value.hpp): plain,
// fixed-size, trivially copyable values, so a hand-over is a copy and never an allocation.
//
//   loop -> damping thread   DampingRequest   (latest value, every 50 ms)
//   damping thread -> loop   DampingResult    (latest value)
//   loop -> symbolic layer   hal::MocapFrame  (SPSC ring, every accepted frame)
//   symbolic layer -> loop   Decision         (latest value)
//   shell -> loop            OperatorRequest  (SPSC ring)
//   loop -> shell, summary   Telemetry        (latest value, every tick)
//   loop -> recorder         RecorderItem     (SPSC ring, Teaching: demonstration_recorder.hpp)

#include <array>
#include <cstdint>
#include <string_view>

#include "mimetic/control/control_types.hpp"
#include "mimetic/firmware/supervisor/supervisor_types.hpp"

namespace mimetic::firmware::daemon {

inline constexpr int kMaxJoints = 64;
inline constexpr int kMaxMarkers = 64;
inline constexpr int kMaxDrivesTelemetry = 32;

/// The gains the operator may set from the shell (`gains set NAME VALUE`), what the loop changes
/// for each, and their units. The config's `gains:` list gives their bounds and start values.
enum class GainId : std::uint8_t {
  HandSpring,   ///< the hand spring of sec. 5.2 (MarkerController::setHandSpringStiffness)
  WristSpring,  ///< the wrist spring (MarkerController::setWristSpringStiffness)
  ForceLimit,   ///< the contact force limit (LoopOptions::forceLimitN)
  DampingRatio  ///< zeta of the 50 ms damping design (sec. 3.1)
};
struct GainName {
  GainId id;
  std::string_view name, unit;
};
inline constexpr std::array<GainName, 4> kGainNames{{
    {GainId::HandSpring, "hand_spring_n_per_m", "N/m"},
    {GainId::WristSpring, "wrist_spring_n_per_m", "N/m"},
    {GainId::ForceLimit, "force_limit_n", "N"},
    {GainId::DampingRatio, "damping_ratio", "1"},
}};

/// The posture the damping thread designs D for (sec. 3.1): the marker controller's state.
struct DampingRequest {
  std::uint64_t stamp = 0;  ///< the tick it was taken at
  int nq = 0;
  std::array<double, kMaxJoints> q{};
  std::array<double, 3> baseP{};
  std::array<double, 9> baseR{};  ///< column-major
  int markers = 0;
  std::array<std::uint8_t, kMaxMarkers> visible{};
  double zeta = 0.0;  ///< damping ratio to design with (the operator's gain); 0: the thread's own
};

/// D for the marker controller, as plain numbers (column-major, n x n).
struct DampingResult {
  std::uint64_t stamp = 0;  ///< the request's tick
  int n = 0;
  std::array<double, static_cast<std::size_t>(kMaxControlDofs) * kMaxControlDofs> D{};
};

/// The symbolic layer's latest decision (interaction_tracker.hpp's StrategyDecision, flat).
struct Decision {
  enum class Kind : std::uint8_t { Rest, Pending, Act, Unknown };
  Kind kind = Kind::Rest;
  int interaction = -1;   ///< index in the interaction library
  int robotLabel = -1;    ///< the robot's motion primitive (interactionMotions() order)
  int partnerLabel = -1;  ///< the partner's latest recognized primitive (-2 unknown, -1 none)
  std::uint8_t correspondence = 0;
  double margin = 0.0;
  std::uint64_t decisionId = 0;     ///< increments with every new Act decision
  std::int64_t decidedAtNs = 0;     ///< mocap capture time of the frame that decided
  std::int64_t partnerStartNs = 0;  ///< capture time where the decided segment began
};

/// An operator's request from the shell (or the simulated operator of --sim).
struct OperatorRequest {
  enum class Kind : std::uint8_t { Mode, Estop, Reset, SetGain, RecordStart, RecordStop };
  Kind kind = Kind::Mode;
  supervisor::EventType modeEvent = supervisor::EventType::RequestIdle;  ///< Kind::Mode
  GainId gain = GainId::HandSpring;                                      ///< Kind::SetGain
  double value = 0.0;                                                    ///< Kind::SetGain
  bool armed = false;  ///< the shell was armed when it was sent
};

/// What the loop shows the shell and the summary, refreshed every tick.
struct Telemetry {
  std::uint64_t tick = 0;
  std::int64_t nowNs = 0;
  supervisor::State state = supervisor::State::Boot;
  std::uint32_t alarms = 0;  ///< Alarms::raisedMask()
  int drives = 0;
  std::array<double, kMaxDrivesTelemetry> q{}, target{};
  std::array<std::uint16_t, kMaxDrivesTelemetry> faultBits{};
  std::array<std::array<double, 6>, 2> wrench{};  ///< right, left (sensor frame)
  std::uint64_t mocapFrames = 0;
  double mocapAgeMs = 0.0;
  std::uint32_t markersUsable = 0;
  double dampingAgeMs = 0.0;
  int playing = -1;               ///< the robot primitive being performed, -1 none
  double playTime = 0.0;          ///< [s] into it
  std::array<double, 2> delta{};  ///< hand-spring weights
  double contactForce = 0.0;      ///< |F| on the sensors beyond the hands' weight [N]
  std::uint64_t overruns = 0;
  bool recording = false;            ///< Teaching: frames go to the demonstration recorder
  std::uint64_t recordedFrames = 0;  ///< handed to the recorder since start
  std::uint64_t recorderDrops = 0;   ///< frames the recorder's full ring refused
  bool imitating = false;            ///< Imitation/Teaching: the person-to-robot map is calibrated
};

}  // namespace mimetic::firmware::daemon
