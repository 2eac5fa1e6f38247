#pragma once
// The experiment of sec. 6.4 in simulation, in virtual time (`mimetic experiment interaction`):
// the same firmware loop, symbolic layer, damping design, simulated robot and simulated partner
// as `mimeticd --sim`, run in lock-step on a virtual clock as fast as the machine allows (the
// paper's 17 minutes in about a minute), deterministic for a seed. Loop latency is not measured
// (no real time passes); everything else is reported as by the daemon. With a plant control
// socket the same session runs against an external mimetic-plant over SocketCAN
// (`mimeticd --sim --plant SOCKET`, the HIL test): the drives boot on real time, then each tick
// waits for the plant's answers.

#include <string>

#include "mimetic/firmware/daemon/daemon.hpp"
#include "mimetic/firmware/daemon/daemon_config.hpp"

namespace mimetic::firmware::daemon {

struct VirtualSessionOptions {
  double minutes = 17.0;  ///< of simulated time
  unsigned seed = 1;      ///< the partner
  /// Short-cut connections: the partner chains interactions without returning home.
  bool shortcuts = false;
  std::string outDir;  ///< summary.txt, interactions.csv, session.csv, session.png; "" none
  bool verbose = false;
  /// Hardware-in-loop: the robot is a mimetic-plant process on the configuration's SocketCAN
  /// interfaces with its control socket here (plant_process_world.hpp); "": the in-process
  /// simulated robot.
  std::string plantControl;
  /// Every tick starts with cold caches and TLB (rt::ColdCacheClock): the firmware compute
  /// reported is then the worst case that noise makes of a tick, reproducible from run to run.
  bool coldTicks = false;
};

/// Runs the session; throws as runDaemon does on configuration problems.
SessionReport runVirtualSession(const DaemonConfig& config, const VirtualSessionOptions& options);

}  // namespace mimetic::firmware::daemon
