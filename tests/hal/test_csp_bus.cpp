// The cyclic CANopen master of one bus (canopen/csp_bus.hpp) against frames a drive would send,
// built with the codecs: frame order (RPDOs before SYNC), feedback freshness and staleness,
// the CiA 402 enable sequence with re-seeding, latched faults (EMCY, heartbeat loss, NMT state,
// CiA 402 Fault, malformed PDO, invalid target) and no automatic fault reset; no allocation per
// cycle. tests/hal/test_robot_io.cpp runs the whole master against the plant emulator.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "can_frames.hpp"
#include "mimetic/hal/can/inprocess_bus.hpp"
#include "mimetic/hal/canopen/cob_id.hpp"
#include "mimetic/hal/canopen/csp_bus.hpp"
#include "mimetic/hal/canopen/emcy.hpp"
#include "mimetic/hal/canopen/pdo.hpp"

namespace mimetic::hal::canopen {
namespace {

using can::CanFrame;
constexpr std::uint64_t kMs = 1'000'000;

JointScale scale() {
  JointScale s;
  s.countsPerRev = 4096;
  s.gearRatio = 100;
  s.ratedTorqueNm = 0.5;
  return s;
}

// Two drives (nodes 1 and 2) on an in-process bus; `drive` is the devices' endpoint.
struct Fixture {
  can::InProcessBus bus;
  can::InProcessChannel master{bus, {"master", 256, false, false, true, {}}};
  can::InProcessChannel drive{bus, {"drives", 256, false, false, true, {}}};
  CspBus csp;
  explicit Fixture(CspBusParams p = {}) : csp(master, {{1, scale()}, {2, scale()}}, p) {}

