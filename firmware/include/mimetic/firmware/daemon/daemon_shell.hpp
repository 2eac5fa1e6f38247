#pragma once
// The serial shell's view of the running firmware (shell/backend.hpp): reports from the loop's
// telemetry snapshot, actions as operator requests queued for the loop. Never blocks the loop:
// it only reads a lock-free mailbox and pushes into a lock-free ring. Not real-time code.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mimetic/firmware/daemon/daemon_config.hpp"
#include "mimetic/firmware/daemon/demonstration_recorder.hpp"
#include "mimetic/firmware/daemon/firmware_loop.hpp"
#include "mimetic/firmware/shell/backend.hpp"

namespace mimetic::firmware::daemon {

/// What the shell may show besides the telemetry (filled by the daemon at configure time).
struct ShellContext {
  const hal::bus::CanConfig* can = nullptr;
  const mocap::MarkerSet* markers = nullptr;
  std::vector<std::string> primitives;    ///< motion primitive names (interactionMotions order)
  std::vector<std::string> interactions;  ///< interaction names
  std::vector<GainSpec> gains;
  /// The loop thread's statistics, summarized by the daemon on request (non-RT side).
  std::function<std::string()> loopReport;
  /// Teaching's demonstrations; none: `record` is refused. The shell thread is its status reader.
  DemonstrationRecorder* recorder = nullptr;
};

class DaemonShellBackend final : public shell::ShellBackend {
 public:
  DaemonShellBackend(rt::LatestValue<Telemetry>& telemetry, RequestRing& requests,
                     rt::LatestValue<Decision>* decisions, ShellContext context);

  void describe(shell::Topic topic, std::string& out) override;
  void gains(std::vector<shell::GainInfo>& out) override;
  shell::ActionResult setGain(std::string_view name, double value) override;
  shell::ActionResult setMode(shell::Mode mode) override;
  shell::ActionResult estop() override;
  shell::ActionResult reset() override;
  shell::ActionResult recordStart() override;
  shell::ActionResult recordStop() override;

  /// Current gain values (the shell thread writes them; the daemon reads).
  std::vector<double> gainValues() const;

 private:
  shell::ActionResult push(const OperatorRequest& r, const char* what);
  const Telemetry& latest();
  void describeRecorder(const Telemetry& t, std::string& out);

  rt::LatestValue<Telemetry>& telemetry_;
  RequestRing& requests_;
  ShellContext context_;
  Telemetry snapshot_;
  std::uint64_t seq_ = 0;
  std::unique_ptr<std::atomic<double>[]> values_;  // the shell writes, the daemon reads
};

}  // namespace mimetic::firmware::daemon
