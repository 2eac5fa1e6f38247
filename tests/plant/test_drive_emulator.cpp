// The emulated CiA 402 drive against hal's codecs and hal's master-side helpers (SdoTransaction,
// cspConfigurationSequence, Cia402Drive): NMT, SDO server, PDOs, the device state machine, the
// position loop, EMCY and the heartbeat producer / consumer. Time is passed in explicitly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mimetic/hal/canopen/cia402.hpp"
#include "mimetic/hal/canopen/drive_config.hpp"
#include "mimetic/hal/canopen/emcy.hpp"
#include "mimetic/hal/canopen/pdo.hpp"
#include "mimetic/hal/canopen/sdo.hpp"
#include "mimetic/plant/drive_emulator.hpp"
#include "plant_test_support.hpp"

namespace mimetic::plant {
namespace {

using namespace hal::canopen;
using hal::can::CanFrame;
using test::RecordingSink;

constexpr std::uint8_t kNode = 3;
constexpr std::uint8_t kMaster = 127;
constexpr std::uint64_t kMs = 1'000'000;

DriveParams testParams() {
  DriveParams p;
  p.node = kNode;
  p.scale.countsPerRev = 131072;
  p.scale.gearRatio = 50;
  p.scale.ratedTorqueNm = 0.32;
  p.initialJointRad = 0.3;  // not zero: the master must re-seed from the measured position
  return p;
}

CspDriveSettings testSettings() {
  CspDriveSettings s;
  s.node = kNode;
  s.heartbeatProducerMs = 100;
  s.masterNodeId = kMaster;
  s.heartbeatConsumerMs = 300;
  s.interpolationPeriodMs = 2;
  return s;
}

class DriveTest : public ::testing::Test {
 protected:
  DriveEmulator drive{testParams()};
  RecordingSink out;
  std::uint64_t now = 10'000 * kMs;

