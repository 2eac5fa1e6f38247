#pragma once
// mimeticd's lifecycle (design card): configure (load the robot, CAN, marker and daemon
// configuration; load or train the motion primitives; learn the interaction primitives by active
// involvement; build the robot's primitive references), set the process up for real time, boot
// and configure the drives, then run the 2 ms loop, the 50 ms damping thread, the symbolic
// layer, the shell and the black-box writer until the duration ends or a signal arrives, and
// report the session. With --sim the robot's CAN devices are emulated in-process and a
// simulated partner meets the robot (simulation.hpp).

#include <atomic>
#include <cstdint>
#include <string>

#include "mimetic/firmware/daemon/daemon_config.hpp"

namespace mimetic::firmware::daemon {

struct RunOptions {
  bool sim = false;        ///< in-process plant and simulated partner
  double durationS = 0.0;  ///< [s] of the session; 0: until a signal
  unsigned seed = 1;       ///< the simulated partner
  std::string outDir;      ///< summary, CSV and plots; "" none
  bool verbose = false;
};

/// Everything one session measured (printed and written as summary.txt).
struct SessionReport {
  int interactions = 0;         ///< the partner's completed interactions
  int decided = 0;              ///< ... the robot answered (any primitive)
  int answeredRight = 0;        ///< ... with the cooperative answer (interaction recognized)
  int motionRight = 0;          ///< ... whose motion primitive the symbolic layer recognized
  int contactInteractions = 0;  ///< answered right with an expected contact
  int contacts = 0;             ///< ... where a wrist felt the partner (the firmware's view)
  int worldContacts = -1;       ///< ... where the palms touched in the simulated world (-1: none)
  double peakForceMax = 0.0;    ///< [N] over all
  /// [N] the simulated world's peak contact force (stiffness x deepest penetration) over the
  /// cooperative answers, and in how many of them it exceeded the force limit (-1: no world).
  double worldPeakForceMax = 0.0;
  int worldOverLimit = -1;
  bool forceWithinLimit = true;
  double closestPalmMedian = 0.0;        ///< [m]
  double decisionLatencyMedianMs = 0.0;  ///< partner's motion onset -> decision (capture time)
  double handoverLatencyMaxMs = 0.0;     ///< decision frame's capture -> the loop acting on it
  double symbolicCpuPerFrameUs = 0.0;    ///< the symbolic layer's CPU per mocap frame
  std::string loopLatency, loopCompute;  ///< histogram summaries
  std::uint64_t ticks = 0, overruns = 0, staleDampingTicks = 0;
  std::string finalState;
};

/// Runs a session; returns the process exit status (0: the session ran and ended normally).
/// Throws ConfigError and std::runtime_error on configuration problems (main prints them).
int runDaemon(const DaemonConfig& config, const RunOptions& options, SessionReport* report,
              const std::atomic<bool>* stopRequested);

}  // namespace mimetic::firmware::daemon
