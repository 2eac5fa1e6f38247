#pragma once
// What the serial diagnostics shell needs from the firmware (issue 9). The shell runs in a
// non-real-time thread; a backend implementation reads the snapshots the 2 ms loop publishes and
// posts requests the loop picks up, so no call here may wait on the loop. The daemon owns that
// plumbing; tests use a fake. None of these calls is real-time safe (they fill strings).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mimetic::firmware::shell {

/// The information commands, one per topic, named exactly as typed.
enum class Topic {
  Status,      ///< `status`: one-screen summary (the shell prefixes version and arming)
  State,       ///< `state`: supervisor state and mode
  Joints,      ///< `joints`: positions [rad], velocities [rad/s], torques [N·m]
  Markers,     ///< `markers`: mocap markers and their age
  Ft,          ///< `ft`: force/torque sensors [N, N·m]
  Bus,         ///< `bus`: bus statistics (frames, errors, latencies)
  Faults,      ///< `faults`: active and recent faults
  Loop,        ///< `loop`: 2 ms loop latency and compute-time histograms
  Primitives,  ///< `primitives`: learned motion primitives
  Recognize,   ///< `recognize`: online recognition result
};

/// The command name of a topic ("status", "ft", ...). Static storage; never allocates.
std::string_view topicName(Topic topic) noexcept;

/// The modes `mode` may request, named exactly as typed.
enum class Mode { Imitation, Interaction, Teaching, Idle };

/// "imitation", "interaction", "teaching" or "idle". Static storage; never allocates.
std::string_view modeName(Mode mode) noexcept;

/// The outcome of an action: ok (with an optional one-line note) or a one-line reason it was
/// refused. The shell flattens line breaks in `message` so a reply stays one line.
struct ActionResult {
  bool ok = true;
  std::string message;

  static ActionResult success(std::string note = {}) { return {true, std::move(note)}; }
  static ActionResult failure(std::string reason) { return {false, std::move(reason)}; }
};

/// One row of the gain table: bounds come from the configuration schema (inclusive).
struct GainInfo {
  std::string name;      ///< as typed in `gains set NAME VALUE`, e.g. "kp_hip_pitch"
  std::string unit;      ///< e.g. "N·m/rad"
  double min = 0.0;      ///< lowest accepted value, in `unit`
  double max = 0.0;      ///< highest accepted value, in `unit`
  double current = 0.0;  ///< value in use, in `unit`
};

/// The firmware side of the shell. Called from the shell thread only (never concurrently).
/// Exceptions thrown by an implementation are caught by the shell and reported as one error line.
class ShellBackend {
 public:
  virtual ~ShellBackend() = default;

  /// Appends a human-readable report for `topic` to `out` (lines end in '\n'; the shell adds a
  /// final one if missing). `out` is empty on entry.
  virtual void describe(Topic topic, std::string& out) = 0;

  /// Replaces `out` with the gain table (name, unit, bounds, current value).
  virtual void gains(std::vector<GainInfo>& out) = 0;
  /// Requests gain `name` = `value`. The shell has already checked the name is in the table and
  /// `value` is finite and within [min, max]; the backend may still refuse.
  virtual ActionResult setGain(std::string_view name, double value) = 0;

  /// Requests a mode change (the supervisor decides whether it is allowed).
  virtual ActionResult setMode(Mode mode) = 0;
  /// Emergency stop. Never needs arming; must not be refused for lack of it.
  virtual ActionResult estop() = 0;
  /// Clears latched faults / leaves the stopped state.
  virtual ActionResult reset() = 0;
  /// Starts recording a demonstration.
  virtual ActionResult recordStart() = 0;
  /// Stops recording.
  virtual ActionResult recordStop() = 0;

 protected:
  ShellBackend() = default;
  ShellBackend(const ShellBackend&) = default;
  ShellBackend& operator=(const ShellBackend&) = default;
};

}  // namespace mimetic::firmware::shell