  void boot() {
    drive.poll(now, out);
    out.clear();
  }
  /// Sends `frame`, returns what the drive answered.
  std::vector<CanFrame> send(const CanFrame& frame) {
    out.clear();
    drive.onFrame(frame, now, out);
    return out.frames;
  }
  SdoResponse sdo(const CanFrame& request) {
    const auto replies = send(request);
    SdoResponse r;
    EXPECT_EQ(replies.size(), 1u);
    if (!replies.empty()) {
      EXPECT_EQ(decodeSdoResponse(replies[0], kNode, r), FrameStatus::Ok);
    }
    return r;
  }
  std::uint32_t abortOf(const CanFrame& request) {
    const SdoResponse r = sdo(request);
    EXPECT_EQ(r.kind, SdoResponseKind::Abort);
    return r.abortCode;
  }
  std::uint32_t read(std::uint16_t index, std::uint8_t sub) {
    const SdoResponse r = sdo(sdoUploadRequest(kNode, index, sub));
    EXPECT_EQ(r.kind, SdoResponseKind::UploadData) << std::hex << index;
    return r.value;
  }
  /// Runs the master's configuration sequence through SdoTransaction; every step must succeed.
  void configure() {
    for (const SdoStep& step : cspConfigurationSequence(testSettings())) {
      SCOPED_TRACE(step.what);
      SdoTransaction t;
      SdoRequest req;
      req.access = step.access == SdoStep::Access::Write ? SdoRequest::Access::Write
                                                         : SdoRequest::Access::Read;
      req.node = kNode;
      req.index = step.index;
      req.subIndex = step.subIndex;
      req.size = step.size;
      req.value = step.value;
      for (const CanFrame& f : send(t.start(req, now, 100 * kMs))) t.onFrame(f);
      ASSERT_EQ(t.state(), SdoTransaction::State::Done) << t.describe();
      if (step.access == SdoStep::Access::ReadVerify) {
        EXPECT_EQ(t.value(), step.value);
      }
    }
  }
  void start() { EXPECT_TRUE(send(nmtFrame(NmtCommand::Start, kNode)).empty()); }
  struct Feedback {
    Tpdo1 t1;
    Tpdo2 t2;
    std::size_t frames = 0;
  };
  /// One cycle as the master runs it: RPDO1, then SYNC; decodes the TPDOs.
  Feedback cycle(std::uint16_t controlword, std::int32_t target) {
    send(encodeRpdo1(kNode, {controlword, target}));
    EXPECT_TRUE(out.frames.empty());  // synchronous RPDO: nothing until the SYNC
    now += 2 * kMs;
    const auto frames = send(syncFrame());
    Feedback fb;
    fb.frames = frames.size();
    for (const CanFrame& f : frames) {
      decodeTpdo1(f, kNode, fb.t1);
      decodeTpdo2(f, kNode, fb.t2);
    }
    return fb;
  }
  /// Boots, configures, starts and enables with hal's Cia402Drive; returns the last feedback.
  Feedback enable() {
    boot();
    configure();
    start();
    Cia402Drive master(500 * kMs);
    master.setTarget(Cia402Target::OperationEnabled, now);
    Feedback fb = cycle(0, drive.positionCounts());
    for (int i = 0; i < 20; ++i) {
      const auto o = master.step(fb.t1.statusword, fb.t1.positionActual, fb.t1.positionActual, now);
      if (o.status == Cia402Drive::Status::Reached) break;
      fb = cycle(o.controlword, o.targetPosition);
    }
    EXPECT_EQ(drive.cia402State(), Cia402State::OperationEnabled);
    return fb;
  }
};

TEST_F(DriveTest, FirstPollSendsBootUpAndEntersPreOperational) {
  EXPECT_EQ(drive.nmtState(), NmtState::BootUp);
  EXPECT_TRUE(send(syncFrame()).empty());  // initialising: deaf
  drive.poll(now, out);
  ASSERT_EQ(out.size(), 1u);
  Heartbeat hb;
  ASSERT_EQ(decodeHeartbeat(out.frames[0], hb), FrameStatus::Ok);
  EXPECT_EQ(out.frames[0].id, 0x700u + kNode);
  EXPECT_EQ(hb.state, NmtState::BootUp);
  EXPECT_EQ(drive.nmtState(), NmtState::PreOperational);
}

TEST_F(DriveTest, ResetCommunicationSendsBootUpAndRestoresCommunicationObjects) {
  boot();
  configure();
  EXPECT_EQ(read(0x1017, 0), 100u);
  start();
  const auto replies = send(nmtFrame(NmtCommand::ResetCommunication, 0));  // all nodes
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].id, 0x700u + kNode);
  EXPECT_EQ(replies[0].length, 1);
  EXPECT_EQ(replies[0].data[0], 0x00);
  EXPECT_EQ(drive.nmtState(), NmtState::PreOperational);
  EXPECT_EQ(read(0x1017, 0), 0u);                // factory
  EXPECT_EQ(read(0x1A00, 0), 1u);                // factory TPDO1 mapping: statusword only
  EXPECT_EQ(read(0x1800, 1), tpdoId(1, kNode));  // valid again
  EXPECT_EQ(read(0x6061, 0), 8u);                // the application keeps its mode
  // Reset node restores the application objects too.
  send(nmtFrame(NmtCommand::ResetNode, kNode));
  EXPECT_EQ(read(0x6061, 0), 0u);
}

TEST_F(DriveTest, NmtForAnotherNodeIsIgnored) {
  boot();
  EXPECT_TRUE(send(nmtFrame(NmtCommand::ResetCommunication, kNode + 1)).empty());
  send(nmtFrame(NmtCommand::Start, kNode + 1));
  EXPECT_EQ(drive.nmtState(), NmtState::PreOperational);
}

TEST_F(DriveTest, EveryStepOfTheCspConfigurationIsAcknowledged) {
  boot();
  configure();
  EXPECT_EQ(read(0x6061, 0), 8u);
  EXPECT_EQ(read(0x1A00, 0), 2u);
  EXPECT_EQ(read(0x1A00, 2), pdoMappingEntry(0x6064, 0, 32));
  EXPECT_EQ(read(0x1A01, 1), pdoMappingEntry(0x606C, 0, 32));
  EXPECT_EQ(read(0x1600, 2), pdoMappingEntry(0x607A, 0, 32));
  EXPECT_EQ(read(0x1016, 1), 127u << 16 | 300u);
  EXPECT_EQ(read(0x60C2, 2), 0xFDu);                      // -3
  EXPECT_EQ(read(0x1401, 1) & 0x80000000u, 0x80000000u);  // RPDO2 stays disabled
}

