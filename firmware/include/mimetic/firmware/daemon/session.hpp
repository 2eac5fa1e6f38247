#pragma once
// What a mimeticd session is made of and what it reports, shared by the real-time daemon
// (daemon.cpp) and the virtual-time experiment (virtual_session.hpp): the models it loads or
// learns at configure time, the loop's options from the configuration, the black box's rows, and
// the session report scored against the simulated partner's own account of what it did.
// Not real-time code.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mimetic/firmware/daemon/daemon.hpp"
#include "mimetic/firmware/daemon/daemon_config.hpp"
#include "mimetic/firmware/daemon/firmware_loop.hpp"
#include "mimetic/firmware/daemon/simulation.hpp"
#include "mimetic/firmware/daemon/symbolic_layer.hpp"
#include "mimetic/firmware/rt/cpu_keeper.hpp"
#include "mimetic/firmware/rt/rt_setup.hpp"
#include "mimetic/learning/interaction/active_involvement.hpp"

namespace mimetic::firmware::daemon {

/// Everything configure time builds (immutable afterwards; the loop keeps references).
struct SessionModels {
  RobotModel robot;
  hal::bus::CanConfig can;
  mocap::MarkerSet markers;
  interaction::MotionPrimitiveLibrary motions;
  interaction::ActiveInvolvementData involvement;
  interaction::InteractionLibrary interactions;
  PrimitiveReferences references;
};

/// Loads the robot, CAN and marker files, loads the motion primitives from the state folder
/// (trains and saves them the first time), learns the interaction primitives by active
/// involvement and builds the robot's primitive references. Logs each step on stdout.
std::unique_ptr<SessionModels> loadSessionModels(const DaemonConfig& config);

/// The threads' exchanges (lock-free, fixed capacity), allocated once in one piece.
struct Exchanges {
  MocapRing toSymbolic;
  rt::LatestValue<Decision> decisions;
  rt::LatestValue<DampingRequest> dampingRequests;
  rt::LatestValue<DampingResult> dampingResults;
  RequestRing requests;
  rt::LatestValue<Telemetry> telemetry;        ///< the shell's reader
  rt::LatestValue<Telemetry> telemetryMirror;  ///< the session's reader
  LoopBlackBox blackBox;
  RecorderRing toRecorder;                       ///< Teaching's demonstrations
  rt::LatestValue<hal::MocapFrame> mocapFrames;  ///< the mocap thread's (real time only)
};

/// The loop's view of them.
LoopParts loopParts(const SessionModels& models, hal::RobotIo& io, hal::MocapReceiver* mocap,
                    Exchanges& x);

/// One line of the daemon's log on stdout, printf-style.
__attribute__((format(printf, 1, 2))) void say(const char* fmt, ...);

LoopOptions loopOptionsOf(const DaemonConfig& config);
rt::RtSetup rtSetupOf(const DaemonConfig& config);
std::string blackBoxColumns();
void formatRecord(std::string& out, const LoopRecord& record);

/// What a finished session leaves behind, for reportSession().
struct SessionRecord {
  const DaemonConfig& config;
  const SessionModels& models;
  const FirmwareLoop& loop;
  const SymbolicStats& symbolic;
  const SimulatedPartner* partner = nullptr;  ///< null without the simulated partner
  const SimulatedRobot* sim = nullptr;
  const std::vector<Telemetry>& series;  ///< 100 Hz samples of the loop's telemetry
  const rt::LoopStats* stats = nullptr;  ///< null in virtual time
  std::uint64_t ticks = 0;
  std::int64_t startNs = 0;
  double durationS = 0.0;
  bool verbose = false;
  std::string outDir;  ///< summary.txt, interactions.csv, session.csv, session.png; "" none
  /// What the platform took from the loop's CPU while the loop slept (the CPU keeper's view);
  /// not reported when null or when no keeper ran (watched for 0 s).
  const rt::StolenTime* stolen = nullptr;
  /// The loop's phase moves away from interruptions (loop.dodge_interference); null: none made.
  const rt::PhaseMoves* phaseMoves = nullptr;
  /// The simulated world's thread (real-time --sim, world_thread.hpp); null when the world
  /// stepped inside the tick.
  const rt::LoopStats* world = nullptr;
};

/// Scores the session (the partner's interactions against the robot's answers), prints the
/// summary and writes the files.
SessionReport reportSession(const SessionRecord& s);

}  // namespace mimetic::firmware::daemon
