#include "mimetic/firmware/daemon/daemon.hpp"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "mimetic/firmware/build_info.hpp"
#include "mimetic/firmware/daemon/daemon_shell.hpp"
#include "mimetic/firmware/daemon/damping_worker.hpp"
#include "mimetic/firmware/daemon/mocap_thread.hpp"
#include "mimetic/firmware/daemon/session.hpp"
#include "mimetic/firmware/daemon/simulation.hpp"
#include "mimetic/firmware/daemon/symbolic_layer.hpp"
#include "mimetic/firmware/daemon/world_thread.hpp"
#include "mimetic/firmware/rt/atomic_file.hpp"
#include "mimetic/firmware/rt/cpu_keeper.hpp"
#include "mimetic/firmware/rt/tick_clock.hpp"
#include "mimetic/firmware/shell/shell.hpp"
#include "mimetic/firmware/shell/shell_server.hpp"
#include "mimetic/learning/contact/high_five.hpp"
#include "mimetic/learning/interaction/active_involvement.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "plot.hpp"

namespace mimetic::firmware::daemon {

namespace {

namespace fs = std::filesystem;
using mocap::Motion;

}  // namespace
int runDaemon(const DaemonConfig& config, const RunOptions& run, SessionReport* report,
              const std::atomic<bool>* stopRequested) {
  say("mimeticd %s: %s%s", version(), config.file.c_str(),
      run.sim ? " (simulated robot and partner)" : "");
  const std::unique_ptr<SessionModels> models = loadSessionModels(config);
  const RobotModel& robot = models->robot;
  const hal::bus::CanConfig& can = models->can;
  const mocap::MarkerSet& markers = models->markers;
  const interaction::MotionPrimitiveLibrary& motions = models->motions;
  const interaction::InteractionLibrary& interactions = models->interactions;
  const PrimitiveReferences& references = models->references;

  const rt::RtSetup rtSetup = rtSetupOf(config);
  const rt::SetupReport processReport = rt::setupProcess(rtSetup);
  if (!processReport.allSucceeded()) say("real-time setup: %s", processReport.describe().c_str());
  if (processReport.fatal()) return 3;

  std::unique_ptr<SimulatedRobot> sim;
  hal::ChannelFactory channels = hal::socketCanChannels();
  if (run.sim) {
    sim = std::make_unique<SimulatedRobot>(can, robot);
    channels = sim->masterChannels();
  }
  hal::RobotIo io(can, channels);
  hal::canopen::BootClock clock = hal::canopen::systemBootClock();
  if (sim) {
    clock.idle = [&] {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      sim->plant().poll(static_cast<std::uint64_t>(rt::MonotonicClock{}.nowNs()));
    };
  }
  clock.log = [&](const std::string& s) {
    if (run.verbose) say("boot: %s", s.c_str());
  };
  io.configure(clock);
  say("drives configured: %zu drives on %zu buses, %zu wrist sensors", io.driveCount(),
      io.busCount(), io.sensorCount());

  hal::MocapReceiverConfig mc;
  mc.bindAddress = run.sim ? "127.0.0.1" : config.mocap.bind;
  mc.port = run.sim ? 0 : config.mocap.port;
  mc.allowedSources = config.mocap.allowedSources;
  mc.limits.markerIds = static_cast<std::uint16_t>(markers.markers.size());
  hal::MocapReceiver mocap(mc);

  // ---- the threads' exchanges (lock-free, fixed capacity) ----
  const auto x = std::make_unique<Exchanges>();
  auto* toSymbolic = &x->toSymbolic;
  auto* decisions = &x->decisions;
  auto* dampingRequests = &x->dampingRequests;
  auto* dampingResults = &x->dampingResults;
  auto* requests = &x->requests;
  auto* telemetry = &x->telemetry;
  auto* blackBox = &x->blackBox;
  auto* telemetryMirror = &x->telemetryMirror;
  LoopParts parts = loopParts(*models, io, &mocap, *x);
  parts.mocapFeed = &x->mocapFrames;  // the receive thread's frames: the tick makes no recv
  MocapThread mocapThread(mocap, x->mocapFrames);
  FirmwareLoop loop(parts, loopOptionsOf(config));
  loop.setPrimitivesReady(true);
  loop.bootDone(true);

  DampingWorker damping(loop.markerController(), *dampingRequests, *dampingResults,
                        config.damping.periodMs * 1e-3);
  SymbolicLayer symbolic(markers, motions, interactions, *toSymbolic, *decisions);
  rt::BlackBoxFileOptions bbo;
  bbo.directory = config.recorder.directory;
  bbo.columns = blackBoxColumns();
  bbo.reasonName = [](std::uint32_t s) {
    return std::string(supervisor::toString(static_cast<supervisor::State>(s)));
  };
  rt::BlackBoxWriter<LoopRecord, kBlackBoxRecords> blackBoxWriter(*blackBox, bbo, formatRecord);
  DemonstrationRecorderOptions ro;
  ro.directory = config.recorder.demonstrations;
  ro.maxSeconds = config.recorder.demonstrationSeconds;
  DemonstrationRecorder recorder(markers, x->toRecorder, ro);

  rt::PeriodicThread thread(loop, rtSetup);
  // The shell: its own thread, a pty or the configured serial device.
  ShellContext sc;
  sc.can = &can;
  sc.markers = &markers;
  for (Motion m : mocap::interactionMotions()) sc.primitives.emplace_back(mocap::motionName(m));
  sc.interactions = interactions.names();
  sc.gains = config.gains;
  sc.recorder = &recorder;
  sc.loopReport = [&] {
    return "ticks " + std::to_string(thread.ticksCompleted()) +
           " (histograms are reported when the session ends)\n";
  };
  DaemonShellBackend backend(*telemetry, *requests, decisions, sc);
  shell::ShellConfig shellConfig;
  shellConfig.armDuration =
      std::chrono::milliseconds(static_cast<long long>(config.shell.armSeconds * 1000.0));
  shell::Shell shell(backend, shellConfig);
  std::unique_ptr<shell::ShellServer> shellServer;
  try {
    shell::SerialConfig serial;
    serial.device = config.shell.device;
    serial.baud = config.shell.baud;
    serial.ptySymlink = config.shell.symlink;
    shellServer = std::make_unique<shell::ShellServer>(shell, shell::SerialPort::open(serial));
    say("shell on %s%s%s", shellServer->port().path().c_str(),
        shellServer->port().symlinkPath().empty() ? "" : " -> ",
        shellServer->port().symlinkPath().c_str());
  } catch (const std::exception& e) {
    say("shell unavailable: %s", e.what());
  }
  std::atomic<bool> shellRunning{shellServer != nullptr};
  std::thread shellThread([&] {
    while (shellRunning.load()) shellServer->serviceOnce(50);
  });

  mocapThread.start();
  damping.start();
  symbolic.start();
  recorder.start();
  // The simulated drives and sensors step in a thread of their own, half a period after the
  // loop on its CPU (world_thread.hpp): the tick's compute is the firmware's, as on the robot.
  // Both run on one grid from a common anchor, the world started first: however late either
  // thread starts on a loaded machine, the world is stepping before the loop's first tick
  // waits for the drives' answers, and their phases stay half a period apart. (Started after
  // the loop with a sleep between, a loaded machine once delayed the world past three ticks:
  // a StaleFeedback fault while configuring.)
  // On the grid of loop.phase_ms past multiples of the period, about five periods ahead.
  const auto phaseNs = static_cast<std::int64_t>(config.loop.phaseMs * 1e6);
  const std::int64_t anchor = rt::firstDeadlineOnGrid(
      phaseNs, rtSetup.periodNs, rt::MonotonicClock{}.nowNs() + 4 * rtSetup.periodNs);
  std::unique_ptr<WorldThread> world;
  if (sim) {
    world = std::make_unique<WorldThread>(*sim, worldSetupFor(rtSetup));
    const rt::SetupReport worldReport = world->start(anchor + rtSetup.periodNs / 2);
    if (!worldReport.allSucceeded()) say("world thread: %s", worldReport.describe().c_str());
  }
  const rt::SetupReport threadReport = thread.start(anchor);
  if (!threadReport.allSucceeded()) say("loop thread: %s", threadReport.describe().c_str());
  // Keeping the CPU awake is for latency, not a guarantee the loop needs: a refusal only warns,
  // whatever loop.setup_failure says.
  rt::CpuKeeper keeper;
  if (rtSetup.keepCpuAwake) {
    rt::KeeperOptions ko;
    ko.dodgeInterference = config.loop.dodgeInterference;
    const rt::StepReport kept =
        keeper.start(rtSetup.cpu, &thread, world ? &world->periodic() : nullptr, ko);
    if (kept.outcome == rt::StepOutcome::kFailed) say("warning: %s", kept.message.c_str());
  }
  std::unique_ptr<SimulatedPartner> partner;

  // ---- the session ----
  const std::int64_t start = rt::MonotonicClock{}.nowNs();
  const std::int64_t end =
      run.durationS > 0.0 ? start + static_cast<std::int64_t>(run.durationS * 1e9) : INT64_MAX;
  bool operatorAsked = false;
  std::vector<Telemetry> series;  // 100 Hz, for the plots
  series.reserve(static_cast<std::size_t>(std::min(run.durationS, 3600.0) * 100.0) + 16);
  Telemetry t;
  std::uint64_t seq = 0;
  while (rt::MonotonicClock{}.nowNs() < end &&
         (stopRequested == nullptr || !stopRequested->load())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    blackBoxWriter.serviceOnce();
    if (telemetryMirror->readLatest(t, seq) && series.size() < series.capacity()) {
      series.push_back(t);
    }
    if (run.sim && !operatorAsked && loop.supervisor().state() == supervisor::State::Idle) {
      // The simulated operator: arm, then `mode interaction` (what the shell would send).
      OperatorRequest r;
      r.kind = OperatorRequest::Kind::Mode;
      r.modeEvent = supervisor::EventType::RequestInteraction;
      r.armed = true;
      PartnerOptions po;
      po.seed = run.seed;
      po.port = mocap.port();
      partner = std::make_unique<SimulatedPartner>(markers, references, *sim, po);
      partner->start();
      // Interaction needs fresh mocap: wait for the partner's first frames.
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      requests->tryPush(r);
      operatorAsked = true;
      say("simulated operator: arm, mode interaction");
    }
  }
  // ---- stop: the loop first (it commands the drives), then the others ----
  thread.requestStop();
  thread.join();
  if (world) world->stop();
  keeper.stop();
  if (partner) partner->stop();
  mocapThread.stop();
  symbolic.stop();
  damping.stop();
  recorder.stop();  // saves a demonstration still being recorded
  shellRunning = false;
  shellThread.join();
  blackBoxWriter.serviceOnce();

  SessionRecord record{config,
                       *models,
                       loop,
                       symbolic.stats(),
                       partner.get(),
                       sim.get(),
                       series,
                       &thread.stats(),
                       thread.stats().ticks,
                       start,
                       run.durationS,
                       run.verbose,
                       run.outDir};
  record.stolen = &keeper.stolenWhileSleeping();  // watched for 0 s (not reported) if it never ran
  if (config.loop.dodgeInterference && keeper.stolenWhileSleeping().seconds > 0.0) {
    record.phaseMoves = &keeper.phaseMoves();
  }
  if (world) record.world = &world->stats();
  const SessionReport r = reportSession(record);
  if (report != nullptr) *report = r;
  return 0;
}

}  // namespace mimetic::firmware::daemon