TEST_F(DriveTest, IdentityAndProfileObjectsRead) {
  boot();
  EXPECT_EQ(read(0x1000, 0), kDeviceType);
  EXPECT_EQ(read(0x1001, 0), 0u);
  EXPECT_EQ(read(0x1018, 0), 4u);
  EXPECT_EQ(read(0x1018, 1), kVendorId);
  EXPECT_EQ(read(0x1018, 4), kNode);
  EXPECT_EQ(read(0x6076, 0), 320u);  // mNm
  EXPECT_EQ(static_cast<std::int32_t>(read(0x6064, 0)), drive.positionCounts());
  EXPECT_EQ(decodeStatusword(static_cast<std::uint16_t>(read(0x6041, 0))),
            Cia402State::SwitchOnDisabled);
  EXPECT_EQ(read(0x606C, 0), 0u);
  EXPECT_EQ(read(0x6077, 0), 0u);
}

TEST_F(DriveTest, SdoErrorBranchesAbortWithTheirCode) {
  boot();
  auto code = [](SdoAbort a) { return static_cast<std::uint32_t>(a); };
  EXPECT_EQ(abortOf(sdoUploadRequest(kNode, 0x2000, 0)), code(SdoAbort::NoObject));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x2000, 0, 1, 1)), code(SdoAbort::NoObject));
  EXPECT_EQ(abortOf(sdoUploadRequest(kNode, 0x1018, 7)), code(SdoAbort::NoSubIndex));
  EXPECT_EQ(abortOf(sdoUploadRequest(kNode, 0x1800, 4)), code(SdoAbort::NoSubIndex));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x6041, 0, 0, 2)), code(SdoAbort::ReadOnly));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1000, 0, 0, 4)), code(SdoAbort::ReadOnly));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x6060, 0, 8, 2)), code(SdoAbort::LengthMismatch));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1017, 0, 100, 4)), code(SdoAbort::LengthMismatch));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x6060, 0, 1, 1)), code(SdoAbort::ValueRange));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x6060, 0, 0, 1)), code(SdoAbort::ValueRange));
  EXPECT_EQ(read(0x6061, 0), 0u);  // a refused write changes nothing
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x60C2, 1, 0, 1)), code(SdoAbort::ValueRange));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x60C2, 2, 5, 1)), code(SdoAbort::ValueRange));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1016, 1, 200u << 16 | 300u, 4)),
            code(SdoAbort::ValueRange));
  // PDO rules: a valid PDO keeps its identifier and its mapping; reserved transmission types.
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1800, 1, 0x190, 4)), code(SdoAbort::ValueRange));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1800, 1, 0x20000183, 4)),
            code(SdoAbort::ValueRange));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1A00, 0, 0, 1)), code(SdoAbort::UnsupportedAccess));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1800, 2, 245, 1)), code(SdoAbort::ValueRange));
  // Disabled, mapping cleared: entries must be mappable in the PDO's direction, size matching.
  EXPECT_EQ(sdo(sdoDownloadRequest(kNode, 0x1400, 1, 0x80000000u | 0x203, 4)).kind,
            SdoResponseKind::DownloadAck);
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1600, 1, pdoMappingEntry(0x607A, 0, 32), 4)),
            code(SdoAbort::UnsupportedAccess));  // count still 1: clear it first
  EXPECT_EQ(sdo(sdoDownloadRequest(kNode, 0x1600, 0, 0, 1)).kind, SdoResponseKind::DownloadAck);
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1600, 1, pdoMappingEntry(0x6041, 0, 16), 4)),
            code(SdoAbort::CannotMap));  // a TPDO object in an RPDO
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1600, 1, pdoMappingEntry(0x607A, 0, 16), 4)),
            code(SdoAbort::CannotMap));  // wrong length
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1600, 1, pdoMappingEntry(0x1017, 0, 16), 4)),
            code(SdoAbort::CannotMap));  // not mappable
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1600, 0, 9, 1)), code(SdoAbort::PdoLengthExceeded));
  for (std::uint8_t k = 1; k <= 3; ++k) {
    sdo(sdoDownloadRequest(kNode, 0x1600, k, pdoMappingEntry(0x607A, 0, 32), 4));
  }
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1600, 0, 3, 1)),
            code(SdoAbort::PdoLengthExceeded));  // 96 bits
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x1600, 0, 4, 1)),
            code(SdoAbort::CannotMap));  // entry 4 is empty
  // Protocol: unknown command specifier, segmented download.
  CanFrame bad = sdoUploadRequest(kNode, 0x1000, 0);
  bad.data[0] = 0xE0;
  EXPECT_EQ(abortOf(bad), code(SdoAbort::UnknownCommand));
  CanFrame segmented = sdoDownloadRequest(kNode, 0x1017, 0, 100, 2);
  segmented.data[0] = 0x21;  // initiate download, size indicated, not expedited
  EXPECT_EQ(abortOf(segmented), code(SdoAbort::UnsupportedAccess));
  // A client abort and a short frame get no answer.
  EXPECT_TRUE(send(sdoAbortFrame(sdoRxId(kNode), 0x1017, 0, 0x05040000)).empty());
  CanFrame shortFrame = sdoUploadRequest(kNode, 0x1000, 0);
  shortFrame.length = 4;
  EXPECT_TRUE(send(shortFrame).empty());
  EXPECT_GE(drive.sdoAbortsSent(), 20u);
}

