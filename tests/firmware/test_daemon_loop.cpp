// The 2 ms tick allocates nothing and takes no lock (issue 9): mimeticd's --sim stack, built as
// runDaemon builds it (robot, CAN config, marker set, primitive references, the simulated robot
// on in-process buses, RobotIo booted against the plant, the mocap receiver on 127.0.0.1, the
// lock-free mailboxes, FirmwareLoop), driven by PeriodicThread::runSynchronously on a virtual
// clock through Boot, Configuring, Homing, Idle and Interaction, where it performs the right
// hand high five with reshaping against a synthetic partner whose markers arrive over real UDP.
// Every chunk of ticks runs inside an AllocGuard and a LockGuardCounter (lock_counter.hpp);
// what the other threads do (the partner's frames, the damping design, the operator's request,
// the symbolic layer's decision) happens between the chunks, outside the guards. No chunk is
// excused, the first included: the tick has no lazy one-time initialisation.
//
// What the tick runs on behalf of the simulator -- the plant's turn (SimulatedRobot::step) and
// the in-process CAN bus under RobotIo's channels, both standing in for hardware and SocketCAN --
// is measured apart and printed; the assertion is on the firmware's own share. (Today the
// simulator allocates in Plant::sensorIndex and locks the in-process bus's std::mutex per frame.)
//
// First, the lock detector itself is proven to see a lock (and nothing without one).

#include <gtest/gtest.h>
#include <linux/futex.h>
#include <pthread.h>
#include <semaphore.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "lock_counter.hpp"
#include "mimetic/firmware/daemon/daemon_config.hpp"
#include "mimetic/firmware/daemon/damping_worker.hpp"
#include "mimetic/firmware/daemon/firmware_loop.hpp"
#include "mimetic/firmware/daemon/session.hpp"
#include "mimetic/firmware/daemon/simulation.hpp"
#include "mimetic/firmware/rt/periodic_thread.hpp"
#include "mimetic/firmware/rt/tick_clock.hpp"
#include "mimetic/hal/mocap_stream.hpp"
#include "mimetic/hal/udp_socket.hpp"
#include "mimetic/learning/contact/high_five.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"
#include "paths.hpp"
#include "robots.hpp"

