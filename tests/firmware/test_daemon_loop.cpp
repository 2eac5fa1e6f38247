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
// is measured apart and printed, so a failure says whose it is; neither the firmware nor the
// simulator may allocate or lock (the bus's receive queues are lock-free: FrameQueue).
//
// First, the lock detector itself is proven to see a lock (and nothing without one).

#include <gtest/gtest.h>
#include <linux/futex.h>
#include <pthread.h>
#include <semaphore.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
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
#include "mimetic/firmware/daemon/demonstration_recorder.hpp"
#include "mimetic/firmware/daemon/firmware_loop.hpp"
#include "mimetic/firmware/daemon/session.hpp"
#include "mimetic/firmware/daemon/simulation.hpp"
#include "mimetic/firmware/rt/periodic_thread.hpp"
#include "mimetic/firmware/rt/tick_clock.hpp"
#include "mimetic/hal/mocap_stream.hpp"
#include "mimetic/hal/udp_socket.hpp"
#include "mimetic/learning/contact/high_five.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/learning/mocap/c3d.hpp"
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

// A synthetic person performing a motion (the right hand high five) where the robot's primitive was
// learned (references.primitives[label].partnerPlace), as SimulatedPartner does but driven from
// the test's thread: standing at rest until reach(), then playing the clip in step with the
// robot's primitive (partnerTimeShift), each frame sent over UDP to the loop's receiver with the
// virtual clock's time as capture time, and the palms handed to the plant as contact bodies.
class SyntheticPartner {
 public:
  SyntheticPartner(const mocap::MarkerSet& set, const PrimitiveReference& ref, Motion motion,
                   std::uint16_t port)
      : set_(set), ref_(ref), socket_("127.0.0.1", 0) {
    mocap::SynthesisOptions o = mocap::randomSubject(motion, 7);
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
  /// The clip's length [s] (from reach()).
  double duration() const { return clip_.durationSeconds() - ref_.partnerTimeShift; }
  /// Where marker `id` of the newest frame was sent (lab frame).
  const Eigen::Vector3d& sent(int id) const { return pos_[static_cast<std::size_t>(id)]; }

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

// The --sim stack as runDaemon builds it (configure time: allocates, may throw), booted on
// simulated time, with the tick's guards around chunks of ticks (run()).
// How the markers reach the tick: polled from the receiver in the tick (virtual-time sessions)
// or handed over by the real-time daemon's receive thread (MocapThread; its turn is others()).
enum class MocapPath { Polled, Feed };

class SimStack {
 public:
  explicit SimStack(Motion partnerMotion, const std::string& demonstrations = "",
                    MocapPath path = MocapPath::Polled, bool warmPendingPrimitive = true)
      : config_(loadDaemonConfig(test::source("config/mimeticd.yaml"))),
        robot_(test::defaultRobot()),
        can_(hal::bus::loadCanConfig(config_.can, &robot_)),
        markers_(mocap::loadMarkerSet(config_.markers)),
        references_(buildPrimitiveReferences(robot_, markers_, referenceOptions())) {
    sim_ = std::make_unique<SimulatedRobot>(can_, robot_);
    const hal::ChannelFactory simChannels = sim_->masterChannels();
    io_ = std::make_unique<hal::RobotIo>(
        can_,
        [this, simChannels](const hal::bus::BusSpec& b) -> std::unique_ptr<hal::can::CanChannel> {
          return std::make_unique<MeasuredChannel>(simChannels(b), share_);
        });
    // The boot on simulated time: the plant steps whenever the master waits.
    std::uint64_t bootNs = 1'000'000'000;
    hal::canopen::BootClock bootClock;
    bootClock.now = [&] { return bootNs; };
    bootClock.idle = [&] {
      bootNs += 100'000;
      sim_->plant().poll(bootNs);
    };
    io_->configure(bootClock);
    share_ = SimulatorShare{};  // the boot's bus traffic is configure time, not the tick's

    hal::MocapReceiverConfig mc;
    mc.bindAddress = "127.0.0.1";
    mc.port = 0;
    mc.allowedSources = config_.mocap.allowedSources;
    mc.limits.markerIds = static_cast<std::uint16_t>(markers_.markers.size());
    mocap_ = std::make_unique<hal::MocapReceiver>(mc);

    x_ = std::make_unique<Exchanges>();
    LoopParts parts{robot_,
                    markers_,
                    references_,
                    *io_,
                    mocap_.get(),
                    x_->toSymbolic,
                    x_->decisions,
                    x_->dampingRequests,
                    x_->dampingResults,
                    x_->requests,
                    x_->telemetry,
                    x_->blackBox,
                    &x_->telemetryMirror,
                    demonstrations.empty() ? nullptr : &x_->toRecorder};
    if (path == MocapPath::Feed) parts.mocapFeed = &x_->mocapFrames;
    feed_ = path == MocapPath::Feed;
    LoopOptions options = loopOptionsOf(config_);
    options.warmPendingPrimitive = warmPendingPrimitive;
    loop_ = std::make_unique<FirmwareLoop>(parts, options);
    world_ = std::make_unique<MeasuredWorld>(*sim_, share_);
    loop_->setPrimitivesReady(true);
    loop_->setWorld(world_.get());
    loop_->bootDone(true);
    damping_ = std::make_unique<DampingWorker>(loop_->markerController(), x_->dampingRequests,
                                               x_->dampingResults, config_.damping.periodMs * 1e-3);
    if (!demonstrations.empty()) {
      DemonstrationRecorderOptions ro;
      ro.directory = demonstrations;
      recorder_ = std::make_unique<DemonstrationRecorder>(markers_, x_->toRecorder, ro);
    }
    rt::RtSetup setup;
    setup.periodNs = static_cast<std::int64_t>(config_.loop.periodMs * 1e6);
    setup.overrunFaultAfter = config_.loop.overrunFaultAfter;
    thread_ = std::make_unique<rt::PeriodicThread>(*loop_, setup);
    clock_ = std::make_unique<rt::VirtualClock>(static_cast<std::int64_t>(bootNs));
    const int label = interaction::motionLabel(partnerMotion);
    partner_ = std::make_unique<SyntheticPartner>(
        markers_, references_.primitives[static_cast<std::size_t>(std::max(label, 0))],
        partnerMotion, mocap_->port());
  }

  /// The other threads' turn (outside the guards): the partner's frame (unless the stream is
  /// off), the damping design every 50 ms, the recorder.
  void others(int chunk, bool mocap = true) {
    if (mocap) sent_ += partner_->send(clock_->nowNs(), *sim_) ? 1 : 0;
    if (feed_ && mocap_->poll() > 0) x_->mocapFrames.publish(mocap_->latest());  // MocapThread
    const int designEvery = std::max(1, static_cast<int>(config_.damping.periodMs / 10.0));
    if (chunk % designEvery == 0) damping_->designOnce();
    if (recorder_) recorder_->drain();
  }

  /// One chunk of ticks inside an AllocGuard and a LockGuardCounter.
  void run(int chunk) {
    std::uint64_t ran = 0, chunkAllocations = 0, chunkLocks = 0;
    LockCounts chunkKinds;
    const SimulatorShare before = share_;
    {
      AllocGuard allocGuard;
      LockGuardCounter lockGuard;
      ran = thread_->runSynchronously(kChunkTicks, *clock_);
      chunkAllocations = allocGuard.allocations();
      chunkKinds = lockGuard.counts();
      chunkLocks = chunkKinds.total();
      // Where the firmware's own first lock or allocation was (the calls are kept in a ring).
      const std::uint64_t ownLocks = chunkLocks - (share_.worldLocks - before.worldLocks) -
                                     (share_.busLocks - before.busLocks);
      const std::uint64_t ownAllocations = chunkAllocations -
                                           (share_.worldAllocations - before.worldAllocations) -
                                           (share_.busAllocations - before.busAllocations);
      if ((ownLocks > 0 || ownAllocations > 0) && firstOwn_.empty()) {
        firstOwn_ = "first in chunk " + std::to_string(chunk) + " (state " +
                    sv::toString(loop_->supervisor().state()) + "), " +
                    std::to_string(ownAllocations) + " allocations, " + std::to_string(ownLocks) +
                    " lock calls; the last lock calls:\n" + lockGuard.describe();
      }
    }
    ticks_ += ran;
    allocations_ += chunkAllocations;
    locks_ += chunkLocks;
    for (std::size_t k = 0; k < test::kLockKindCount; ++k)
      lockKinds_.byKind[k] += chunkKinds.byKind[k];
    ASSERT_EQ(ran, kChunkTicks);
  }

  /// The simulated operator: `arm`, then `mode ...`.
  bool requestMode(sv::EventType e) {
    OperatorRequest r;
    r.kind = OperatorRequest::Kind::Mode;
    r.modeEvent = e;
    r.armed = true;
    return x_->requests.tryPush(r);
  }
  bool request(OperatorRequest::Kind kind) {
    OperatorRequest r;
    r.kind = kind;
    r.armed = true;
    return x_->requests.tryPush(r);
  }
  /// `gains set` (armed or not, as the shell would not send it).
  bool setGain(GainId gain, double value, bool armed = true) {
    OperatorRequest r;
    r.kind = OperatorRequest::Kind::SetGain;
    r.gain = gain;
    r.value = value;
    r.armed = armed;
    return x_->requests.tryPush(r);
  }

  /// Prints what the tick did and checks the firmware's own share: no allocation, no lock
  /// (on the robot the plant is hardware and the bus is SocketCAN, a system call without
  /// user-space locks).
  void expectRealTimeSafe() const {
    std::printf("%llu ticks (%.1f s of loop time), %llu mocap frames sent, %llu accepted\n",
                static_cast<unsigned long long>(ticks_), static_cast<double>(ticks_) * 2e-3,
                static_cast<unsigned long long>(sent_),
                static_cast<unsigned long long>(mocap_->stats().accepted));
    std::printf(
        "in the tick: %llu allocations, %llu lock calls; of which the simulated world "
        "(plant) %llu / %llu, the in-process CAN bus %llu / %llu\n",
        static_cast<unsigned long long>(allocations_), static_cast<unsigned long long>(locks_),
        static_cast<unsigned long long>(share_.worldAllocations),
        static_cast<unsigned long long>(share_.worldLocks),
        static_cast<unsigned long long>(share_.busAllocations),
        static_cast<unsigned long long>(share_.busLocks));
    for (std::size_t k = 0; k < test::kLockKindCount; ++k) {
      if (lockKinds_.byKind[k] > 0) {
        std::printf("  %s: %llu\n", test::toString(static_cast<LockKind>(k)),
                    static_cast<unsigned long long>(lockKinds_.byKind[k]));
      }
    }
    const std::uint64_t simAllocations = share_.worldAllocations + share_.busAllocations;
    const std::uint64_t simLocks = share_.worldLocks + share_.busLocks;
    ASSERT_GE(allocations_, simAllocations);
    ASSERT_GE(locks_, simLocks);
    EXPECT_EQ(allocations_ - simAllocations, 0U) << "allocations by the firmware in its tick\n"
                                                 << firstOwn_;
    EXPECT_EQ(locks_ - simLocks, 0U) << "lock calls by the firmware in its tick\n" << firstOwn_;
    // The simulator's share too: with it the --sim tick is the robot's, lock for lock.
    EXPECT_EQ(share_.busLocks, 0U) << "the in-process bus locked";
    EXPECT_EQ(share_.worldLocks, 0U) << "the simulated world locked";
    EXPECT_EQ(simAllocations, 0U) << "the simulator allocated in the tick";
  }

  static constexpr std::uint64_t kChunkTicks = 5;  // 10 ms: the stream's 100 Hz

  const RobotModel& robot() const { return robot_; }
  const mocap::MarkerSet& markers() const { return markers_; }
  const PrimitiveReferences& references() const { return references_; }
  FirmwareLoop& loop() { return *loop_; }
  Exchanges& exchanges() { return *x_; }
  SyntheticPartner& partner() { return *partner_; }
  SimulatedRobot& world() { return *sim_; }
  const hal::bus::CanConfig& can() const { return can_; }
  DemonstrationRecorder* recorder() { return recorder_.get(); }
  const DampingWorker& damping() const { return *damping_; }
  std::int64_t nowNs() const { return clock_->nowNs(); }

 private:
  static PrimitiveReferenceOptions referenceOptions() {
    PrimitiveReferenceOptions o;
    o.contact.control = contactMarkerControl();
    return o;
  }

  DaemonConfig config_;
  const RobotModel& robot_;
  hal::bus::CanConfig can_;
  mocap::MarkerSet markers_;
  PrimitiveReferences references_;
  SimulatorShare share_;
  std::unique_ptr<SimulatedRobot> sim_;
  std::unique_ptr<hal::RobotIo> io_;
  std::unique_ptr<hal::MocapReceiver> mocap_;
  std::unique_ptr<Exchanges> x_;
  std::unique_ptr<FirmwareLoop> loop_;
  std::unique_ptr<MeasuredWorld> world_;
  std::unique_ptr<DampingWorker> damping_;
  std::unique_ptr<DemonstrationRecorder> recorder_;
  std::unique_ptr<rt::PeriodicThread> thread_;
  std::unique_ptr<rt::VirtualClock> clock_;
  std::unique_ptr<SyntheticPartner> partner_;
  std::uint64_t ticks_ = 0, allocations_ = 0, locks_ = 0, sent_ = 0;
  bool feed_ = false;
  LockCounts lockKinds_;
  std::string firstOwn_;  // the first chunk where the firmware itself allocated or locked
};

class FirmwareLoopTickWith : public ::testing::TestWithParam<MocapPath> {};

TEST_P(FirmwareLoopTickWith, AllocatesNothingAndTakesNoLockThroughAnInteraction) {
  SimStack stack(Motion::RightHandHighFive, "", GetParam());
  FirmwareLoop& loop = stack.loop();
  const int label = interaction::motionLabel(Motion::RightHandHighFive);
  ASSERT_GT(label, 0);
  ASSERT_LT(label, static_cast<int>(stack.references().primitives.size()));

  // ---- run: chunks of one mocap period, the guards around each ----
  constexpr int kMaxChunks = 2000;  // 20 s of loop time
  bool asked = false, decided = false, played = false;
  int settleChunks = -1;  // after the primitive: 1.5 s back to home, then stop
  int pendingChunks = 0;  // the partner's action begun, not yet decided (the warm-up runs)
  Telemetry t;
  std::uint64_t telemetrySeq = 0;
  for (int chunk = 0; chunk < kMaxChunks && settleChunks != 0; ++chunk) {
    stack.others(chunk);
    const std::int64_t now = stack.nowNs();
    const sv::State state = loop.supervisor().state();
    if (!asked && state == sv::State::Idle)
      asked = stack.requestMode(sv::EventType::RequestInteraction);
    if (!decided && state == sv::State::Interaction && pendingChunks++ == 0) {
      Decision d;
      d.kind = Decision::Kind::Pending;
      stack.exchanges().decisions.publish(d);
    }
    if (!decided && pendingChunks > 30) {
      Decision d;  // the symbolic layer: answer with the right hand high five
      d.kind = Decision::Kind::Act;
      d.robotLabel = label;
      d.decisionId = 1;
      d.decidedAtNs = now;
      d.partnerStartNs = now;
      stack.exchanges().decisions.publish(d);
      stack.partner().reach(now);
      decided = true;
    }
    if (stack.exchanges().telemetryMirror.readLatest(t, telemetrySeq)) {
      if (t.playing >= 0) played = true;
      if (played && t.playing < 0 && settleChunks < 0) settleChunks = 150;
    }
    if (settleChunks > 0) --settleChunks;
    stack.run(chunk);
  }

  const sv::TransitionLog& log = loop.supervisor().log();
  const std::string transitions = describeLog(log);
  for (const PerformedPrimitive& p : loop.performed()) {
    std::printf(
        "performed %s: contact %d, peak force %.1f N, closest palm %.3f m\n",
        mocap::motionName(
            mocap::interactionMotions()[static_cast<std::size_t>(std::clamp(p.robotLabel, 0, 11))]),
        p.contact, p.peakForceN, p.closestPalmM);
  }
  std::printf("%s", transitions.c_str());

  stack.expectRealTimeSafe();
  // The world's record: one deepest penetration per contact, each a real one.
  const std::vector<double>& peaks = stack.world().contactPeakDepths();
  ASSERT_EQ(peaks.size(), stack.world().contactStarts().size());
  for (const double d : peaks) EXPECT_GT(d, 0.0);
  std::printf("the world: %zu contacts, deepest %.4f m\n", peaks.size(),
              stack.world().peakContactDepth());
  if (!peaks.empty()) {
    EXPECT_DOUBLE_EQ(*std::max_element(peaks.begin(), peaks.end()),
                     stack.world().peakContactDepth());
  }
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
  // Every tick's time, whole and by phase; the control phase (the primitive) did work.
  const std::uint64_t ticks = loop.firmwareCompute().count();
  EXPECT_GT(ticks, 0U);
  for (std::size_t p = 0; p < kTickPhases; ++p) {
    EXPECT_EQ(loop.phases().count(p), ticks) << toString(static_cast<TickPhase>(p));
  }
  EXPECT_GT(loop.phases().maxNs(static_cast<std::size_t>(TickPhase::kControl)), 0);
}

INSTANTIATE_TEST_SUITE_P(MocapPaths, FirmwareLoopTickWith,
                         ::testing::Values(MocapPath::Polled, MocapPath::Feed),
                         [](const ::testing::TestParamInfo<MocapPath>& p) {
                           return p.param == MocapPath::Polled ? "MarkersPolledInTheTick"
                                                               : "MarkersFromTheReceiveThread";
                         });

// While a decision is pending the tick does a primitive's work on the held posture to keep its
// data in the caches (keepPrimitiveWarm) and drops the results. The robot must not notice: two
// loops, one warming and one not, given the same pending decision and then the same answer,
// command the drives identically, tick for tick, through the whole primitive.
TEST(FirmwareLoopTick, WarmingUpWhileADecisionIsPendingDoesNotChangeWhatTheRobotDoes) {
  const int label = interaction::motionLabel(Motion::RightHandHighFive);
  std::array<std::unique_ptr<SimStack>, 2> stacks;
  for (int k = 0; k < 2; ++k) {
    stacks[static_cast<std::size_t>(k)] =
        std::make_unique<SimStack>(Motion::RightHandHighFive, "", MocapPath::Polled, k == 0);
  }
  constexpr int kSettledChunks = 200;  // 2 s in Interaction: homing done, the posture held
  constexpr int kPendingChunks = 30;   // then 0.3 s pending, then the answer
  constexpr int kPlayedChunks = 400;   // and 4 s of it
  struct Run {
    bool asked = false;
    int inInteraction = 0;
    std::uint64_t seq = 0;
    std::vector<std::array<double, kMaxDrivesTelemetry>> targets;
  };
  std::array<Run, 2> runs;
  for (int chunk = 0; chunk < 2000; ++chunk) {
    for (std::size_t k = 0; k < 2; ++k) {
      SimStack& stack = *stacks[k];
      Run& r = runs[k];
      stack.others(chunk);
      const sv::State state = stack.loop().supervisor().state();
      if (!r.asked && state == sv::State::Idle)
        r.asked = stack.requestMode(sv::EventType::RequestInteraction);
      if (state == sv::State::Interaction) ++r.inInteraction;
      Decision d;
      d.decidedAtNs = d.partnerStartNs = stack.nowNs();
      if (r.inInteraction == kSettledChunks) {
        d.kind = Decision::Kind::Pending;
        stack.exchanges().decisions.publish(d);
      } else if (r.inInteraction == kSettledChunks + kPendingChunks) {
        d.kind = Decision::Kind::Act;
        d.robotLabel = label;
        d.decisionId = 1;
        stack.exchanges().decisions.publish(d);
        stack.partner().reach(stack.nowNs());
      }
      Telemetry t;
      if (r.inInteraction >= kSettledChunks &&
          stack.exchanges().telemetryMirror.readLatest(t, r.seq)) {
        r.targets.push_back(t.target);
      }
      stack.run(chunk);
    }
    if (runs[0].inInteraction > kSettledChunks + kPendingChunks + kPlayedChunks) break;
  }
  ASSERT_EQ(runs[0].inInteraction, runs[1].inInteraction);
  ASSERT_GT(runs[0].inInteraction, kSettledChunks + kPendingChunks + kPlayedChunks)
      << "the loops never settled in Interaction";
  EXPECT_GE(stacks[0]->loop().warmTicks(), 5U * (kPendingChunks - 1));
  EXPECT_EQ(stacks[1]->loop().warmTicks(), 0U);
  for (const auto& s : stacks) {
    ASSERT_EQ(s->loop().performed().size(), 1U);
    EXPECT_EQ(s->loop().performed().front().robotLabel, label);
  }
  ASSERT_EQ(runs[0].targets.size(), runs[1].targets.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < runs[0].targets.size(); ++i) {
    if (runs[0].targets[i] != runs[1].targets[i]) ++differing;
  }
  EXPECT_EQ(differing, 0U) << "of " << runs[0].targets.size() << " chunks";
  EXPECT_GT(runs[0].targets.front()[0], -10.0);  // the telemetry carried the drives' targets
  stacks[0]->expectRealTimeSafe();
}

// A partner chaining interactions without returning home (sec. 6.4's short-cuts): the decision
// for the next interaction comes while the robot still performs its answer to the last. It is
// kept and performed as soon as that answer ends; a late revision of the current interaction
// (its segment starting where this one did) is dropped.
TEST(FirmwareLoopTick, TheNextInteractionDecidedDuringAPrimitiveFollowsIt) {
  SimStack stack(Motion::RightHandHighFive);
  FirmwareLoop& loop = stack.loop();
  const int first = interaction::motionLabel(Motion::RightHandHighFive);
  const int revised = interaction::motionLabel(Motion::LeftHandHighFive);
  const int next = interaction::motionLabel(Motion::HighTen);
  const double firstDuration =
      stack.references().primitives[static_cast<std::size_t>(first)].duration();
  constexpr int kMaxChunks = 2000;
  bool asked = false, revisionSent = false, nextSent = false;
  std::int64_t firstDecidedNs = -1, playStartNs = -1;
  Telemetry t;
  std::uint64_t telemetrySeq = 0;
  const auto decision = [&](int label, std::uint64_t id, std::int64_t now, std::int64_t start) {
    Decision d;
    d.kind = Decision::Kind::Act;
    d.robotLabel = label;
    d.decisionId = id;
    d.decidedAtNs = now;
    d.partnerStartNs = start;
    stack.exchanges().decisions.publish(d);
  };
  for (int chunk = 0; chunk < kMaxChunks && loop.performed().size() < 2; ++chunk) {
    stack.others(chunk);
    const std::int64_t now = stack.nowNs();
    const sv::State state = loop.supervisor().state();
    if (!asked && state == sv::State::Idle)
      asked = stack.requestMode(sv::EventType::RequestInteraction);
    if (firstDecidedNs < 0 && state == sv::State::Interaction) {
      decision(first, 1, now, now);
      firstDecidedNs = now;
    }
    if (stack.exchanges().telemetryMirror.readLatest(t, telemetrySeq) && t.playing >= 0 &&
        playStartNs < 0) {
      playStartNs = now;
    }
    const double played = playStartNs < 0 ? -1.0 : static_cast<double>(now - playStartNs) * 1e-9;
    if (!revisionSent && played > 2.2) {  // past the revision window: too late to switch
      decision(revised, 2, now, firstDecidedNs + 300'000'000);
      revisionSent = true;
    }
    if (!nextSent && played > 2.4) {
      decision(next, 3, now, now - 500'000'000);
      nextSent = true;
    }
    stack.run(chunk);
  }
  ASSERT_TRUE(nextSent);
  ASSERT_EQ(loop.performed().size(), 2U);
  const PerformedPrimitive& a = loop.performed()[0];
  const PerformedPrimitive& b = loop.performed()[1];
  EXPECT_EQ(a.robotLabel, first);
  EXPECT_EQ(a.revisions, 0);
  EXPECT_EQ(b.robotLabel, next);
  const double gap = static_cast<double>(b.receivedAtNs - a.receivedAtNs) * 1e-9;
  std::printf("the next primitive began %.3f s after the first (which lasts %.3f s)\n", gap,
              firstDuration);
  EXPECT_GE(gap, firstDuration);
  EXPECT_LT(gap, firstDuration + 0.1);  // straight after, without the settle home
  stack.expectRealTimeSafe();
}

// Teaching (sec. 4.3, learning by imitation): the robot imitates the person's live markers,
// mapped onto it, and what the operator records between `record start` and `record stop` is
// saved as a C3D demonstration; the tick stays free of allocations and locks throughout.
TEST(FirmwareLoopTick, TeachingImitatesThePersonAndRecordsADemonstration) {
  const std::filesystem::path dir =
      std::filesystem::path(test::writeScratch("teaching/.keep", "")).parent_path();
  std::filesystem::remove(dir / ".keep");
  SimStack stack(Motion::RightHandHighFive, dir.string());
  FirmwareLoop& loop = stack.loop();
  const RobotModel& robot = stack.robot();
  const auto robotMarker = [&](const char* name) {
    for (std::size_t i = 0; i < robot.markers.size(); ++i)
      if (robot.markers[i].name == name) return static_cast<Eigen::Index>(i);
    return Eigen::Index{-1};
  };
  const Eigen::Index rightHand = robotMarker("r_hand"), leftHand = robotMarker("l_hand");
  ASSERT_GE(rightHand, 0);
  ASSERT_GE(leftHand, 0);
  KinematicsData kin(robot);
  const auto handHeights = [&] {
    const MarkerControlState& m = loop.markerController().state();
    forwardKinematics(robot, kin, m.base, m.q);
    computeMarkerPositions(robot, kin);
    return std::array<double, 2>{kin.markerPosition(2, rightHand), kin.markerPosition(2, leftHand)};
  };

  constexpr int kMaxChunks = 2500;
  bool asked = false, haveHome = false, recording = false, stopped = false, idle = false;
  int endChunks = -1;
  std::int64_t recordStartNs = 0;
  std::array<double, 2> home{}, highest{-1e9, -1e9};
  Telemetry t;
  std::uint64_t telemetrySeq = 0;
  for (int chunk = 0; chunk < kMaxChunks && endChunks != 0; ++chunk) {
    stack.others(chunk);
    const std::int64_t now = stack.nowNs();
    const sv::State state = loop.supervisor().state();
    stack.exchanges().telemetryMirror.readLatest(t, telemetrySeq);
    if (!asked && state == sv::State::Idle)
      asked = stack.requestMode(sv::EventType::RequestTeaching);
    if (state == sv::State::Teaching && !haveHome) {
      home = handHeights();  // the posture Teaching starts from, before the person's map
      haveHome = true;
    }
    if (state == sv::State::Teaching && t.imitating) {
      const std::array<double, 2> h = handHeights();
      for (int k = 0; k < 2; ++k)
        highest[static_cast<std::size_t>(k)] =
            std::max(highest[static_cast<std::size_t>(k)], h[static_cast<std::size_t>(k)]);
      if (!recording) {
        recording = stack.request(OperatorRequest::Kind::RecordStart);
        stack.partner().reach(now);
        recordStartNs = now;
      } else if (!stopped && static_cast<double>(now - recordStartNs) * 1e-9 >
                                 stack.partner().duration() + 0.2) {
        stopped = stack.request(OperatorRequest::Kind::RecordStop);
      } else if (stopped && !t.recording && !idle) {
        idle = stack.requestMode(sv::EventType::RequestIdle);
      }
    }
    if (idle && state == sv::State::Idle && endChunks < 0) endChunks = 20;
    if (endChunks > 0) --endChunks;
    stack.run(chunk);
  }
  stack.recorder()->drain();

  const std::string transitions = describeLog(loop.supervisor().log());
  std::printf("%s", transitions.c_str());
  std::printf("hand heights: home right %.3f left %.3f m, highest while imitating %.3f %.3f m\n",
              home[0], home[1], highest[0], highest[1]);
  // The legs were balanced while the robot followed the person (sec. 3.2): soles fixed, the
  // centre of gravity over their midpoint.
  const BalanceStats& b = loop.balanceStats();
  std::printf(
      "balancing: %llu ticks (%llu refused, %llu clamped), sole drift %.2e m, COG offset at "
      "the start %.2e m, COG error after 0.2 s %.2e m\n",
      static_cast<unsigned long long>(b.ticks), static_cast<unsigned long long>(b.refused),
      static_cast<unsigned long long>(b.clamped), b.maxSoleDriftM, b.initialCogErrorM,
      b.maxCogErrorM);
  EXPECT_GT(b.ticks, 1000U);
  EXPECT_EQ(b.refused, 0U);
  EXPECT_LT(b.maxSoleDriftM, 1e-6);
  EXPECT_LT(b.maxCogErrorM, 0.005);
  stack.expectRealTimeSafe();
  EXPECT_TRUE(entered(loop.supervisor().log(), sv::State::Teaching)) << transitions;
  ASSERT_TRUE(recording && stopped && idle) << transitions;
  EXPECT_EQ(endChunks, 0) << "the run ended before the robot was back in Idle";
  // The person raises the right hand for the high five: so does the robot; the left stays down.
  EXPECT_GT(highest[0] - home[0], 0.25);
  EXPECT_LT(highest[1] - home[1], 0.15);
  for (sv::State s : {sv::State::SafeStop, sv::State::Stopping, sv::State::Fault}) {
    EXPECT_FALSE(entered(loop.supervisor().log(), s)) << sv::toString(s) << "\n" << transitions;
  }

  // The demonstration: every frame handed over, at the stream's rate, the person's hand raised.
  const RecorderStatus r = stack.recorder()->status();
  EXPECT_EQ(r.saved, 1U) << r.error.data();
  EXPECT_EQ(t.recorderDrops, 0U);
  const mocap::MarkerSequence seq = mocap::readC3d((dir / "demonstration-0001.c3d").string());
  EXPECT_EQ(static_cast<std::uint64_t>(seq.frameCount()), t.recordedFrames);
  EXPECT_GT(seq.frameCount(), 100);
  EXPECT_DOUBLE_EQ(seq.rateHz, 100.0);
  const int hand = seq.labelIndex("r_hand");
  ASSERT_GE(hand, 0);
  double low = 1e9, high = -1e9;
  for (int f = 0; f < seq.frameCount(); ++f) {
    if (!seq.isVisible(f, hand)) continue;
    low = std::min(low, seq.position(f, hand).z());
    high = std::max(high, seq.position(f, hand).z());
  }
  EXPECT_GT(high - low, 0.3) << "the recorded right hand did not rise";
}

// SafeStop holds compliantly (sec. 5.1): the mocap stream stops during an Interaction, the loop
// holds where the joints are; a hand pressing on the robot's right palm deflects the right arm
// (bounded), the left stays, and released, the arm returns to the hold.
TEST(FirmwareLoopTick, SafeStopHoldsCompliantlyAndReturnsWhenReleased) {
  SimStack stack(Motion::RightHandHighFive);
  FirmwareLoop& loop = stack.loop();
  int chunk = 0;
  bool asked = false;
  for (; chunk < 3000 && loop.supervisor().state() != sv::State::Interaction; ++chunk) {
    if (!asked && loop.supervisor().state() == sv::State::Idle)
      asked = stack.requestMode(sv::EventType::RequestInteraction);
    stack.others(chunk);
    stack.run(chunk);
  }
  ASSERT_EQ(loop.supervisor().state(), sv::State::Interaction);
  for (int k = 0; k < 20; ++k, ++chunk) {
    stack.others(chunk);
    stack.run(chunk);
  }
  for (int k = 0; k < 200 && loop.supervisor().state() != sv::State::SafeStop; ++k, ++chunk) {
    stack.others(chunk, /*mocap=*/false);
    stack.run(chunk);
  }
  ASSERT_EQ(loop.supervisor().state(), sv::State::SafeStop) << describeLog(loop.supervisor().log());

  Telemetry t;
  std::uint64_t seq = 0;
  const auto settle = [&](int chunks, const PartnerPalms& palms) {
    for (int k = 0; k < chunks; ++k, ++chunk) {
      stack.world().partnerPalms().publish(palms);
      stack.others(chunk, false);
      stack.run(chunk);
    }
    stack.exchanges().telemetryMirror.readLatest(t, seq);
  };
  settle(50, PartnerPalms{});
  const Telemetry hold = t;
  RobotPalms robot;
  std::uint64_t palmSeq = 0;
  ASSERT_TRUE(stack.world().robotPalms().readLatest(robot, palmSeq));
  // A palm (radius 0.04 m, 2000 N/m) 2 cm into the robot's right palm from the front: 40 N.
  PartnerPalms push;
  push.valid[0] = true;
  push.p[0] = robot.p[0];
  push.p[0][0] += 0.02;
  double pushed = 0.0, peakForce = 0.0;
  for (int k = 0; k < 100; ++k) {
    settle(1, push);
    peakForce = std::max(peakForce, t.contactForce);
    for (int d = 0; d < t.drives; ++d) {
      pushed = std::max(pushed, std::abs(t.target[static_cast<std::size_t>(d)] -
                                         hold.target[static_cast<std::size_t>(d)]));
    }
  }
  const auto moved = [&](const Telemetry& a, const char* prefix) {
    double m = 0.0;
    for (int d = 0; d < a.drives; ++d) {
      const std::string& joint = stack.can().drives[static_cast<std::size_t>(d)].joint;
      if (joint.rfind(prefix, 0) != 0) continue;
      m = std::max(m, std::abs(a.target[static_cast<std::size_t>(d)] -
                               hold.target[static_cast<std::size_t>(d)]));
    }
    return m;
  };
  const double right = moved(t, "r_"), left = moved(t, "l_");
  settle(250, PartnerPalms{});
  const double back = moved(t, "r_");
  std::printf(
      "compliant hold: peak force %.1f N, right arm yielded %.3f rad (left %.4f), "
      "%.4f rad from the hold 2.5 s after release\n",
      peakForce, right, left, back);
  EXPECT_EQ(loop.supervisor().state(), sv::State::SafeStop);
  EXPECT_GT(peakForce, 10.0);
  EXPECT_GT(right, 0.02);
  EXPECT_LT(left, 0.2 * right);
  EXPECT_LT(back, 0.2 * right);
  EXPECT_GT(pushed, 0.0);
  stack.expectRealTimeSafe();
}

// `gains set` reaches the controllers between two ticks: the hand and wrist springs, the force
// limit and the damping ratio the 50 ms thread designs with; an unarmed request changes nothing.
TEST(FirmwareLoopTick, OperatorGainsReachTheControllers) {
  SimStack stack(Motion::RightHandHighFive);
  FirmwareLoop& loop = stack.loop();
  // The configured defaults (config/mimeticd.yaml) are where the loop starts.
  EXPECT_EQ(loop.markerController().handSpringStiffness(0), 48000.0);
  EXPECT_EQ(loop.markerController().params().wristSpringStiffness, 8000.0);
  EXPECT_EQ(loop.forceLimitN(), 50.0);
  EXPECT_EQ(loop.dampingRatio(), 0.7);
  int chunk = 0;
  for (; chunk < 1500 && loop.supervisor().state() != sv::State::Idle; ++chunk) {
    stack.others(chunk);
    stack.run(chunk);
  }
  ASSERT_EQ(loop.supervisor().state(), sv::State::Idle);
  ASSERT_TRUE(stack.setGain(GainId::HandSpring, 20000.0));
  ASSERT_TRUE(stack.setGain(GainId::WristSpring, 0.0));
  ASSERT_TRUE(stack.setGain(GainId::ForceLimit, 30.0));
  ASSERT_TRUE(stack.setGain(GainId::DampingRatio, 0.9));
  ASSERT_TRUE(stack.setGain(GainId::HandSpring, 1000.0, /*armed=*/false));
  for (int k = 0; k < 20; ++k, ++chunk) {
    stack.others(chunk);
    stack.run(chunk);
  }
  EXPECT_EQ(loop.markerController().handSpringStiffness(0), 20000.0);
  EXPECT_EQ(loop.markerController().handSpringStiffness(1), 20000.0);
  EXPECT_EQ(loop.markerController().params().wristSpringStiffness, 0.0);
  EXPECT_EQ(loop.forceLimitN(), 30.0);
  EXPECT_EQ(loop.dampingRatio(), 0.9);
  EXPECT_EQ(stack.damping().lastZeta(), 0.9);
  stack.expectRealTimeSafe();
}

}  // namespace
}  // namespace mimetic::firmware::daemon