TEST_F(DriveTest, InjectedSdoAbortAnswersTheNextAccessOnce) {
  boot();
  ASSERT_TRUE(drive.injectSdoAbort(0x6060, 0, static_cast<std::uint32_t>(SdoAbort::HardwareError)));
  EXPECT_EQ(abortOf(sdoDownloadRequest(kNode, 0x6060, 0, 8, 1)),
            static_cast<std::uint32_t>(SdoAbort::HardwareError));
  EXPECT_EQ(read(0x6061, 0), 0u);  // the aborted write did not happen
  EXPECT_EQ(sdo(sdoDownloadRequest(kNode, 0x6060, 0, 8, 1)).kind, SdoResponseKind::DownloadAck);
  // Reads are accesses too, and objects that do not exist can be "aborted" as well.
  drive.injectSdoAbort(0x1018, 1, 0x08000000);
  EXPECT_EQ(abortOf(sdoUploadRequest(kNode, 0x1018, 1)), 0x08000000u);
  EXPECT_EQ(read(0x1018, 1), kVendorId);
  for (std::size_t i = 0; i < kMaxSdoAbortInjections; ++i) {
    EXPECT_TRUE(drive.injectSdoAbort(0x2000, 0, 0x08000000));
  }
  EXPECT_FALSE(drive.injectSdoAbort(0x2000, 0, 0x08000000));
}

TEST_F(DriveTest, NoPdoBeforeNmtStart) {
  boot();
  configure();
  EXPECT_TRUE(send(encodeRpdo1(kNode, {controlword::kShutdown, 0})).empty());
  EXPECT_TRUE(send(syncFrame()).empty());
  EXPECT_EQ(drive.cia402State(), Cia402State::SwitchOnDisabled);  // the RPDO was not acted on
  EXPECT_EQ(drive.syncCount(), 0u);
  start();
  EXPECT_EQ(drive.nmtState(), NmtState::Operational);
  const auto frames = send(syncFrame());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].id, tpdoId(1, kNode));
  EXPECT_EQ(frames[1].id, tpdoId(2, kNode));
  Tpdo1 t1;
  ASSERT_EQ(decodeTpdo1(frames[0], kNode, t1), FrameStatus::Ok);
  EXPECT_EQ(t1.positionActual, drive.positionCounts());
  EXPECT_EQ(decodeStatusword(t1.statusword), Cia402State::SwitchOnDisabled);
  // Stopped: no PDO, no SDO.
  send(nmtFrame(NmtCommand::Stop, kNode));
  EXPECT_TRUE(send(syncFrame()).empty());
  EXPECT_TRUE(send(sdoUploadRequest(kNode, 0x1000, 0)).empty());
  send(nmtFrame(NmtCommand::EnterPreOperational, kNode));
  EXPECT_EQ(read(0x1000, 0), kDeviceType);
}

TEST_F(DriveTest, FactoryMappingSendsNoCyclicPdo) {
  boot();
  start();  // factory TPDO1 is event-driven (type 255): not sent on SYNC
  EXPECT_TRUE(send(syncFrame()).empty());
  EXPECT_EQ(drive.syncCount(), 1u);
}