  std::vector<CanFrame> sentByMaster() {
    std::vector<CanFrame> out;
    CanFrame f;
    std::error_code ec;
    while (drive.receive(f, ec)) out.push_back(f);
    return out;
  }
  // The drives' answer to a SYNC: TPDO1 and TPDO2 of each, delivered to the master.
  void answer(std::uint16_t sw, std::int32_t pos, std::uint64_t now, bool node2 = true) {
    for (std::uint8_t n = 1; n <= (node2 ? 2 : 1); ++n) {
      feed(encodeTpdo1(n, {sw, pos}), now);
      feed(encodeTpdo2(n, {1000, 250}), now);
    }
  }
  void feed(const CanFrame& f, std::uint64_t now) { EXPECT_TRUE(csp.onFrame(f, now)); }
  void cycle(double q, std::uint64_t now) {
    const std::vector<double> t{q, q};
    csp.send(t, now);
  }
};

TEST(CspBus, SendsOneRpdoPerDriveThenSync) {
  Fixture fx;
  fx.cycle(0.0, 0);
  const auto frames = fx.sentByMaster();
  ASSERT_EQ(frames.size(), 3U);
  EXPECT_EQ(frames[0].id, rpdoId(1, 1));
  EXPECT_EQ(frames[1].id, rpdoId(1, 2));
  EXPECT_EQ(frames[2].id, kSyncId);
  EXPECT_EQ(frames[2].length, 0);
  Rpdo1 r;
  ASSERT_EQ(decodeRpdo1(frames[0], 1, r), FrameStatus::Ok);
  EXPECT_EQ(r.controlword, controlword::kDisableVoltage);  // not enabled: power stage off
}

TEST(CspBus, FeedbackIsFreshOnlyWithBothTpdosAfterTheSync) {
  Fixture fx;
  fx.cycle(0.0, 0);
  EXPECT_FALSE(fx.csp.feedbackComplete());
  fx.feed(encodeTpdo1(1, {0x0040, 4096 * 100 / 4}), 1 * kMs);  // a quarter joint turn
  EXPECT_FALSE(fx.csp.feedback(0).fresh);                      // TPDO2 still missing
  fx.feed(encodeTpdo2(1, {4096 * 100, -500}), 1 * kMs);
  EXPECT_TRUE(fx.csp.feedback(0).fresh);
  EXPECT_FALSE(fx.csp.feedbackComplete());  // drive 2 has not answered
  EXPECT_NEAR(fx.csp.feedback(0).position, M_PI / 2, 1e-12);
  EXPECT_NEAR(fx.csp.feedback(0).velocity, 2 * M_PI, 1e-12);
  EXPECT_NEAR(fx.csp.feedback(0).torque, -0.5 * 0.5 * 100, 1e-12);
  EXPECT_EQ(fx.csp.feedback(0).state, Cia402State::SwitchOnDisabled);
  fx.feed(encodeTpdo1(2, {0x0040, 0}), 1 * kMs);
  fx.feed(encodeTpdo2(2, {0, 0}), 1 * kMs);
  EXPECT_TRUE(fx.csp.feedbackComplete());
  fx.cycle(0.0, 2 * kMs);  // the next SYNC opens a new window
  EXPECT_FALSE(fx.csp.feedback(0).fresh);
  EXPECT_EQ(fx.csp.feedback(0).staleCycles, 0U);
}

TEST(CspBus, MissingFeedbackIsCountedAndLatchesAfterTheLimit) {
  CspBusParams p;
  p.staleLimit = 3;
  Fixture fx(p);
  fx.cycle(0.0, 0);
  for (int k = 1; k <= 3; ++k) {
    fx.answer(0x0040, 0, static_cast<std::uint64_t>(k) * 2 * kMs, /*node2=*/false);
    fx.cycle(0.0, static_cast<std::uint64_t>(k) * 2 * kMs);
    EXPECT_EQ(fx.csp.feedback(1).staleCycles, static_cast<std::uint32_t>(k));
    EXPECT_EQ(fx.csp.feedback(0).staleCycles, 0U);
  }
  EXPECT_EQ(fx.csp.faults(0).bits, 0);
  EXPECT_EQ(fx.csp.faults(1).bits, drive_fault::kFeedbackStale);
  EXPECT_FALSE(fx.csp.healthy());
  fx.csp.clearFaults();
  EXPECT_TRUE(fx.csp.healthy());
}

TEST(CspBus, EnablesThroughTheCia402StatesAndReseedsFromTheMeasurement) {
  Fixture fx;
  const std::int32_t measured = 123456;  // the joint is not at zero
  fx.csp.enable(0);
  struct Step {
    std::uint16_t statusword;
    std::uint16_t expectedControlword;
  };
  const Step steps[] = {{0x0040, controlword::kShutdown},
                        {0x0021, controlword::kSwitchOn},
                        {0x0023, controlword::kEnableOperation},
                        {0x0027, controlword::kEnableOperation}};
  std::uint64_t now = 0;
  for (const Step& s : steps) {
    fx.answer(s.statusword, measured, now);
    fx.cycle(0.0, now);  // the controller asks for 0 rad: must not be sent before re-seeding
    const auto frames = fx.sentByMaster();
    ASSERT_EQ(frames.size(), 3U);
    Rpdo1 r;
    ASSERT_EQ(decodeRpdo1(frames[0], 1, r), FrameStatus::Ok);
    EXPECT_EQ(r.controlword, s.expectedControlword) << "statusword " << s.statusword;
    EXPECT_EQ(r.targetPosition, measured);
    now += 2 * kMs;
  }
  EXPECT_TRUE(fx.csp.command(0).reseeded);
  EXPECT_TRUE(fx.csp.allEnabled());
  // Now the controller's target passes (0.01 rad = 652 counts at 4096 x 100 / 2 pi).
  fx.answer(0x0027, measured, now);
  fx.cycle(measured / (4096.0 * 100) * 2 * M_PI + 0.01, now);
  EXPECT_FALSE(fx.csp.command(0).reseeded);
  EXPECT_EQ(fx.csp.command(0).targetCounts, measured + 652);
}

TEST(CspBus, EmcyLatchesAFaultWithItsCodeAndDisablesTheDrive) {
  Fixture fx;
  fx.csp.enable(0);
  Emergency e;
  e.node = 2;
  e.errorCode = 0x2310;  // continuous over-current
  e.errorRegister = 0x03;
  fx.feed(encodeEmcy(e), 5 * kMs);
  EXPECT_EQ(fx.csp.faults(1).bits, drive_fault::kEmergency);
  EXPECT_EQ(fx.csp.faults(1).emcyCode, 0x2310);
  EXPECT_EQ(fx.csp.faults(1).emcyRegister, 0x03);
  EXPECT_EQ(fx.csp.faults(1).firstFaultNs, 5 * kMs);
  EXPECT_EQ(fx.csp.faults(0).bits, 0);
  // The faulted drive is taken down (disable voltage) even while the drive reports enabled.
  fx.answer(0x0027, 0, 6 * kMs);
  fx.cycle(0.0, 6 * kMs);
  const auto frames = fx.sentByMaster();
  Rpdo1 r;
  ASSERT_EQ(decodeRpdo1(frames[1], 2, r), FrameStatus::Ok);
  EXPECT_NE(r.controlword & 0x0F, controlword::kEnableOperation);
  // An EMCY "error reset" (code 0) is counted and does not clear the latch.
  e.errorCode = 0;
  fx.feed(encodeEmcy(e), 7 * kMs);
  EXPECT_EQ(fx.csp.faults(1).emcyCount, 2U);
  EXPECT_EQ(fx.csp.faults(1).bits, drive_fault::kEmergency);
}

TEST(CspBus, AFaultedDriveIsNotResetUntilFaultsAreCleared) {
  Fixture fx;
  fx.csp.enable(0);
  fx.answer(0x0008, 0, 0);  // Fault
  EXPECT_EQ(fx.csp.faults(0).bits, drive_fault::kDriveFault);
  for (int k = 0; k < 4; ++k) {
    fx.answer(0x0008, 0, static_cast<std::uint64_t>(k) * kMs);
    fx.cycle(0.0, static_cast<std::uint64_t>(k) * kMs);
    Rpdo1 r;
    ASSERT_EQ(decodeRpdo1(fx.sentByMaster()[0], 1, r), FrameStatus::Ok);
    EXPECT_EQ(r.controlword & controlword::kFaultReset, 0) << "cycle " << k;
  }
  fx.csp.clearFaults();
  fx.csp.enable(10 * kMs);
  bool resetEdge = false;
  for (int k = 0; k < 3; ++k) {
    fx.answer(0x0008, 0, (10 + static_cast<std::uint64_t>(k)) * kMs);
    fx.cycle(0.0, (10 + static_cast<std::uint64_t>(k)) * kMs);
    Rpdo1 r;
    ASSERT_EQ(decodeRpdo1(fx.sentByMaster()[0], 1, r), FrameStatus::Ok);
    resetEdge = resetEdge || (r.controlword & controlword::kFaultReset) != 0;
  }
  EXPECT_TRUE(resetEdge);
  EXPECT_EQ(fx.csp.faults(0).bits, 0);  // still in Fault, but no new entry: nothing re-latched
}

TEST(CspBus, HeartbeatLossAndNmtStateChangesLatch) {
  CspBusParams p;
  p.heartbeatTimeoutNs = 300 * kMs;
  Fixture fx(p);
  fx.feed(heartbeatFrame(1, NmtState::Operational), 0);
  fx.feed(heartbeatFrame(2, NmtState::Operational), 0);
  fx.cycle(0.0, 0);
  fx.answer(0x0040, 0, 100 * kMs);
  fx.feed(heartbeatFrame(1, NmtState::Operational), 250 * kMs);
  fx.cycle(0.0, 250 * kMs);
  EXPECT_EQ(fx.csp.faults(1).bits, 0);  // 250 ms since drive 2's heartbeat: within 300
  fx.answer(0x0040, 0, 300 * kMs);
  fx.cycle(0.0, 301 * kMs);
  EXPECT_EQ(fx.csp.faults(0).bits, 0);
  EXPECT_EQ(fx.csp.faults(1).bits, drive_fault::kHeartbeatLost);
  // A drive that reboots (boot-up message) or stops leaves Operational.
  fx.feed(heartbeatFrame(1, NmtState::BootUp), 302 * kMs);
  EXPECT_EQ(fx.csp.faults(0).bits, drive_fault::kNmtState);
  EXPECT_EQ(fx.csp.faults(0).nmtState, NmtState::BootUp);
}

TEST(CspBus, MalformedFramesAreCountedAndNeverCrash) {
  Fixture fx;
  fx.cycle(0.0, 0);
  fx.feed(test::canFrame(tpdoId(1, 1), {1, 2, 3}), kMs);  // TPDO1 of drive 1, 3 bytes
  EXPECT_EQ(fx.csp.faults(0).bits, drive_fault::kBadFrame);
  EXPECT_EQ(fx.csp.counters().badFrames, 1U);
  fx.feed(test::canFrame(emcyId(2), {1}), kMs);  // EMCY of drive 2, 1 byte
  EXPECT_EQ(fx.csp.faults(1).bits, drive_fault::kBadFrame);
  fx.feed(test::canFrame(tpdoId(1, 9), {0, 0, 0, 0, 0, 0}), kMs);  // no such node here
  EXPECT_EQ(fx.csp.counters().unexpectedFrames, 1U);
  CanFrame err;
  err.error = true;
  err.id = 0x004;
  fx.feed(err, kMs);
  EXPECT_EQ(fx.csp.counters().errorFrames, 1U);
  // Not CANopen traffic of this bus: left to the caller.
  EXPECT_FALSE(fx.csp.onFrame(test::canFrame(0x010, {}), kMs));  // an F/T sensor's id
  EXPECT_FALSE(fx.csp.onFrame(test::canFrame(kSyncId, {}), kMs));
}

TEST(CspBus, AnInvalidTargetHoldsThePreviousOne) {
  Fixture fx;
  fx.csp.enable(0);
  std::uint64_t now = 0;
  for (const int sw : {0x0040, 0x0021, 0x0023, 0x0027, 0x0027}) {
    fx.answer(static_cast<std::uint16_t>(sw), 1000, now);
    fx.cycle(0.001, now);
    now += 2 * kMs;
  }
  const std::int32_t held = fx.csp.command(0).targetCounts;
  fx.answer(0x0027, 1000, now);
  fx.cycle(std::nan(""), now);
  EXPECT_EQ(fx.csp.command(0).targetCounts, held);
  EXPECT_EQ(fx.csp.faults(0).bits, drive_fault::kBadCommand);
  fx.answer(0x0027, 1000, now);
  fx.cycle(1e12, now);  // far beyond int32 counts
  EXPECT_EQ(fx.csp.command(0).targetCounts, held);
}

TEST(CspBus, SendsTheMastersHeartbeatAtItsPeriod) {
  CspBusParams p;
  p.masterNodeId = 127;
  p.masterHeartbeatPeriodNs = 100 * kMs;
  Fixture fx(p);
  int heartbeats = 0;
  for (std::uint64_t t = 0; t < 500 * kMs; t += 2 * kMs) {
    fx.cycle(0.0, t);
    for (const CanFrame& f : fx.sentByMaster()) {
      if (f.id == heartbeatId(127)) {
        ++heartbeats;
        EXPECT_EQ(f.data[0], static_cast<std::uint8_t>(NmtState::Operational));
      }
    }
  }
  EXPECT_EQ(heartbeats, 5);  // at 0, 100, 200, 300 and 400 ms
}

TEST(CspBus, TheCycleDoesNotAllocate) {
  Fixture fx;
  fx.csp.enable(0);
  const std::vector<double> targets{0.1, 0.2};
  std::uint64_t now = 0;
  test::AllocGuard guard;
  for (int k = 0; k < 200; ++k) {
    fx.answer(k < 3 ? 0x0040 : 0x0027, 5000, now);
    fx.csp.send(targets, now);
    now += 2 * kMs;
  }
  EXPECT_EQ(guard.allocations(), 0U);
}

TEST(CspBus, RejectsBadNodeIds) {
  can::InProcessBus bus;
  can::InProcessChannel ch(bus, {});
  EXPECT_THROW(CspBus(ch, {{0, {}}}, {}), std::invalid_argument);
  EXPECT_THROW(CspBus(ch, {{128, {}}}, {}), std::invalid_argument);
  EXPECT_THROW(CspBus(ch, {{5, {}}, {5, {}}}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace mimetic::hal::canopen