namespace mimetic::firmware::daemon {
namespace {

namespace sv = supervisor;
using mocap::Motion;
using test::AllocGuard;
using test::LockCounts;
using test::LockGuardCounter;
using test::LockKind;

// ---- the detector ----

[[gnu::noinline]] int notAConstant() {
  static volatile int seed = 42;
  return seed;
}
int lazilyInitialised() {
  static const int value = notAConstant() + 1;  // dynamic initialisation: a guarded static
  return value;
}

TEST(LockCounter, CountsAStdMutexLockInsideTheGuard) {
  std::mutex m;
  LockGuardCounter guard;
  { const std::lock_guard<std::mutex> lock(m); }
  const LockCounts c = guard.counts();
  const std::string where = guard.describe();
  EXPECT_EQ(c.total(), 1U) << where;
  EXPECT_EQ(c[LockKind::Mutex], 1U) << where;
  EXPECT_NE(where.find("pthread_mutex_lock from"), std::string::npos) << where;
}

TEST(LockCounter, CountsNothingWithoutALock) {
  std::atomic<std::uint64_t> a{0};
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Identity();
  LockGuardCounter guard;
  for (int i = 0; i < 100; ++i) {
    a.fetch_add(1, std::memory_order_acq_rel);
    m = m * 0.5 + Eigen::Matrix<double, 6, 6>::Identity();
  }
  const std::uint64_t n = guard.locks();
  EXPECT_EQ(n, 0U) << guard.describe();
  EXPECT_EQ(a.load(), 100U);
  EXPECT_GT(m(0, 0), 1.9);
}

TEST(LockCounter, CountsEveryKindOfLockAndWait) {
  std::mutex m;
  std::shared_mutex rw;
  pthread_spinlock_t spin;
  ASSERT_EQ(pthread_spin_init(&spin, PTHREAD_PROCESS_PRIVATE), 0);
  sem_t sem;
  ASSERT_EQ(sem_init(&sem, 0, 1), 0);
  int futexWord = 0;
  LockGuardCounter guard;
  if (m.try_lock()) m.unlock();
  rw.lock_shared();
  rw.unlock_shared();
  rw.lock();
  rw.unlock();
  pthread_spin_lock(&spin);
  pthread_spin_unlock(&spin);
  sem_wait(&sem);  // the count is 1: takes it at once
  // A futex wait on a word that does not hold the expected value returns EAGAIN at once.
  const long rc = syscall(SYS_futex, &futexWord, FUTEX_WAIT_PRIVATE, 1, nullptr, nullptr, 0);
  const int lazy = lazilyInitialised();
  const LockCounts c = guard.counts();
  const std::string where = guard.describe();
  EXPECT_EQ(c[LockKind::MutexTry], 1U) << where;
  EXPECT_EQ(c[LockKind::RwRead], 1U) << where;
  EXPECT_EQ(c[LockKind::RwWrite], 1U) << where;
  EXPECT_EQ(c[LockKind::Spin], 1U) << where;
  EXPECT_EQ(c[LockKind::Semaphore], 1U) << where;
  EXPECT_EQ(c[LockKind::FutexWait], 1U) << where;
  EXPECT_EQ(c[LockKind::StaticInit], 1U) << where;
  EXPECT_EQ(c.total(), 7U) << where;
  EXPECT_EQ(rc, -1);
  EXPECT_EQ(lazy, 43);
  sem_destroy(&sem);
  pthread_spin_destroy(&spin);
  // The second call finds the static initialised: no guard call.
  LockGuardCounter again;
  EXPECT_EQ(lazilyInitialised(), 43);
  EXPECT_EQ(again.counts()[LockKind::StaticInit], 0U);
}

TEST(LockCounter, CountsPerThread) {
  std::mutex m;
  std::uint64_t inThread = 99;
  std::thread t([&] {
    LockGuardCounter guard;
    m.lock();
    m.unlock();
    inThread = guard.locks();
  });
  t.join();
  EXPECT_EQ(inThread, 1U);
  // The other thread's locks are not this thread's.
  LockGuardCounter mine;
  std::uint64_t other = 99;
  std::thread u([&] {
    m.lock();
    m.unlock();
    other = 0;
  });
  u.join();
  EXPECT_EQ(mine.counts()[LockKind::Mutex], 0U) << mine.describe();
  EXPECT_EQ(other, 0U);
}

// ---- the loop ----

// What the tick does on behalf of the simulated world rather than the firmware: the plant's
// turn (WorldStep) and the in-process CAN bus under the master's channels, which stand in for
// the drives' own hardware and the kernel's SocketCAN on the robot. Their allocations and locks
// are measured here, so the report can tell them from the firmware's own.
struct SimulatorShare {
  std::uint64_t worldAllocations = 0, worldLocks = 0;
  std::uint64_t busAllocations = 0, busLocks = 0;
};

class MeasuredWorld final : public WorldStep {
 public:
  MeasuredWorld(WorldStep& world, SimulatorShare& share) : world_(world), share_(share) {}
  void step(std::int64_t nowNs) noexcept override {
    const std::size_t a = test::threadAllocationCount();
    const std::uint64_t l = test::threadLockCount();
    world_.step(nowNs);
    share_.worldAllocations += test::threadAllocationCount() - a;
    share_.worldLocks += test::threadLockCount() - l;
  }

 private:
  WorldStep& world_;
  SimulatorShare& share_;
};

class MeasuredChannel final : public hal::can::CanChannel {
 public:
  MeasuredChannel(std::unique_ptr<hal::can::CanChannel> inner, SimulatorShare& share)
      : inner_(std::move(inner)), share_(share) {}
  std::string_view name() const noexcept override { return inner_->name(); }
  bool fdEnabled() const noexcept override { return inner_->fdEnabled(); }
  int pollHandle() const noexcept override { return inner_->pollHandle(); }

