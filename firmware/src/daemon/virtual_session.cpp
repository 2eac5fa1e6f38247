#include "mimetic/firmware/daemon/virtual_session.hpp"

#include <atomic>
#include <optional>
#include <thread>

#include "mimetic/firmware/daemon/damping_worker.hpp"
#include "mimetic/firmware/daemon/plant_process_world.hpp"
#include "mimetic/firmware/daemon/session.hpp"
#include "mimetic/firmware/rt/cold_cache_clock.hpp"
#include "mimetic/firmware/rt/tick_clock.hpp"

namespace mimetic::firmware::daemon {

SessionReport runVirtualSession(const DaemonConfig& config, const VirtualSessionOptions& o) {
  const std::unique_ptr<SessionModels> models = loadSessionModels(config);
  constexpr std::int64_t kStart = 1'000'000'000;  // virtual ns
  std::int64_t bootNow = kStart;

  std::unique_ptr<SimulatedRobot> sim;
  std::unique_ptr<hal::RobotIo> io;
  std::unique_ptr<PlantProcessWorld> plantWorld;
  if (o.plantControl.empty()) {
    sim = std::make_unique<SimulatedRobot>(models->can, models->robot);
    io = std::make_unique<hal::RobotIo>(models->can, sim->masterChannels());
    hal::canopen::BootClock boot;
    boot.now = [&] { return static_cast<std::uint64_t>(bootNow); };
    boot.idle = [&] {
      bootNow += 100'000;
      sim->plant().poll(static_cast<std::uint64_t>(bootNow));
    };
    io->configure(boot);
  } else {
    // The plant process answers on real time (and late under user-mode Linux): the boot runs
    // on the system clock with generous timeouts, and virtual time continues from its end.
    hal::RobotIoOptions ro;
    ro.boot = hal::plantProcessBootTiming();
    io = std::make_unique<hal::RobotIo>(models->can, hal::socketCanChannels(), ro);
    hal::canopen::BootClock boot = hal::canopen::systemBootClock();
    boot.log = [&](const std::string& line) {
      if (o.verbose) say("boot: %s", line.c_str());
    };
    io->configure(boot);
    bootNow = boot.now != nullptr ? static_cast<std::int64_t>(boot.now()) : kStart;
    say("drives configured over SocketCAN: %zu drives on %zu buses, %zu wrist sensors",
        io->driveCount(), io->busCount(), io->sensorCount());
    PlantProcessOptions po;
    po.controlSocket = o.plantControl;
    plantWorld = std::make_unique<PlantProcessWorld>(*io, models->robot, po);
  }
  WorldStep* world = sim ? static_cast<WorldStep*>(sim.get()) : plantWorld.get();
  PartnerWorld& partnerWorld =
      sim ? static_cast<PartnerWorld&>(*sim) : static_cast<PartnerWorld&>(*plantWorld);

  hal::MocapReceiverConfig mc;
  mc.bindAddress = "127.0.0.1";
  mc.port = 0;
  mc.limits.markerIds = static_cast<std::uint16_t>(models->markers.markers.size());
  hal::MocapReceiver mocap(mc);
  const auto x = std::make_unique<Exchanges>();
  FirmwareLoop loop(loopParts(*models, *io, &mocap, *x), loopOptionsOf(config));
  loop.setPrimitivesReady(true);
  loop.setWorld(world);
  loop.bootDone(true);
  DampingWorker damping(loop.markerController(), x->dampingRequests, x->dampingResults);
  SymbolicLayer symbolic(models->markers, models->motions, models->interactions, x->toSymbolic,
                         x->decisions);

  rt::RtSetup setup = rtSetupOf(config);
  setup.fifoPriority = 0;  // nothing to schedule: the ticks run in this thread
  rt::PeriodicThread ticks(loop, setup);
  rt::VirtualClock warm(bootNow);
  std::optional<rt::ColdCacheClock> cold;
  if (o.coldTicks) cold.emplace(bootNow);
  rt::TickClock& clock = cold ? static_cast<rt::TickClock&>(*cold) : warm;
  std::atomic<std::int64_t> virtualNow{bootNow};
  PartnerOptions po;
  po.seed = o.seed;
  po.port = mocap.port();
  po.shortcuts = o.shortcuts;
  po.virtualNow = &virtualNow;
  std::unique_ptr<SimulatedPartner> partner;

  const std::int64_t start = clock.nowNs();
  const auto totalTicks =
      static_cast<std::uint64_t>(o.minutes * 60.0 / (config.loop.periodMs * 1e-3));
  const std::uint64_t chunk = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(10.0 / config.loop.periodMs));  // one mocap frame
  std::vector<Telemetry> series;
  series.reserve(static_cast<std::size_t>(o.minutes * 60.0 * 100.0) + 16);
  Telemetry t;
  std::uint64_t seq = 0, done = 0;
  bool asked = false;
  std::uint64_t sinceDamping = 0;
  std::int64_t partnerSince = 0;
  while (done < totalTicks) {
    done += ticks.runSynchronously(chunk, clock);
    const std::int64_t now = clock.nowNs();
    if (partner) {
      // The partner's frames up to now are out (over loopback UDP, delivered at once).
      virtualNow.store(now, std::memory_order_release);
      virtualNow.notify_all();
      partner->waitDoneUpTo(now - 10'000'000 + 1);
    }
    symbolic.drain();
    sinceDamping += chunk;
    if (static_cast<double>(sinceDamping) * config.loop.periodMs >= config.damping.periodMs) {
      damping.designOnce();
      sinceDamping = 0;
    }
    if (x->telemetryMirror.readLatest(t, seq) && series.size() < series.capacity()) {
      series.push_back(t);
    }
    if (!asked && loop.supervisor().state() == supervisor::State::Idle) {
      partner =
          std::make_unique<SimulatedPartner>(models->markers, models->references, partnerWorld, po);
      virtualNow.store(now);
      partner->start();
      partnerSince = now;
      asked = true;
    }
    if (partnerSince > 0 && now - partnerSince >= 300'000'000 &&
        loop.supervisor().state() == supervisor::State::Idle) {
      // The simulated operator, once the partner's markers stream: arm, mode interaction.
      OperatorRequest r;
      r.kind = OperatorRequest::Kind::Mode;
      r.modeEvent = supervisor::EventType::RequestInteraction;
      r.armed = true;
      x->requests.tryPush(r);
      partnerSince = now;  // asked again in 300 ms if refused (the markers not yet fresh)
    }
  }
  if (partner) partner->stop();
  if (cold) {
    say("cold ticks: %llu waits emptied the caches and the TLB (the compute below is cold)",
        static_cast<unsigned long long>(cold->evictions()));
  }
  if (o.verbose && partner) {
    say("partner frames sent %llu, mocap accepted %llu (gaps %llu, stale %llu), symbolic frames "
        "%llu",
        static_cast<unsigned long long>(partner->framesSent()),
        static_cast<unsigned long long>(mocap.stats().accepted),
        static_cast<unsigned long long>(mocap.stats().gaps),
        static_cast<unsigned long long>(mocap.stats().stale),
        static_cast<unsigned long long>(symbolic.stats().frames));
  }
  if (loop.supervisor().state() == supervisor::State::Fault) {
    say("drive faults: %s", io->describeFaults().c_str());
  }
  if (plantWorld) {
    say("plant process: %llu cycles without all feedback in %.2f s, %llu contact commands "
        "(%llu failed%s%s)",
        static_cast<unsigned long long>(plantWorld->incompleteCycles()),
        plantWorld->options().feedbackTimeoutS,
        static_cast<unsigned long long>(plantWorld->contactCommands()),
        static_cast<unsigned long long>(plantWorld->controlErrors()),
        plantWorld->controlErrors() > 0 ? ": " : "", plantWorld->lastControlError().c_str());
  }
  SessionRecord record{config,  *models, loop,  symbolic.stats(), partner.get(), sim.get(), series,
                       nullptr, done,    start, o.minutes * 60.0, o.verbose,     o.outDir};
  return reportSession(record);
}

}  // namespace mimetic::firmware::daemon
