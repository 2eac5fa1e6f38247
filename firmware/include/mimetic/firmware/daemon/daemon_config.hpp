#pragma once
// The configuration of the firmware daemon mimeticd (schema `mimetic-daemon/1`): which robot,
// CAN and marker files to load, where state lives, the serial shell, the mocap stream, the
// real-time loop, the supervisor's monitor thresholds, homing, contact, the black-box recorder
// and the operator-settable gains. The schema is declared once, in daemon_config.cpp (key, type,
// unit, bounds, description; defaults are the member initializers below); config/mimeticd.yaml
// is the development config and documents every key. Loading refuses unknown keys, wrong types
// and out-of-range values with a mimetic::ConfigError naming the file, line, key path and the
// expected form, e.g.
//   config/mimeticd.yaml:12:3: loop.period_ms: expected a number in [0.5, 10], got 0
// Nothing here is real-time safe: configure time only. The result is immutable afterwards
// (STYLE.md practice 2); the daemon maps it onto rt::RtSetup, shell::SerialConfig,
// shell::ShellConfig and supervisor::MonitorConfig.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mimetic/firmware/rt/rt_setup.hpp"

namespace mimetic::firmware::daemon {

/// The value of the required `schema:` key.
inline constexpr const char* kDaemonSchema = "mimetic-daemon/1";

/// The serial diagnostics shell (firmware/shell).
struct ShellSection {
  std::string device;        ///< serial device, e.g. "/dev/ttyS1"; "" opens a pty instead
  std::string symlink;       ///< pty only: symlink published to the pty slave; "" none
  int baud = 115200;         ///< [bit/s] of `device`: a standard rate 9600 ... 4000000
  double armSeconds = 30.0;  ///< [s] 1..600: how long `arm` allows robot-moving commands
};

/// The rigid transform from the mocap (lab) frame to the robot's world frame: a rotation about
/// the vertical axis, then a translation. Default: identity.
struct LabToRobot {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  ///< [m] lab origin in the robot frame
  double yawDeg = 0.0;  ///< [deg] -180..180: rotation of the lab frame about z
};

/// The marker stream received over UDP.
struct MocapSection {
  std::uint16_t port = 7001;                ///< UDP port 1..65535
  std::string bind = "0.0.0.0";             ///< IPv4 address to bind (dotted quad); 0.0.0.0 = all
  std::vector<std::string> allowedSources;  ///< dotted-quad senders accepted; empty = any
  LabToRobot labToRobot;
};

/// The 2 ms loop and the process setup (STYLE.md practice 5), mapped onto rt::RtSetup.
struct LoopSection {
  double periodMs = 2.0;  ///< [ms] 0.5..10: control period
  /// [ms] 0..10, < periodMs: the loop wakes this far past multiples of its period on the
  /// monotonic clock. Linux puts its scheduler tick on multiples of the tick period (1, 4 or
  /// 10 ms), so with a 1 or 2 ms period 0.5 keeps the tick's interrupt half a millisecond from
  /// the loop's wake-up and compute (measured on the 2-core VM, 40 s sessions: wake-up p99
  /// 41 us at phase 0 and 0.02 ms, 37-38 us at 0.55 ms; p99.9 87 against 59-61 us).
  double phaseMs = 0.5;
  int rtPriority = 80;  ///< SCHED_FIFO priority 0..99 of the loop thread; 0: no SCHED_FIFO
  /// CPU 0..1023 the loop thread is pinned to; -1: not pinned. CPU 1 by default: the loop
  /// owns the second core of the 2-core development machine and of the robot's controller.
  int rtCpu = 1;
  /// With rt_cpu >= 0: the daemon's other threads stay off that CPU (rt::reserveCpuForLoop).
  bool reserveRtCpu = true;
  /// With rt_cpu >= 0: a SCHED_IDLE spinner keeps that CPU from idling (rt::CpuKeeper).
  bool keepCpuAwake = true;
  /// With keep_cpu_awake: the spinner maps the interruptions it sees over the loop's period and
  /// moves the loop's phase away from any that come near its wake-up (rt::InterferenceMap).
  bool dodgeInterference = true;
  bool lockMemory = true;               ///< mlockall(MCL_CURRENT | MCL_FUTURE) at start
  std::uint32_t overrunFaultAfter = 5;  ///< [cycles] 1..1000 consecutive overruns that fault
  /// Whether a failed setup step stops the daemon (fatal: the robot) or only warns.
  rt::SetupFailurePolicy setupFailure = rt::SetupFailurePolicy::kWarning;
};

/// The damping design that runs beside the loop (control/marker_damping).
struct DampingSection {
  double periodMs = 50.0;  ///< [ms] 10..500: period of the damping design
  double staleMs = 150.0;  ///< [ms] 20..5000, > periodMs: a design older than this is stale
};

/// Supervisor monitor thresholds (mapped onto supervisor::MonitorConfig by the daemon).
struct MonitorsSection {
  double mocapDegradedMs = 30.0;          ///< [ms] 1..1000: no mocap frame for this long = degraded
  double mocapLostMs = 200.0;             ///< [ms] 1..10000, >= mocapDegradedMs: mocap lost
  std::uint16_t staleFeedbackCycles = 3;  ///< [cycles] 1..1000 without fresh drive feedback
  double jointLimitMarginRad = 0.05;      ///< [rad] 0..0.5: near-limit margin
  double velocityLimitFactor = 1.1;       ///< 0.5..3: overspeed above factor * URDF limit
  std::uint32_t minUsableMarkers = 10;    ///< 0..64: fewer usable markers is an alarm
};

/// Homing at start (control/homing).
struct HomingSection {
  double speedFraction = 0.25;  ///< (0, 1]: fraction of each joint's URDF velocity limit
  double minSeconds = 1.0;      ///< [s] 0..60: shortest homing motion
};

/// Contact handling (sec. 6.4 of the paper): the hand-to-marker distance d switches between
/// free motion and contact.
struct ContactSection {
  double forceLimitN = 50.0;  ///< [N] 1..200: wrist force limit in contact
  double dMinM = 0.20;        ///< [m] 0.01..2, < dFreeM: full contact below this distance
  double dFreeM = 0.35;       ///< [m] 0.01..2: free motion above this distance
};

/// The black-box recorder (STYLE.md practice 7).
struct RecorderSection {
  double seconds = 5.0;   ///< [s] 1..60: length of the ring of state and commands
  std::string directory;  ///< where dumps go; after loading never empty (default
                          ///< "<state_dir>/recordings")
  /// Teaching's demonstrations (demonstration_recorder.hpp); after loading never empty
  /// (default "<state_dir>/demonstrations").
  std::string demonstrations;
  double demonstrationSeconds = 120.0;  ///< [s] 1..3600: a longer demonstration is cut
};

/// One gain the operator may set from the shell, with its bounds.
struct GainSpec {
  std::string name;           ///< identifier [a-z][a-z0-9_]*, unique in the list
  std::string unit;           ///< e.g. "N/m"; "1" for dimensionless
  double min = 0.0;           ///< [unit] lower bound, <= defaultValue
  double max = 0.0;           ///< [unit] upper bound, >= defaultValue
  double defaultValue = 0.0;  ///< [unit] value at start
};

/// The list used when the file has no `gains:` key.
std::vector<GainSpec> defaultGains();

/// The whole daemon configuration. Paths are absolute and normalized after loading (relative
/// ones in the file are resolved against the config file's folder).
struct DaemonConfig {
  std::string file;      ///< the config file this was loaded from, as given
  std::string robot;     ///< robot YAML (schema mimetic-robot/1)
  std::string can;       ///< CAN buses and devices (schema mimetic-can/1)
  std::string markers;   ///< human marker set (schema mimetic-markers/1)
  std::string stateDir;  ///< trained models and recordings; created by the daemon at start
  ShellSection shell;
  MocapSection mocap;
  LoopSection loop;
  DampingSection damping;
  MonitorsSection monitors;
  HomingSection homing;
  ContactSection contact;
  RecorderSection recorder;
  std::vector<GainSpec> gains = defaultGains();
};

struct LoadOptions {
  /// Refuse a config whose robot, can or markers file does not exist. Off only to parse a
  /// config written for another machine (e.g. the installed one, whose /etc paths are absent).
  bool checkFilesExist = true;
};

/// Loads and validates `path`. Throws mimetic::ConfigError (file:line:col: key.path: expected
/// form, got value) on a syntax error, a wrong or missing schema, a missing required key, an
/// unknown key (listing the allowed ones), a wrong type, an out-of-range value, an
/// inconsistent pair (naming both keys) or, with options.checkFilesExist, a missing file.
DaemonConfig loadDaemonConfig(const std::string& path, const LoadOptions& options = {});

/// A multi-line, human-readable summary, one `key.path = value unit  (description)` line per
/// setting, as printed by `mimeticd --check-config`.
std::string describe(const DaemonConfig& config);

}  // namespace mimetic::firmware::daemon