TEST_F(DriveTest, EnableSequenceWalksTheCia402States) {
  boot();
  configure();
  start();
  const std::int32_t here = drive.positionCounts();
  struct Step {
    std::uint16_t controlword;
    Cia402State expected;
  };
  const Step steps[] = {
      {controlword::kDisableVoltage, Cia402State::SwitchOnDisabled},
      {controlword::kShutdown, Cia402State::ReadyToSwitchOn},
      {controlword::kSwitchOn, Cia402State::SwitchedOn},
      {controlword::kEnableOperation, Cia402State::OperationEnabled},
      {controlword::kDisableOperation, Cia402State::SwitchedOn},
      {controlword::kEnableOperation, Cia402State::OperationEnabled},
      {controlword::kQuickStop, Cia402State::QuickStopActive},
      {controlword::kEnableOperation, Cia402State::OperationEnabled},
      {controlword::kShutdown, Cia402State::ReadyToSwitchOn},
      {controlword::kEnableOperation, Cia402State::SwitchedOn},  // one transition per cycle
      {controlword::kEnableOperation, Cia402State::OperationEnabled},
      {controlword::kDisableVoltage, Cia402State::SwitchOnDisabled},
  };
  for (const Step& s : steps) {
    const Feedback fb = cycle(s.controlword, here);
    ASSERT_EQ(fb.frames, 2u);
    EXPECT_EQ(decodeStatusword(fb.t1.statusword), s.expected)
        << "controlword 0x" << std::hex << s.controlword << " statusword 0x" << fb.t1.statusword;
  }
  // The exact statuswords of the table (with voltage enabled and remote).
  EXPECT_EQ(cycle(controlword::kShutdown, here).t1.statusword & 0x6F, 0x21);
  EXPECT_EQ(cycle(controlword::kSwitchOn, here).t1.statusword & 0x7F, 0x33);
  const std::uint16_t enabled = cycle(controlword::kEnableOperation, here).t1.statusword;
  EXPECT_EQ(enabled & 0x7F, 0x37);
  EXPECT_NE(enabled & statusbits::kFollowsTarget, 0);
  EXPECT_NE(enabled & statusbits::kTargetReached, 0);
}

TEST_F(DriveTest, MasterStateMachineReachesOperationEnabledWithoutAJump) {
  const std::int32_t start = drive.positionCounts();
  EXPECT_NE(start, 0);
  const Feedback fb = enable();
  EXPECT_EQ(decodeStatusword(fb.t1.statusword), Cia402State::OperationEnabled);
  EXPECT_EQ(fb.t1.positionActual, start);
}

TEST_F(DriveTest, PositionLoopConvergesToAStepWithoutOvershoot) {
  enable();
  const std::int32_t from = drive.positionCounts();
  const double cpr = testParams().scale.countsPerRadian();
  const auto step = static_cast<std::int32_t>(std::lround(0.1 * cpr));
  const std::int32_t target = from + step;
  double peak = from;
  bool sawVelocity = false;
  bool sawTorque = false;
  for (int i = 0; i < 250; ++i) {  // 0.5 s at 2 ms: about 30 time constants 1 / wn
    const Feedback fb = cycle(controlword::kEnableOperation, target);
    peak = std::max(peak, static_cast<double>(fb.t1.positionActual));
    sawVelocity = sawVelocity || fb.t2.velocityActual > 0;
    sawTorque = sawTorque || fb.t2.torqueActual > 0;
    EXPECT_EQ(decodeStatusword(fb.t1.statusword), Cia402State::OperationEnabled);
  }
  EXPECT_NEAR(drive.positionCounts(), target, 2);
  EXPECT_LE(peak - target, 0.02 * step) << "overshoot";
  EXPECT_TRUE(sawVelocity);
  EXPECT_TRUE(sawTorque);
  EXPECT_NEAR(drive.positionRad(), 0.4, 1e-5);
  const Feedback settled = cycle(controlword::kEnableOperation, target);
  EXPECT_NE(settled.t1.statusword & statusbits::kTargetReached, 0);
  EXPECT_EQ(settled.t2.torqueActual, 0);
}

TEST_F(DriveTest, VelocityLimitBoundsAFarStep) {
  enable();
  const double cpr = testParams().scale.countsPerRadian();
  const std::int32_t target = drive.positionCounts() + static_cast<std::int32_t>(2.0 * cpr);
  Feedback fb;
  for (int i = 0; i < 50; ++i) fb = cycle(controlword::kEnableOperation, target);
  const double limit = DriveDynamics{}.maxVelocityRadPerS * cpr;
  EXPECT_NEAR(fb.t2.velocityActual, limit, 1.0);
  EXPECT_NE(fb.t1.statusword & statusbits::kInternalLimit, 0);
}