 private:
  template <typename F>
  auto measured(F&& f) noexcept {
    const std::size_t a = test::threadAllocationCount();
    const std::uint64_t l = test::threadLockCount();
    auto result = f();
    share_.busAllocations += test::threadAllocationCount() - a;
    share_.busLocks += test::threadLockCount() - l;
    return result;
  }
  bool doSend(const hal::can::CanFrame& frame, std::error_code& ec) noexcept override {
    return measured([&] { return inner_->send(frame, ec); });
  }
  bool doReceive(hal::can::CanFrame& frame, std::error_code& ec) noexcept override {
    return measured([&] { return inner_->receive(frame, ec); });
  }
  std::size_t doReceiveBatch(std::span<hal::can::CanFrame> frames,
                             std::error_code& ec) noexcept override {
    return measured([&] { return inner_->receiveBatch(frames, ec); });
  }
  std::size_t doSendBatch(std::span<const hal::can::CanFrame> frames,
                          std::error_code& ec) noexcept override {
    return measured([&] { return inner_->sendBatch(frames, ec); });
  }

  std::unique_ptr<hal::can::CanChannel> inner_;
  SimulatorShare& share_;
};

// A synthetic person performing the right hand high five where the robot's primitive was
// learned (references.primitives[label].partnerPlace), as SimulatedPartner does but driven from
// the test's thread: standing at rest until reach(), then playing the clip in step with the
// robot's primitive (partnerTimeShift), each frame sent over UDP to the loop's receiver with the
// virtual clock's time as capture time, and the palms handed to the plant as contact bodies.
class SyntheticPartner {
 public:
  SyntheticPartner(const mocap::MarkerSet& set, const PrimitiveReference& ref, std::uint16_t port)
      : set_(set), ref_(ref), socket_("127.0.0.1", 0) {
    mocap::SynthesisOptions o = mocap::randomSubject(Motion::RightHandHighFive, 7);
    o.variation.labelSwapProbability = 0.0;
    o.variation.occlusionRate = 0.0;
    o.variation.placement = Pose();
    clip_ = mocap::synthesize(o, set);
    to_.sin_family = AF_INET;
    to_.sin_port = htons(port);
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    pos_.resize(set.markers.size());
  }

  void reach(std::int64_t nowNs) { reachNs_ = nowNs; }

  /// One frame at capture time `nowNs`; false if the socket refused it.
  bool send(std::int64_t nowNs, SimulatedRobot& world) {
    int frame = 0;
    if (reachNs_ >= 0) {
      const double t = static_cast<double>(nowNs - reachNs_) * 1e-9 + ref_.partnerTimeShift;
      frame = std::clamp(static_cast<int>(t * clip_.rateHz), 0, clip_.frameCount() - 1);
    }
    hal::MocapFrame f;
    f.sequence = sequence_++;
    f.captureTimeNs = static_cast<std::uint64_t>(nowNs);
    f.count = static_cast<std::uint16_t>(
        std::min<std::size_t>(set_.markers.size(), hal::kMaxStreamMarkers));
    for (std::uint16_t i = 0; i < f.count; ++i) {
      pos_[i] = ref_.partnerPlace * clip_.position(frame, i);
      f.markers[i].id = i;
      f.markers[i].visible = clip_.isVisible(frame, i);
      f.markers[i].x = static_cast<float>(pos_[i].x());
      f.markers[i].y = static_cast<float>(pos_[i].y());
      f.markers[i].z = static_cast<float>(pos_[i].z());
    }
    PartnerPalms palms;
    for (int h = 0; h < 2; ++h) {
      palms.valid[static_cast<std::size_t>(h)] = true;
      Eigen::Vector3d::Map(palms.p[static_cast<std::size_t>(h)].data()) = palmOf(h == 0);
    }
    world.partnerPalms().publish(palms);
    std::array<std::byte, hal::kMaxMocapDatagram> buffer{};
    const std::size_t n = hal::encodeMocapFrame(f, buffer);
    std::error_code ec;
    socket_.sendTo(std::span<const std::byte>(buffer.data(), n), to_, ec);
    return !ec;
  }

