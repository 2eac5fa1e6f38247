#include "mimetic/firmware/daemon/session.hpp"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "mimetic/firmware/rt/atomic_file.hpp"
#include "mimetic/learning/contact/high_five.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "plot.hpp"

namespace mimetic::firmware::daemon {

namespace {

namespace fs = std::filesystem;
using mocap::Motion;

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

// The robot's answer to the partner's action: the primitive decided while the partner acted.
const PerformedPrimitive* answerTo(const std::vector<PerformedPrimitive>& done,
                                   const PartnerAction& a) {
  for (const PerformedPrimitive& p : done) {
    if (p.decidedAtNs >= a.startNs && p.decidedAtNs <= a.endNs) return &p;
  }
  return nullptr;
}

// The simulated world's contact (not the wrists' estimate) between the answer's start and the
// end of the partner's action: whether the palms touched, and the peak force [N] of the
// contacts that began then.
struct WorldContact {
  bool touched = false;
  double peakForceN = 0.0;
};
WorldContact worldContactIn(const SimulatedRobot& sim, const PerformedPrimitive& answer,
                            const PartnerAction& a) {
  const std::vector<std::int64_t>& starts = sim.contactStarts();
  const std::vector<double>& peaks = sim.contactPeakDepths();
  WorldContact w;
  double deepest = 0.0;
  for (std::size_t i = 0; i < starts.size() && i < peaks.size(); ++i) {
    if (starts[i] >= answer.receivedAtNs && starts[i] <= a.endNs) {
      w.touched = true;
      deepest = std::max(deepest, peaks[i]);
    }
  }
  w.peakForceN = sim.contactStiffness() * deepest;
  return w;
}

}  // namespace

LoopParts loopParts(const SessionModels& models, hal::RobotIo& io, hal::MocapReceiver* mocap,
                    Exchanges& x) {
  return LoopParts{models.robot,
                   models.markers,
                   models.references,
                   io,
                   mocap,
                   x.toSymbolic,
                   x.decisions,
                   x.dampingRequests,
                   x.dampingResults,
                   x.requests,
                   x.telemetry,
                   x.blackBox,
                   &x.telemetryMirror,
                   &x.toRecorder};
}

void say(const char* fmt, ...) {
  char buf[1024];
  va_list args;
  va_start(args, fmt);
  // va_start above initialises args; the analyzer loses track of it through the variadic call.
  std::vsnprintf(buf, sizeof buf, fmt, args);  // NOLINT(clang-analyzer-valist.Uninitialized)
  va_end(args);
  std::printf("%s\n", buf);
  std::fflush(stdout);
}

rt::RtSetup rtSetupOf(const DaemonConfig& c) {
  rt::RtSetup s;
  s.periodNs = static_cast<std::int64_t>(c.loop.periodMs * 1e6);
  s.fifoPriority = c.loop.rtPriority;
  s.cpu = c.loop.rtCpu;
  s.reserveCpu = c.loop.reserveRtCpu;
  s.keepCpuAwake = c.loop.keepCpuAwake;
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
  // The offline session's preload (high_five.hpp). The drives' lag leaves the real palm short
  // of the commanded one, and once the palms touch the wrist force, not the preload, stops the
  // closing (HandApproachParams::desiredForce). Measured, 17-minute experiment, seeds 1 and 3:
  // 5 mm touched 20 of 26 held palms in 4 minutes; 10 mm touched 107 + 91, with the world's
  // contact force above 50 N in 6 + 6 answers; 20 mm touched 109 + 95, above 50 N in 17 + 7.
  o.contact.preload = 0.01;
  o.labToRobot.R =
      Eigen::AngleAxisd(c.mocap.labToRobot.yawDeg * M_PI / 180.0, Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  o.labToRobot.p = c.mocap.labToRobot.translation;
  // The operator's gains start at their configured defaults.
  for (const GainSpec& g : c.gains) {
    for (const GainName& known : kGainNames) {
      if (known.name != g.name) continue;
      switch (known.id) {
        case GainId::HandSpring:
          o.contact.control.handSpringStiffness = g.defaultValue;
          break;
        case GainId::WristSpring:
          o.contact.control.wristSpringStiffness = g.defaultValue;
          break;
        case GainId::ForceLimit:
          o.forceLimitN = g.defaultValue;
          break;
        case GainId::DampingRatio:
          o.dampingRatio = g.defaultValue;
          break;
      }
    }
  }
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

std::unique_ptr<SessionModels> loadSessionModels(const DaemonConfig& config) {
  RobotModel robot = loadRobot(config.robot);
  hal::bus::CanConfig can = hal::bus::loadCanConfig(config.can, &robot);
  mocap::MarkerSet markers = mocap::loadMarkerSet(config.markers);
  const fs::path state(config.stateDir);
  fs::create_directories(state / "models");
  fs::create_directories(config.recorder.directory);
  const auto t0 = std::chrono::steady_clock::now();
  interaction::MotionPrimitiveLibrary motions = motionLibrary(state / "models");
  interaction::ActiveInvolvementData involvement =
      interaction::learnByActiveInvolvement(motions, markers);
  interaction::InteractionLibrary interactions = interaction::InteractionLibrary::train(
      involvement.names, involvement.episodes, static_cast<int>(mocap::interactionMotions().size()),
      interaction::motionLabel(Motion::HomePositioning));
  PrimitiveReferenceOptions refOptions;
  refOptions.contact.control = contactMarkerControl();
  PrimitiveReferences references = buildPrimitiveReferences(robot, markers, refOptions);
  say("interaction primitives learned by active involvement: %zu interactions, partner frames "
      "recognized %d of %d; configure took %.1f s",
      involvement.names.size(), involvement.partnerFramesRight, involvement.partnerFrames,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

  return std::unique_ptr<SessionModels>(
      new SessionModels{std::move(robot), std::move(can), std::move(markers), std::move(motions),
                        std::move(involvement), std::move(interactions), std::move(references)});
}

SessionReport reportSession(const SessionRecord& s) {
  SessionReport r;
  if (s.stats != nullptr) {
    r.loopLatency = rt::formatSummary(s.stats->wakeLatency);
    r.loopCompute = rt::formatSummary(s.stats->compute);
    r.overruns = s.stats->overruns.totalOverruns();
  } else {
    r.loopLatency = r.loopCompute = "virtual time (not measured)";
  }
  r.ticks = s.ticks;
  r.staleDampingTicks = s.loop.staleDampingTicks();
  r.finalState = supervisor::toString(s.loop.supervisor().state());
  std::vector<double> closest, latency;
  if (s.partner != nullptr) {
    const std::vector<PerformedPrimitive>& done = s.loop.performed();
    for (const PartnerAction& a : s.partner->actions()) {
      if (a.endNs == 0) continue;  // still going when the session ended
      ++r.interactions;
      const int want = interaction::motionLabel(interaction::cooperativeAnswer(a.motion));
      const PerformedPrimitive* answer = answerTo(done, a);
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
      if (s.sim != nullptr) {
        if (r.worldContacts < 0) r.worldContacts = r.worldOverLimit = 0;
        const WorldContact world = worldContactIn(*s.sim, *answer, a);
        if (world.touched) ++r.worldContacts;
        r.worldPeakForceMax = std::max(r.worldPeakForceMax, world.peakForceN);
        if (world.peakForceN > s.config.contact.forceLimitN) ++r.worldOverLimit;
      }
      r.peakForceMax = std::max(r.peakForceMax, answer->peakForceN);
      closest.push_back(answer->closestPalmM);
    }
  }
  r.forceWithinLimit = r.peakForceMax < s.config.contact.forceLimitN;
  r.closestPalmMedian = median(closest);
  r.decisionLatencyMedianMs = median(latency);
  const SymbolicStats& ss = s.symbolic;
  r.symbolicCpuPerFrameUs =
      ss.frames > 0 ? ss.cpuSeconds / static_cast<double>(ss.frames) * 1e6 : 0.0;
  // Motion recognition: the partner's label at each right decision.
  if (s.partner != nullptr) {
    for (const PartnerAction& a : s.partner->actions()) {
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
  const supervisor::TransitionLog& log = s.loop.supervisor().log();
  for (std::uint64_t k = log.oldest(); k < log.written(); ++k) {
    supervisor::LogEntry e;
    if (!log.read(k, e)) continue;
    char buf[256];
    std::snprintf(buf, sizeof buf, "  t %8.3f s  %-12s -> %-12s on %s%s%s: %s\n",
                  static_cast<double>(e.tick) * s.config.loop.periodMs * 1e-3,
                  supervisor::toString(e.from), supervisor::toString(e.to),
                  supervisor::toString(e.event.type),
                  e.event.type == supervisor::EventType::Alarm ? " " : "",
                  e.event.type == supervisor::EventType::Alarm
                      ? supervisor::toString(static_cast<supervisor::AlarmCode>(e.event.alarmCode))
                      : "",
                  e.why());
    text << buf;
  }
  if (!s.series.empty()) {
    const Telemetry& last = s.series.back();
    for (int d = 0; d < last.drives; ++d) {
      const int c =
          s.models.robot.coordinateIndex(s.models.can.drives[static_cast<std::size_t>(d)].joint);
      const Coordinate& j = s.models.robot.coordinates[static_cast<std::size_t>(c)];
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
  if (s.partner != nullptr && s.verbose) {
    for (const PartnerAction& a : s.partner->actions()) {
      text << "  partner " << mocap::motionName(a.motion) << " at "
           << static_cast<double>(a.startNs - s.startNs) * 1e-9 << " s:";
      for (const SymbolicEvent& e : ss.events) {
        if (e.captureNs < a.startNs - 500'000'000 || (a.endNs > 0 && e.captureNs > a.endNs))
          continue;
        text << " [" << static_cast<double>(e.captureNs - a.startNs) * 1e-9 << " k"
             << static_cast<int>(e.kind) << " p" << e.partnerLabel << " r" << e.robotLabel << "]";
      }
      text << "\n";
    }
  }
  text << "session: " << s.durationS << " s, final state " << r.finalState << "\n"
       << "interactions started by the partner: " << r.interactions << "\n"
       << "  answered: " << r.decided
       << ", with the cooperative answer (interaction recognized): " << r.answeredRight << "\n"
       << "  the partner's motion primitive recognized at the decision: " << r.motionRight << "\n"
       << "  contacts established: " << r.contacts << " of " << r.contactInteractions
       << " felt by the wrists; palms touched in the simulated world: " << r.worldContacts << "\n"
       << "  peak contact force: " << r.peakForceMax << " N (limit " << s.config.contact.forceLimitN
       << " N: " << (r.forceWithinLimit ? "within" : "EXCEEDED") << ")\n"
       << "  closest palm distance, median: " << r.closestPalmMedian << " m\n"
       << "  decision latency (partner's onset -> decision), median: " << r.decisionLatencyMedianMs
       << " ms; decision -> loop, max: " << r.handoverLatencyMaxMs << " ms\n"
       << "  symbolic layer CPU per mocap frame: " << r.symbolicCpuPerFrameUs << " us\n"
       << "  force back-offs (half the limit reached): " << s.loop.forceBackoffs() << "\n"
       << (s.sim != nullptr
               ? "  simulated world: peak contact force of the cooperative answers " +
                     std::to_string(r.worldPeakForceMax) + " N, over the limit in " +
                     std::to_string(r.worldOverLimit) + "; deepest palm penetration " +
                     std::to_string(s.sim->peakContactDepth()) + " m (" +
                     std::to_string(s.sim->peakContactDepth() * s.sim->contactStiffness()) +
                     " N at " + std::to_string(s.sim->contactStiffness()) + " N/m) at " +
                     std::to_string(static_cast<double>(s.sim->peakContactDepthNs() - s.startNs) *
                                    1e-9) +
                     " s; largest partner palm step " + std::to_string(s.sim->largestPalmJump()) +
                     " m\n"
               : std::string())
       << "loop: " << r.ticks << " ticks, overruns " << r.overruns << ", stale damping ticks "
       << r.staleDampingTicks << "\n"
       << "  legs balanced: " << s.loop.balanceStats().ticks << " ticks ("
       << s.loop.balanceStats().refused << " refused), sole drift max "
       << s.loop.balanceStats().maxSoleDriftM << " m, COG from its target max "
       << s.loop.balanceStats().maxCogErrorM << " m\n"
       << "  wake-up latency: " << r.loopLatency << "\n"
       << "  compute: " << r.loopCompute << "\n"
       << "  firmware compute (without the simulated world): "
       << rt::formatSummary(s.loop.firmwareCompute()) << "\n"
       << "  by phase, mean / longest:";
  for (std::size_t p = 0; p < kTickPhases; ++p) {
    char phase[96];
    std::snprintf(phase, sizeof phase, "%s %s %.1f / %.0f us", p == 0 ? "" : ",",
                  toString(static_cast<TickPhase>(p)), s.loop.phases().meanNs(p) * 1e-3,
                  static_cast<double>(s.loop.phases().maxNs(p)) * 1e-3);
    text << phase;
  }
  text << "\n";
  if (s.world != nullptr) {
    text << "  the simulated world's step (its own thread, between the loop's ticks): "
         << rt::formatSummary(s.world->compute) << "\n";
  }
  if (s.stolen != nullptr && s.stolen->seconds > 0.0) {
    // The same interruptions land in ticks too and lengthen the compute above.
    const double per = 1.0 / s.stolen->seconds;
    char line[256];
    std::snprintf(
        line, sizeof line,
        "  the loop's CPU taken while the loop slept (by the kernel or the host, seen by "
        "the CPU keeper): %.0f gaps over 20 us per s, %.1f over 50 us per s, longest %.0f us\n",
        static_cast<double>(s.stolen->over20us) * per,
        static_cast<double>(s.stolen->over50us) * per,
        static_cast<double>(s.stolen->longestNs) * 1e-3);
    text << line;
  }
  if (s.phaseMoves != nullptr) {
    char line[192];
    std::snprintf(line, sizeof line,
                  "  the loop's phase moved away from interruptions near its wake-up: %llu times, "
                  "%.0f us in all\n",
                  static_cast<unsigned long long>(s.phaseMoves->count),
                  static_cast<double>(s.phaseMoves->totalNs) * 1e-3);
    text << line;
  }
  std::printf("%s", text.str().c_str());
  if (!s.outDir.empty()) {
    fs::create_directories(s.outDir);
    rt::writeFileAtomically(fs::path(s.outDir) / "summary.txt", text.str());
    if (s.partner != nullptr) {
      std::string csv =
          "motion,start_s,end_s,answered_label,right,contact,touched,peak_force_n,"
          "closest_palm_m,world_peak_force_n\n";
      for (const PartnerAction& a : s.partner->actions()) {
        if (a.endNs == 0) continue;
        const PerformedPrimitive* answer = answerTo(s.loop.performed(), a);
        const bool inWorld = answer != nullptr && s.sim != nullptr;
        const WorldContact w = inWorld ? worldContactIn(*s.sim, *answer, a) : WorldContact{};
        const int touched = inWorld ? static_cast<int>(w.touched) : -1;
        const double world = inWorld ? w.peakForceN : -1.0;
        char buf[256];
        std::snprintf(
            buf, sizeof buf, "%s,%.3f,%.3f,%d,%d,%d,%d,%.2f,%.4f,%.2f\n",
            mocap::motionName(a.motion), static_cast<double>(a.startNs - s.startNs) * 1e-9,
            static_cast<double>(a.endNs - s.startNs) * 1e-9, answer ? answer->robotLabel : -1,
            answer && answer->robotLabel ==
                          interaction::motionLabel(interaction::cooperativeAnswer(a.motion)),
            answer && answer->contact, touched, answer ? answer->peakForceN : 0.0,
            answer ? answer->closestPalmM : 0.0, world);
        csv += buf;
      }
      rt::writeFileAtomically(fs::path(s.outDir) / "interactions.csv", csv);
    }
  }
  if (!s.outDir.empty() && !s.series.empty()) {
    // The session over time: which primitive, the hand-spring weights, the contact force.
    std::string csv = "time_s,state,playing,delta_right,delta_left,force_n,mocap_age_ms\n";
    for (const Telemetry& t : s.series) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%.3f,%d,%d,%.3f,%.3f,%.2f,%.1f\n",
                    static_cast<double>(t.nowNs - s.startNs) * 1e-9, static_cast<int>(t.state),
                    t.playing, t.delta[0], t.delta[1], t.contactForce, t.mocapAgeMs);
      csv += buf;
    }
    const fs::path out(s.outDir);
    rt::writeFileAtomically(out / "session.csv", csv);
    cli::plotPanels(
        (out / "session.csv").string(), (out / "session.png").string(),
        "mimeticd session: hand springs and contact", "time_s", "time [s]",
        {{"delta", {{"delta_right", "right hand"}, {"delta_left", "left hand", "lines dt 2"}}},
         {"|F| [N]", {{"force_n", "wrist force"}}},
         {"primitive", {{"playing", "performed primitive (label)"}}}});
  }
  return r;
}

}  // namespace mimetic::firmware::daemon
