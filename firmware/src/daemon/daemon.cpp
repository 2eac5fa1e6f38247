#include "mimetic/firmware/daemon/daemon.hpp"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "mimetic/firmware/build_info.hpp"
#include "mimetic/firmware/daemon/daemon_shell.hpp"
#include "mimetic/firmware/daemon/damping_worker.hpp"
#include "mimetic/firmware/daemon/simulation.hpp"
#include "mimetic/firmware/daemon/symbolic_layer.hpp"
#include "mimetic/firmware/rt/atomic_file.hpp"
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

std::int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// One line of the daemon's log on stdout, printf-style.
__attribute__((format(printf, 1, 2))) void say(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  std::vprintf(fmt, args);
  va_end(args);
  std::printf("\n");
  std::fflush(stdout);
}

// The motion primitives: loaded from the state folder, else trained and saved there.
interaction::MotionPrimitiveLibrary motionLibrary(const fs::path& models) {
  const fs::path dir = models / "motion_library";
  if (fs::exists(dir / "motion_library.yaml")) {
    say("motion primitives: loading %s", dir.c_str());
    return interaction::MotionPrimitiveLibrary::load(dir.string());
  }
  say("motion primitives: training the twelve of sec. 6.4 (saved to %s)", dir.c_str());
  interaction::MotionPrimitiveLibrary lib = interaction::MotionPrimitiveLibrary::train({});
  lib.save(dir.string());
  return lib;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

rt::RtSetup rtSetupOf(const DaemonConfig& c) {
  rt::RtSetup s;
  s.periodNs = static_cast<std::int64_t>(c.loop.periodMs * 1e6);
  s.fifoPriority = c.loop.rtPriority;
  s.cpu = c.loop.rtCpu;
  s.lockMemory = c.loop.lockMemory;
  s.overrunFaultAfter = c.loop.overrunFaultAfter;
  s.onFailure = c.loop.setupFailure;
  return s;
}

LoopOptions loopOptionsOf(const DaemonConfig& c) {
  LoopOptions o;
  o.periodS = c.loop.periodMs * 1e-3;
  o.monitors.mocapDegradeMs = c.monitors.mocapDegradedMs;
  o.monitors.mocapLossLimitMs = c.monitors.mocapLostMs;
  o.monitors.staleDampingLimitMs = c.damping.staleMs;
  o.monitors.staleFeedbackCycles = c.monitors.staleFeedbackCycles;
  o.monitors.jointLimitMarginRad = c.monitors.jointLimitMarginRad;
  o.monitors.velocityLimitFactor = c.monitors.velocityLimitFactor;
  o.monitors.minUsableMarkers = c.monitors.minUsableMarkers;
  o.forceLimitN = c.contact.forceLimitN;
  o.homing.speedFraction = c.homing.speedFraction;
  o.homing.minSeconds = c.homing.minSeconds;
  o.contact.dMin = c.contact.dMinM;
  o.contact.dFree = c.contact.dFreeM;
  o.contact.control = contactMarkerControl();
  // Half the offline session's preload (high_five.hpp): the drives' lag lets the palm overshoot
  // the goal, and the preload sets the static force (2000 N/m x 5 mm = 10 N on the partner).
  o.contact.preload = 0.005;
  o.labToRobot.R =
      Eigen::AngleAxisd(c.mocap.labToRobot.yawDeg * M_PI / 180.0, Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  o.labToRobot.p = c.mocap.labToRobot.translation;
  return o;
}

void formatRecord(std::string& out, const LoopRecord& r) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%llu,%lld,%u,%u,%d,%.3f,%.2f,%.1f",
                static_cast<unsigned long long>(r.tick), static_cast<long long>(r.nowNs), r.state,
                r.alarms, r.playing, static_cast<double>(r.delta), static_cast<double>(r.force),
                static_cast<double>(r.mocapAgeMs));
  out += buf;
  for (std::size_t d = 0; d < r.q.size(); ++d) {
    std::snprintf(buf, sizeof buf, ",%.5f,%.5f", static_cast<double>(r.q[d]),
                  static_cast<double>(r.target[d]));
    out += buf;
  }
}

std::string blackBoxColumns() {
  std::string c = "tick,now_ns,state,alarms,playing,delta,force_n,mocap_age_ms";
  for (int d = 0; d < kMaxDrivesTelemetry; ++d) {
    c += ",q" + std::to_string(d) + ",target" + std::to_string(d);
  }
  return c;
}

}  // namespace