 private:
  Eigen::Vector3d palmOf(bool right) const {
    const auto at = [&](const char* id) { return pos_[static_cast<std::size_t>(set_.index(id))]; };
    const Eigen::Vector3d wrist =
        0.5 * (at(right ? "r_wrist_a" : "l_wrist_a") + at(right ? "r_wrist_b" : "l_wrist_b"));
    return wrist + 0.6 * (at(right ? "r_hand" : "l_hand") - wrist);
  }

  const mocap::MarkerSet& set_;
  const PrimitiveReference& ref_;
  hal::UdpSocket socket_;
  sockaddr_in to_{};
  mocap::MarkerSequence clip_;
  std::vector<Eigen::Vector3d> pos_;
  std::int64_t reachNs_ = -1;
  std::uint32_t sequence_ = 0;
};

bool entered(const sv::TransitionLog& log, sv::State s) {
  for (std::uint64_t k = log.oldest(); k < log.written(); ++k) {
    sv::LogEntry e;
    if (log.read(k, e) && e.kind == sv::OutcomeKind::Transitioned && e.to == s) return true;
  }
  return false;
}

std::string describeLog(const sv::TransitionLog& log) {
  std::string out;
  for (std::uint64_t k = log.oldest(); k < log.written(); ++k) {
    sv::LogEntry e;
    if (!log.read(k, e)) continue;
    char line[256];
    std::snprintf(line, sizeof line, "  tick %6llu %-12s -> %-12s on %s%s%s: %s\n",
                  static_cast<unsigned long long>(e.tick), sv::toString(e.from), sv::toString(e.to),
                  sv::toString(e.event.type), e.event.type == sv::EventType::Alarm ? " " : "",
                  e.event.type == sv::EventType::Alarm
                      ? sv::toString(static_cast<sv::AlarmCode>(e.event.alarmCode))
                      : "",
                  e.why());
    out += line;
  }
  return out;
}

TEST(FirmwareLoopTick, AllocatesNothingAndTakesNoLockThroughAnInteraction) {
  // ---- configure, as runDaemon --sim (allocates, may throw) ----
  const DaemonConfig config = loadDaemonConfig(test::source("config/mimeticd.yaml"));
  const RobotModel& robot = test::defaultRobot();
  const hal::bus::CanConfig can = hal::bus::loadCanConfig(config.can, &robot);
  const mocap::MarkerSet markers = mocap::loadMarkerSet(config.markers);
  PrimitiveReferenceOptions refOptions;
  refOptions.contact.control = contactMarkerControl();
  const PrimitiveReferences references = buildPrimitiveReferences(robot, markers, refOptions);
  const int label = interaction::motionLabel(Motion::RightHandHighFive);
  ASSERT_GT(label, 0);
  ASSERT_LT(label, static_cast<int>(references.primitives.size()));

  SimulatorShare share;
  auto sim = std::make_unique<SimulatedRobot>(can, robot);
  const hal::ChannelFactory simChannels = sim->masterChannels();
  hal::RobotIo io(can, [&](const hal::bus::BusSpec& b) -> std::unique_ptr<hal::can::CanChannel> {
    return std::make_unique<MeasuredChannel>(simChannels(b), share);
  });
  // The boot on simulated time: the plant steps whenever the master waits.
  std::uint64_t bootNs = 1'000'000'000;
  hal::canopen::BootClock bootClock;
  bootClock.now = [&] { return bootNs; };
  bootClock.idle = [&] {
    bootNs += 100'000;
    sim->plant().poll(bootNs);
  };
  io.configure(bootClock);
  share = SimulatorShare{};  // the boot's bus traffic is configure time, not the tick's

  hal::MocapReceiverConfig mc;
  mc.bindAddress = "127.0.0.1";
  mc.port = 0;
  mc.allowedSources = config.mocap.allowedSources;
  mc.limits.markerIds = static_cast<std::uint16_t>(markers.markers.size());
  hal::MocapReceiver mocap(mc);

  auto toSymbolic = std::make_unique<MocapRing>();
  auto decisions = std::make_unique<rt::LatestValue<Decision>>();
  auto dampingRequests = std::make_unique<rt::LatestValue<DampingRequest>>();
  auto dampingResults = std::make_unique<rt::LatestValue<DampingResult>>();
  auto requests = std::make_unique<RequestRing>();
  auto telemetry = std::make_unique<rt::LatestValue<Telemetry>>();
  auto blackBox = std::make_unique<LoopBlackBox>();
  auto telemetryMirror = std::make_unique<rt::LatestValue<Telemetry>>();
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
  MeasuredWorld world(*sim, share);
  loop.setPrimitivesReady(true);
  loop.setWorld(&world);
  loop.bootDone(true);
  DampingWorker damping(loop.markerController(), *dampingRequests, *dampingResults,
                        config.damping.periodMs * 1e-3);

  rt::RtSetup setup;
  setup.periodNs = static_cast<std::int64_t>(config.loop.periodMs * 1e6);
  setup.overrunFaultAfter = config.loop.overrunFaultAfter;
  rt::PeriodicThread thread(loop, setup);
  rt::VirtualClock clock(static_cast<std::int64_t>(bootNs));
  SyntheticPartner partner(markers, references.primitives[static_cast<std::size_t>(label)],
                           mocap.port());

  // ---- run: chunks of one mocap period, the guards around each ----
  constexpr std::uint64_t kChunkTicks = 5;  // 10 ms: the stream's 100 Hz
  constexpr int kMaxChunks = 2000;          // 20 s of loop time
  const int designEvery = std::max(1, static_cast<int>(config.damping.periodMs / 10.0));
  std::uint64_t ticks = 0, allocations = 0, locks = 0, sent = 0;
  LockCounts lockKinds;
  std::string firstOwn;  // the first chunk where the firmware itself allocated or locked
  bool asked = false, decided = false, played = false;
  int settleChunks = -1;  // after the primitive: 1.5 s back to home, then stop
  Telemetry t;
  std::uint64_t telemetrySeq = 0;
  for (int chunk = 0; chunk < kMaxChunks && settleChunks != 0; ++chunk) {
    // The other threads' turn, outside the guards.
    const std::int64_t now = clock.nowNs();
    sent += partner.send(now, *sim) ? 1 : 0;
    if (chunk % designEvery == 0) damping.designOnce();
    const sv::State state = loop.supervisor().state();
    if (!asked && state == sv::State::Idle) {
      OperatorRequest r;  // the simulated operator: arm, then `mode interaction`
      r.kind = OperatorRequest::Kind::Mode;
      r.modeEvent = sv::EventType::RequestInteraction;
      r.armed = true;
      asked = requests->tryPush(r);
    }
    if (!decided && state == sv::State::Interaction) {
      Decision d;  // the symbolic layer: answer with the right hand high five
      d.kind = Decision::Kind::Act;
      d.robotLabel = label;
      d.decisionId = 1;
      d.decidedAtNs = now;
      d.partnerStartNs = now;
      decisions->publish(d);
      partner.reach(now);
      decided = true;
    }
    if (telemetryMirror->readLatest(t, telemetrySeq)) {
      if (t.playing >= 0) played = true;
      if (played && t.playing < 0 && settleChunks < 0) settleChunks = 150;
    }
    if (settleChunks > 0) --settleChunks;

    std::uint64_t ran = 0, chunkAllocations = 0, chunkLocks = 0;
    LockCounts chunkKinds;
    const SimulatorShare before = share;
    {
      AllocGuard allocGuard;
      LockGuardCounter lockGuard;
      ran = thread.runSynchronously(kChunkTicks, clock);
      chunkAllocations = allocGuard.allocations();
      chunkKinds = lockGuard.counts();
      chunkLocks = chunkKinds.total();
      // Where the firmware's own first lock or allocation was (the calls are kept in a ring).
      const std::uint64_t ownLocks =
          chunkLocks - (share.worldLocks - before.worldLocks) - (share.busLocks - before.busLocks);
      const std::uint64_t ownAllocations = chunkAllocations -
                                           (share.worldAllocations - before.worldAllocations) -
                                           (share.busAllocations - before.busAllocations);
      if ((ownLocks > 0 || ownAllocations > 0) && firstOwn.empty()) {
        firstOwn = "first in chunk " + std::to_string(chunk) + " (state " +
                   sv::toString(loop.supervisor().state()) + "), " +
                   std::to_string(ownAllocations) + " allocations, " + std::to_string(ownLocks) +
                   " lock calls; the last lock calls:\n" + lockGuard.describe();
      }
    }
    ticks += ran;
    allocations += chunkAllocations;
    locks += chunkLocks;
    for (std::size_t k = 0; k < test::kLockKindCount; ++k) {
      lockKinds.byKind[k] += chunkKinds.byKind[k];
    }
    ASSERT_EQ(ran, kChunkTicks);
  }

  const sv::TransitionLog& log = loop.supervisor().log();
  const std::string transitions = describeLog(log);
  std::printf("%llu ticks (%.1f s of loop time), %llu mocap frames sent, %llu accepted\n",
              static_cast<unsigned long long>(ticks), static_cast<double>(ticks) * 2e-3,
              static_cast<unsigned long long>(sent),
              static_cast<unsigned long long>(mocap.stats().accepted));
  std::printf(
      "in the tick: %llu allocations, %llu lock calls; of which the simulated world "
      "(plant) %llu / %llu, the in-process CAN bus %llu / %llu\n",
      static_cast<unsigned long long>(allocations), static_cast<unsigned long long>(locks),
      static_cast<unsigned long long>(share.worldAllocations),
      static_cast<unsigned long long>(share.worldLocks),
      static_cast<unsigned long long>(share.busAllocations),
      static_cast<unsigned long long>(share.busLocks));
  for (std::size_t k = 0; k < test::kLockKindCount; ++k) {
    if (lockKinds.byKind[k] > 0) {
      std::printf("  %s: %llu\n", test::toString(static_cast<LockKind>(k)),
                  static_cast<unsigned long long>(lockKinds.byKind[k]));
    }
  }
  for (const PerformedPrimitive& p : loop.performed()) {
    std::printf(
        "performed %s: contact %d, peak force %.1f N, closest palm %.3f m\n",
        mocap::motionName(
            mocap::interactionMotions()[static_cast<std::size_t>(std::clamp(p.robotLabel, 0, 11))]),
        p.contact, p.peakForceN, p.closestPalmM);
  }
  std::printf("%s", transitions.c_str());

  // The firmware's own share of the tick: everything but the simulator's (on the robot the
  // plant is hardware and the bus is SocketCAN, a system call without user-space locks).
  const std::uint64_t simAllocations = share.worldAllocations + share.busAllocations;
  const std::uint64_t simLocks = share.worldLocks + share.busLocks;
  ASSERT_GE(allocations, simAllocations);
  ASSERT_GE(locks, simLocks);
  EXPECT_EQ(allocations - simAllocations, 0U) << "allocations by the firmware in its tick\n"
                                              << firstOwn;
  EXPECT_EQ(locks - simLocks, 0U) << "lock calls by the firmware in its tick\n" << firstOwn;
  EXPECT_TRUE(entered(log, sv::State::Interaction)) << transitions;
  ASSERT_EQ(loop.performed().size(), 1U) << transitions;
  EXPECT_EQ(loop.performed().front().robotLabel, label);
  EXPECT_TRUE(played);
  EXPECT_EQ(settleChunks, 0) << "the primitive did not end within the run";
  EXPECT_LT(loop.performed().front().closestPalmM, 1.0);  // the partner's palm was tracked
  EXPECT_GT(loop.dampingUpdates(), 0U);
  for (sv::State s : {sv::State::SafeStop, sv::State::Stopping, sv::State::Fault}) {
    EXPECT_FALSE(entered(log, s)) << sv::toString(s) << "\n" << transitions;
  }
  EXPECT_EQ(loop.supervisor().state(), sv::State::Interaction) << transitions;
}

}  // namespace
}  // namespace mimetic::firmware::daemon