TEST_F(DriveTest, PositionHoldsOutsideOperationEnabled) {
  boot();
  configure();
  start();
  const std::int32_t here = drive.positionCounts();
  cycle(controlword::kShutdown, here + 100000);
  for (int i = 0; i < 20; ++i) cycle(controlword::kSwitchOn, here + 100000);
  EXPECT_EQ(drive.cia402State(), Cia402State::SwitchedOn);
  EXPECT_EQ(drive.positionCounts(), here);
}

TEST_F(DriveTest, OperationEnabledWithoutCspModeDoesNotMove) {
  boot();
  start();  // not configured: 0x6060 = 0; drive the controlword by SDO
  const std::int32_t here = drive.positionCounts();
  for (std::uint16_t cw :
       {controlword::kShutdown, controlword::kSwitchOn, controlword::kEnableOperation}) {
    EXPECT_EQ(sdo(sdoDownloadRequest(kNode, 0x6040, 0, cw, 2)).kind, SdoResponseKind::DownloadAck);
  }
  EXPECT_EQ(drive.cia402State(), Cia402State::OperationEnabled);
  sdo(sdoDownloadRequest(kNode, 0x607A, 0, static_cast<std::uint32_t>(here + 50000), 4));
  for (int i = 0; i < 20; ++i) send(syncFrame());
  EXPECT_EQ(drive.positionCounts(), here);
  EXPECT_EQ(drive.statusword() & statusbits::kFollowsTarget, 0);
}

TEST_F(DriveTest, InjectedFaultSendsEmcyAndFaultResetClearsIt) {
  enable();
  out.clear();
  drive.injectFault(0x2310, out);  // continuous over-current
  ASSERT_EQ(out.size(), 1u);
  Emergency e;
  ASSERT_EQ(decodeEmcy(out.frames[0], e), FrameStatus::Ok);
  EXPECT_EQ(e.node, kNode);
  EXPECT_EQ(e.errorCode, 0x2310);
  EXPECT_EQ(e.errorRegister, 0x03);  // generic + current
  EXPECT_EQ(read(0x603F, 0), 0x2310u);
  const std::int32_t here = drive.positionCounts();
  Feedback fb = cycle(controlword::kEnableOperation, here + 100000);
  EXPECT_EQ(decodeStatusword(fb.t1.statusword), Cia402State::Fault);
  EXPECT_EQ(fb.t1.positionActual, here);  // a faulted drive does not follow
  // 0x0F -> 0x80 is a rising edge of bit 7: transition 15.
  fb = cycle(controlword::kFaultReset, here);
  EXPECT_EQ(decodeStatusword(fb.t1.statusword), Cia402State::SwitchOnDisabled);
  EXPECT_EQ(read(0x603F, 0), 0u);
}

TEST_F(DriveTest, FaultResetNeedsARisingEdgeOfBit7) {
  enable();
  const std::int32_t here = drive.positionCounts();
  cycle(controlword::kFaultReset, here);  // bit 7 high before the fault: no edge later
  out.clear();
  drive.injectFault(0x5000, out);
  EXPECT_EQ(decodeStatusword(cycle(controlword::kFaultReset, here).t1.statusword),
            Cia402State::Fault);
  EXPECT_EQ(decodeStatusword(cycle(controlword::kDisableVoltage, here).t1.statusword),
            Cia402State::Fault);
  send(encodeRpdo1(kNode, {controlword::kFaultReset, here}));
  now += 2 * kMs;
  const auto frames = send(syncFrame());
  ASSERT_EQ(frames.size(), 3u);  // EMCY "error reset", TPDO1, TPDO2
  Emergency e;
  ASSERT_EQ(decodeEmcy(frames[0], e), FrameStatus::Ok);
  EXPECT_EQ(e.errorCode, 0x0000);
  EXPECT_EQ(e.errorRegister, 0x00);
  Tpdo1 t1;
  ASSERT_EQ(decodeTpdo1(frames[1], kNode, t1), FrameStatus::Ok);
  EXPECT_EQ(decodeStatusword(t1.statusword), Cia402State::SwitchOnDisabled);
  EXPECT_EQ(read(0x1001, 0), 0u);
}