int runDaemon(const DaemonConfig& config, const RunOptions& run, SessionReport* report,
              const std::atomic<bool>* stopRequested) {
  say("mimeticd %s: %s%s", version(), config.file.c_str(),
      run.sim ? " (simulated robot and partner)" : "");
  // ---- configure (allocates, may throw) ----
  const RobotModel robot = loadRobot(config.robot);
  const hal::bus::CanConfig can = hal::bus::loadCanConfig(config.can, &robot);
  const mocap::MarkerSet markers = mocap::loadMarkerSet(config.markers);
  const fs::path state(config.stateDir);
  fs::create_directories(state / "models");
  fs::create_directories(config.recorder.directory);
  const auto t0 = std::chrono::steady_clock::now();
  const interaction::MotionPrimitiveLibrary motions = motionLibrary(state / "models");
  const interaction::ActiveInvolvementData involvement =
      interaction::learnByActiveInvolvement(motions, markers);
  const interaction::InteractionLibrary interactions = interaction::InteractionLibrary::train(
      involvement.names, involvement.episodes, static_cast<int>(mocap::interactionMotions().size()),
      interaction::motionLabel(Motion::HomePositioning));
  PrimitiveReferenceOptions refOptions;
  refOptions.contact.control = contactMarkerControl();
  const PrimitiveReferences references = buildPrimitiveReferences(robot, markers, refOptions);
  say("interaction primitives learned by active involvement: %zu interactions, partner frames "
      "recognized %d of %d; configure took %.1f s",
      involvement.names.size(), involvement.partnerFramesRight, involvement.partnerFrames,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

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
      sim->plant().poll(static_cast<std::uint64_t>(monotonicNs()));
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
  auto toSymbolic = std::make_unique<MocapRing>();
  auto decisions = std::make_unique<rt::LatestValue<Decision>>();
  auto dampingRequests = std::make_unique<rt::LatestValue<DampingRequest>>();
  auto dampingResults = std::make_unique<rt::LatestValue<DampingResult>>();
  auto requests = std::make_unique<RequestRing>();
  auto telemetry = std::make_unique<rt::LatestValue<Telemetry>>();
  auto blackBox = std::make_unique<LoopBlackBox>();
  auto telemetryMirror = std::make_unique<rt::LatestValue<Telemetry>>();  // the session's reader
  LoopParts parts{robot,
                  markers,
                  references,
                  io,
                  &mocap,
                  *toSymbolic,
                  *decisions,
                  *dampingRequests,
                  *dampingResults,
                  *requests,
                  *telemetry,
                  *blackBox,
                  telemetryMirror.get()};
  FirmwareLoop loop(parts, loopOptionsOf(config));
  loop.setPrimitivesReady(true);
  loop.setWorld(sim.get());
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

  rt::PeriodicThread thread(loop, rtSetup);
  // The shell: its own thread, a pty or the configured serial device.
  ShellContext sc;
  sc.can = &can;
  sc.markers = &markers;
  for (Motion m : mocap::interactionMotions()) sc.primitives.emplace_back(mocap::motionName(m));
  sc.interactions = interactions.names();
  sc.gains = config.gains;
  sc.loopReport = [&] {
    return "ticks " + std::to_string(thread.ticksCompleted()) +
           " (histograms are reported when the session ends)\n";
  };
  DaemonShellBackend backend(*telemetry, *requests, decisions.get(), sc);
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

  damping.start();
  symbolic.start();
  const rt::SetupReport threadReport = thread.start();
  if (!threadReport.allSucceeded()) say("loop thread: %s", threadReport.describe().c_str());
  std::unique_ptr<SimulatedPartner> partner;

  // ---- the session ----
  const std::int64_t start = monotonicNs();
  const std::int64_t end =
      run.durationS > 0.0 ? start + static_cast<std::int64_t>(run.durationS * 1e9) : INT64_MAX;
  bool operatorAsked = false;
  std::vector<Telemetry> series;  // 100 Hz, for the plots
  series.reserve(static_cast<std::size_t>(std::min(run.durationS, 3600.0) * 100.0) + 16);
  Telemetry t;
  std::uint64_t seq = 0;
  while (monotonicNs() < end && (stopRequested == nullptr || !stopRequested->load())) {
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
  if (partner) partner->stop();
  symbolic.stop();
  damping.stop();
  shellRunning = false;
  shellThread.join();
  blackBoxWriter.serviceOnce();

  // ---- the report ----
  SessionReport r;
  const rt::LoopStats& stats = thread.stats();
  r.loopLatency = rt::formatSummary(stats.wakeLatency);
  r.loopCompute = rt::formatSummary(stats.compute);
  r.ticks = stats.ticks;
  r.overruns = stats.overruns.totalOverruns();
  r.staleDampingTicks = loop.staleDampingTicks();
  r.finalState = supervisor::toString(loop.supervisor().state());
  std::vector<double> closest, latency;
  if (partner) {
    const std::vector<PerformedPrimitive>& done = loop.performed();
    for (const PartnerAction& a : partner->actions()) {
      if (a.endNs == 0) continue;  // still going when the session ended
      ++r.interactions;
      const int want = interaction::motionLabel(interaction::cooperativeAnswer(a.motion));
      const PerformedPrimitive* answer = nullptr;
      for (const PerformedPrimitive& p : done) {
        if (p.decidedAtNs >= a.startNs && p.decidedAtNs <= a.endNs) {
          answer = &p;
          break;
        }
      }
      if (answer == nullptr) continue;
      ++r.decided;
      if (answer->robotLabel != want) continue;
      ++r.answeredRight;
      latency.push_back(static_cast<double>(answer->decidedAtNs - a.startNs) * 1e-6);
      r.handoverLatencyMaxMs =
          std::max(r.handoverLatencyMaxMs,
                   static_cast<double>(answer->receivedAtNs - answer->decidedAtNs) * 1e-6);
      ++r.contactInteractions;
      if (answer->contact) ++r.contacts;
      r.peakForceMax = std::max(r.peakForceMax, answer->peakForceN);
      closest.push_back(answer->closestPalmM);
    }
  }
  r.forceWithinLimit = r.peakForceMax < config.contact.forceLimitN;
  r.closestPalmMedian = median(closest);
  r.decisionLatencyMedianMs = median(latency);
  const SymbolicStats& ss = symbolic.stats();
  r.symbolicCpuPerFrameUs =
      ss.frames > 0 ? ss.cpuSeconds / static_cast<double>(ss.frames) * 1e6 : 0.0;
  // Motion recognition: the partner's label at each right decision.
  if (partner) {
    for (const PartnerAction& a : partner->actions()) {
      if (a.endNs == 0) continue;
      for (const SymbolicEvent& e : ss.events) {
        if (e.kind == Decision::Kind::Act && e.captureNs >= a.startNs && e.captureNs <= a.endNs) {
          r.motionRight += e.partnerLabel == interaction::motionLabel(a.motion);
          break;
        }
      }
    }
  }

  std::ostringstream text;
  // The supervisor's transition log (and refusals), then the numbers.
  const supervisor::TransitionLog& log = loop.supervisor().log();
  for (std::uint64_t k = log.oldest(); k < log.written(); ++k) {
    supervisor::LogEntry e;
    if (!log.read(k, e)) continue;
    char buf[256];
    std::snprintf(buf, sizeof buf, "  t %8.3f s  %-12s -> %-12s on %s%s%s: %s\n",
                  static_cast<double>(e.tick) * config.loop.periodMs * 1e-3,
                  supervisor::toString(e.from), supervisor::toString(e.to),
                  supervisor::toString(e.event.type),
                  e.event.type == supervisor::EventType::Alarm ? " " : "",
                  e.event.type == supervisor::EventType::Alarm
                      ? supervisor::toString(static_cast<supervisor::AlarmCode>(e.event.alarmCode))
                      : "",
                  e.why());
    text << buf;
  }
  if (!series.empty()) {
    const Telemetry& last = series.back();
    for (int d = 0; d < last.drives; ++d) {
      const int c = robot.coordinateIndex(can.drives[static_cast<std::size_t>(d)].joint);
      const Coordinate& j = robot.coordinates[static_cast<std::size_t>(c)];
      const double q = last.q[static_cast<std::size_t>(d)];
      if (q < j.lower || q > j.upper) {
        char buf[200];
        std::snprintf(
            buf, sizeof buf, "  joint %s at %.4f rad, outside [%.4f, %.4f] (target %.4f)\n",
            j.name.c_str(), q, j.lower, j.upper, last.target[static_cast<std::size_t>(d)]);
        text << buf;
      }
    }
  }
  if (partner && run.verbose) {
    for (const PartnerAction& a : partner->actions()) {
      text << "  partner " << mocap::motionName(a.motion) << " at "
           << static_cast<double>(a.startNs - start) * 1e-9 << " s:";
      for (const SymbolicEvent& e : ss.events) {
        if (e.captureNs < a.startNs - 500'000'000 || (a.endNs > 0 && e.captureNs > a.endNs))
          continue;
        text << " [" << static_cast<double>(e.captureNs - a.startNs) * 1e-9 << " k"
             << static_cast<int>(e.kind) << " p" << e.partnerLabel << " r" << e.robotLabel << "]";
      }
      text << "\n";
    }
  }
  text << "session: " << run.durationS << " s, final state " << r.finalState << "\n"
       << "interactions started by the partner: " << r.interactions << "\n"
       << "  answered: " << r.decided
       << ", with the cooperative answer (interaction recognized): " << r.answeredRight << "\n"
       << "  the partner's motion primitive recognized at the decision: " << r.motionRight << "\n"
       << "  contacts established: " << r.contacts << " of " << r.contactInteractions << "\n"
       << "  peak contact force: " << r.peakForceMax << " N (limit " << config.contact.forceLimitN
       << " N: " << (r.forceWithinLimit ? "within" : "EXCEEDED") << ")\n"
       << "  closest palm distance, median: " << r.closestPalmMedian << " m\n"
       << "  decision latency (partner's onset -> decision), median: " << r.decisionLatencyMedianMs
       << " ms; decision -> loop, max: " << r.handoverLatencyMaxMs << " ms\n"
       << "  symbolic layer CPU per mocap frame: " << r.symbolicCpuPerFrameUs << " us\n"
       << "  force back-offs (half the limit reached): " << loop.forceBackoffs() << "\n"
       << (sim ? "  simulated world: deepest palm penetration " +
                     std::to_string(sim->peakContactDepth()) + " m (" +
                     std::to_string(sim->peakContactDepth() * 2000.0) + " N at 2000 N/m) at " +
                     std::to_string(static_cast<double>(sim->peakContactDepthNs() - start) * 1e-9) +
                     " s; largest partner palm step " + std::to_string(sim->largestPalmJump()) +
                     " m\n"
               : std::string())
       << "loop: " << r.ticks << " ticks, overruns " << r.overruns << ", stale damping ticks "
       << r.staleDampingTicks << "\n"
       << "  wake-up latency: " << r.loopLatency << "\n"
       << "  compute: " << r.loopCompute << "\n";
  std::printf("%s", text.str().c_str());
  if (!run.outDir.empty()) {
    fs::create_directories(run.outDir);
    rt::writeFileAtomically(fs::path(run.outDir) / "summary.txt", text.str());
    if (partner) {
      std::string csv =
          "motion,start_s,end_s,answered_label,right,contact,peak_force_n,closest_palm_m\n";
      for (const PartnerAction& a : partner->actions()) {
        if (a.endNs == 0) continue;
        const PerformedPrimitive* answer = nullptr;
        for (const PerformedPrimitive& p : loop.performed()) {
          if (p.decidedAtNs >= a.startNs && p.decidedAtNs <= a.endNs) {
            answer = &p;
            break;
          }
        }
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s,%.3f,%.3f,%d,%d,%d,%.2f,%.4f\n",
                      mocap::motionName(a.motion), static_cast<double>(a.startNs - start) * 1e-9,
                      static_cast<double>(a.endNs - start) * 1e-9, answer ? answer->robotLabel : -1,
                      answer && answer->robotLabel == interaction::motionLabel(
                                                          interaction::cooperativeAnswer(a.motion)),
                      answer && answer->contact, answer ? answer->peakForceN : 0.0,
                      answer ? answer->closestPalmM : 0.0);
        csv += buf;
      }
      rt::writeFileAtomically(fs::path(run.outDir) / "interactions.csv", csv);
    }
  }
  if (!run.outDir.empty() && !series.empty()) {
    // The session over time: which primitive, the hand-spring weights, the contact force.
    std::string csv = "time_s,state,playing,delta_right,delta_left,force_n,mocap_age_ms\n";
    for (const Telemetry& s : series) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%.3f,%d,%d,%.3f,%.3f,%.2f,%.1f\n",
                    static_cast<double>(s.nowNs - start) * 1e-9, static_cast<int>(s.state),
                    s.playing, s.delta[0], s.delta[1], s.contactForce, s.mocapAgeMs);
      csv += buf;
    }
    const fs::path out(run.outDir);
    rt::writeFileAtomically(out / "session.csv", csv);
    cli::plotPanels(
        (out / "session.csv").string(), (out / "session.png").string(),
        "mimeticd session: hand springs and contact", "time_s", "time [s]",
        {{"delta", {{"delta_right", "right hand"}, {"delta_left", "left hand", "lines dt 2"}}},
         {"|F| [N]", {{"force_n", "wrist force"}}},
         {"primitive", {{"playing", "performed primitive (label)"}}}});
  }
  if (report != nullptr) *report = r;
  return 0;
}

}  // namespace mimetic::firmware::daemon