TEST_F(DriveTest, HeartbeatConsumerLossSendsEmcy8130AndFaults) {
  enable();
  out.clear();
  drive.poll(now, out);  // consumer not armed yet: no heartbeat of the master seen
  now += 1000 * kMs;
  out.clear();
  drive.poll(now, out);
  for (const CanFrame& f : out.frames) EXPECT_NE(f.id, emcyId(kNode));
  send(heartbeatFrame(kMaster, NmtState::Operational));
  const std::uint64_t last = now;
  now = last + 300 * kMs;  // exactly the consumer time: not late yet
  out.clear();
  drive.poll(now, out);
  for (const CanFrame& f : out.frames) EXPECT_NE(f.id, emcyId(kNode));
  now = last + 301 * kMs;
  out.clear();
  drive.poll(now, out);
  std::size_t emcys = 0;
  for (const CanFrame& f : out.frames) {
    Emergency e;
    if (decodeEmcy(f, e) != FrameStatus::Ok) continue;
    ++emcys;
    EXPECT_EQ(e.errorCode, kEmcyHeartbeat);
    EXPECT_EQ(emcyClass(e.errorCode), EmcyClass::Monitoring);
    EXPECT_EQ(e.errorRegister, 0x11);
  }
  EXPECT_EQ(emcys, 1u);
  EXPECT_EQ(drive.cia402State(), Cia402State::Fault);
  now += 1000 * kMs;  // reported once
  out.clear();
  drive.poll(now, out);
  for (const CanFrame& f : out.frames) EXPECT_NE(f.id, emcyId(kNode));
}

TEST_F(DriveTest, HeartbeatProducerFollows0x1017AndCanBeStopped) {
  boot();
  sdo(sdoDownloadRequest(kNode, 0x1017, 0, 100, 2));
  const std::uint64_t t0 = now;
  auto heartbeatsAt = [&](std::uint64_t t) {
    out.clear();
    drive.poll(t, out);
    std::size_t n = 0;
    for (const CanFrame& f : out.frames) {
      Heartbeat hb;
      if (decodeHeartbeat(f, hb) == FrameStatus::Ok && hb.node == kNode) {
        EXPECT_EQ(hb.state, NmtState::PreOperational);
        ++n;
      }
    }
    return n;
  };
  EXPECT_EQ(heartbeatsAt(t0 + 99 * kMs), 0u);
  EXPECT_EQ(heartbeatsAt(t0 + 100 * kMs), 1u);
  EXPECT_EQ(heartbeatsAt(t0 + 150 * kMs), 0u);
  drive.setHeartbeatStopped(true);
  EXPECT_EQ(heartbeatsAt(t0 + 200 * kMs), 0u);
  drive.setHeartbeatStopped(false);
  EXPECT_EQ(heartbeatsAt(t0 + 300 * kMs), 1u);
  EXPECT_EQ(heartbeatsAt(t0 + 10'000 * kMs), 1u);  // no burst after a long gap
  drive.setHeartbeatStopped(true);
  EXPECT_TRUE(send(nmtFrame(NmtCommand::ResetCommunication, 0)).empty());  // no boot-up either
}

TEST_F(DriveTest, ShortRpdoIsDroppedWithEmcy8210) {
  enable();
  CanFrame f = encodeRpdo1(kNode, {controlword::kDisableVoltage, 0});
  f.length = 4;
  const auto replies = send(f);
  ASSERT_EQ(replies.size(), 1u);
  Emergency e;
  ASSERT_EQ(decodeEmcy(replies[0], e), FrameStatus::Ok);
  EXPECT_EQ(e.errorCode, kEmcyPdoLength);
  send(syncFrame());
  EXPECT_EQ(drive.cia402State(), Cia402State::OperationEnabled);  // the short RPDO was not used
}

TEST(DriveEmulatorParams, InvalidParametersAreRefused) {
  DriveParams p = testParams();
  p.node = 0;
  EXPECT_THROW(DriveEmulator{p}, std::invalid_argument);
  p = testParams();
  p.scale.gearRatio = 0;
  EXPECT_THROW(DriveEmulator{p}, std::invalid_argument);
  p = testParams();
  p.dynamics.naturalFrequencyRadPerS = -1;
  EXPECT_THROW(DriveEmulator{p}, std::invalid_argument);
  p = testParams();
  p.initialJointRad = 1e6;  // 1e12 counts
  EXPECT_THROW(DriveEmulator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace mimetic::plant
