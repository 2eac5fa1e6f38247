// CiA 301 codecs: identifiers, NMT, heartbeat, expedited SDO (frames, aborts, transaction),
// PDO round trips, EMCY, the CSP configuration sequence. One test per decode error branch.
#include <gtest/gtest.h>

#include <set>

#include "alloc_guard.hpp"
#include "can_frames.hpp"
#include "mimetic/hal/canopen/cob_id.hpp"
#include "mimetic/hal/canopen/drive_config.hpp"
#include "mimetic/hal/canopen/emcy.hpp"
#include "mimetic/hal/canopen/pdo.hpp"
#include "mimetic/hal/canopen/sdo.hpp"

namespace mimetic::hal::canopen {
namespace {

CanFrame classic(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  return test::canFrame(id, bytes);
}

TEST(CobId, PredefinedConnectionSet) {
  EXPECT_EQ(emcyId(5), 0x085u);
  EXPECT_EQ(tpdoId(1, 5), 0x185u);
  EXPECT_EQ(tpdoId(2, 5), 0x285u);
  EXPECT_EQ(tpdoId(3, 5), 0x385u);
  EXPECT_EQ(tpdoId(4, 5), 0x485u);
  EXPECT_EQ(rpdoId(1, 5), 0x205u);
  EXPECT_EQ(rpdoId(2, 5), 0x305u);
  EXPECT_EQ(rpdoId(3, 5), 0x405u);
  EXPECT_EQ(rpdoId(4, 5), 0x505u);
  EXPECT_EQ(sdoTxId(5), 0x585u);
  EXPECT_EQ(sdoRxId(5), 0x605u);
  EXPECT_EQ(heartbeatId(5), 0x705u);
  EXPECT_FALSE(isValidNodeId(0));
  EXPECT_TRUE(isValidNodeId(1));
  EXPECT_TRUE(isValidNodeId(127));
  EXPECT_FALSE(isValidNodeId(128));
}

TEST(CobId, ClassifyInvertsEveryConstructor) {
  for (unsigned n = 1; n <= 127; ++n) {
    const auto node = static_cast<std::uint8_t>(n);
    for (unsigned p = 1; p <= 4; ++p) {
      const CobId t = classifyCobId(tpdoId(p, node));
      EXPECT_EQ(t.kind, CobKind::Tpdo);
      EXPECT_EQ(t.node, node);
      EXPECT_EQ(t.pdoNumber, p);
      const CobId r = classifyCobId(rpdoId(p, node));
      EXPECT_EQ(r.kind, CobKind::Rpdo);
      EXPECT_EQ(r.pdoNumber, p);
    }
    EXPECT_EQ(classifyCobId(emcyId(node)).kind, CobKind::Emcy);
    EXPECT_EQ(classifyCobId(sdoTxId(node)).kind, CobKind::SdoTx);
    EXPECT_EQ(classifyCobId(sdoRxId(node)).kind, CobKind::SdoRx);
    EXPECT_EQ(classifyCobId(heartbeatId(node)).node, node);
  }
  EXPECT_EQ(classifyCobId(0x000).kind, CobKind::Nmt);
  EXPECT_EQ(classifyCobId(0x080).kind, CobKind::Sync);
  EXPECT_EQ(classifyCobId(0x100).kind, CobKind::Unknown);  // TIME is not used here
  EXPECT_EQ(classifyCobId(0x010).kind, CobKind::Unknown);
  EXPECT_EQ(classifyCobId(0x800).kind, CobKind::Unknown);
}

TEST(Nmt, CommandFrames) {
  const CanFrame start = nmtFrame(NmtCommand::Start, 7);
  EXPECT_EQ(start.id, 0u);
  ASSERT_EQ(start.length, 2);
  EXPECT_EQ(start.data[0], 0x01);
  EXPECT_EQ(start.data[1], 7);
  EXPECT_EQ(nmtFrame(NmtCommand::Stop, 0).data[0], 0x02);
  EXPECT_EQ(nmtFrame(NmtCommand::EnterPreOperational, 0).data[0], 0x80);
  EXPECT_EQ(nmtFrame(NmtCommand::ResetNode, 0).data[0], 0x81);
  EXPECT_EQ(nmtFrame(NmtCommand::ResetCommunication, 0).data[0], 0x82);
  const CanFrame sync = syncFrame();
  EXPECT_EQ(sync.id, 0x080u);
  EXPECT_EQ(sync.length, 0);
}

TEST(Heartbeat, DecodesEveryState) {
  const std::pair<std::uint8_t, NmtState> table[] = {{0x00, NmtState::BootUp},
                                                     {0x04, NmtState::Stopped},
                                                     {0x05, NmtState::Operational},
                                                     {0x7F, NmtState::PreOperational}};
  for (const auto& [byte, state] : table) {
    Heartbeat hb;
    ASSERT_EQ(decodeHeartbeat(classic(0x70A, {byte}), hb), FrameStatus::Ok);
    EXPECT_EQ(hb.node, 10);
    EXPECT_EQ(hb.state, state);
    const CanFrame back = heartbeatFrame(10, state);
    EXPECT_EQ(back.id, 0x70Au);
    EXPECT_EQ(back.data[0], byte);
  }
}

TEST(Heartbeat, RefusesOtherIds) {
  Heartbeat hb;
  EXPECT_EQ(decodeHeartbeat(classic(0x700, {0x05}), hb), FrameStatus::WrongId);  // node 0
  EXPECT_EQ(decodeHeartbeat(classic(0x58A, {0x05}), hb), FrameStatus::WrongId);
  CanFrame ext = classic(0x70A, {0x05});
  ext.extended = true;
  EXPECT_EQ(decodeHeartbeat(ext, hb), FrameStatus::WrongId);
}

TEST(Heartbeat, RefusesRemoteFrames) {
  Heartbeat hb;
  CanFrame f = classic(0x70A, {0x05});
  f.remote = true;  // node guarding request
  EXPECT_EQ(decodeHeartbeat(f, hb), FrameStatus::WrongFormat);
}

TEST(Heartbeat, RefusesWrongLength) {
  Heartbeat hb;
  EXPECT_EQ(decodeHeartbeat(classic(0x70A, {0x05, 0x00}), hb), FrameStatus::WrongLength);
  EXPECT_EQ(decodeHeartbeat(classic(0x70A, {}), hb), FrameStatus::WrongLength);
}

TEST(Heartbeat, RefusesUnknownState) {
  Heartbeat hb;
  hb.node = 99;
  EXPECT_EQ(decodeHeartbeat(classic(0x70A, {0x85}), hb), FrameStatus::BadContent);
  EXPECT_EQ(hb.node, 99);  // untouched
}

TEST(Sdo, DownloadRequestFrames) {
  const CanFrame w4 = sdoDownloadRequest(3, 0x1017, 0x00, 0x11223344, 4);
  EXPECT_EQ(w4.id, 0x603u);
  ASSERT_EQ(w4.length, 8);
  EXPECT_EQ(w4.data[0], 0x23);
  EXPECT_EQ(w4.data[1], 0x17);
  EXPECT_EQ(w4.data[2], 0x10);
  EXPECT_EQ(w4.data[3], 0x00);
  EXPECT_EQ(w4.data[4], 0x44);
  EXPECT_EQ(w4.data[7], 0x11);
  const CanFrame w2 = sdoDownloadRequest(3, 0x6040, 0, 0xABCD, 2);
  EXPECT_EQ(w2.data[0], 0x2B);
  EXPECT_EQ(w2.data[4], 0xCD);
  EXPECT_EQ(w2.data[5], 0xAB);
  EXPECT_EQ(w2.data[6], 0x00);
  const CanFrame w1 = sdoDownloadRequest(3, 0x6060, 0, 8, 1);
  EXPECT_EQ(w1.data[0], 0x2F);
  EXPECT_EQ(w1.data[4], 8);
  const CanFrame r = sdoUploadRequest(3, 0x6061, 0);
  EXPECT_EQ(r.data[0], 0x40);
  EXPECT_EQ(r.data[1], 0x61);
  EXPECT_EQ(r.data[2], 0x60);
}

TEST(Sdo, DecodesDownloadAckUploadAndAbort) {
  SdoResponse r;
  ASSERT_EQ(decodeSdoResponse(sdoDownloadResponse(4, 0x1400, 1), 4, r), FrameStatus::Ok);
  EXPECT_EQ(r.kind, SdoResponseKind::DownloadAck);
  EXPECT_EQ(r.index, 0x1400);
  EXPECT_EQ(r.subIndex, 1);
  for (std::uint8_t size = 1; size <= 4; ++size) {
    const std::uint32_t value = 0xA1B2C3D4u & (size == 4 ? 0xFFFFFFFFu : (1u << (8 * size)) - 1);
    ASSERT_EQ(decodeSdoResponse(sdoUploadResponse(4, 0x6061, 0, value, size), 4, r),
              FrameStatus::Ok);
    EXPECT_EQ(r.kind, SdoResponseKind::UploadData);
    EXPECT_EQ(r.size, size);
    EXPECT_EQ(r.value, value);
  }
  ASSERT_EQ(decodeSdoResponse(sdoAbortFrame(0x584, 0x6060, 0, 0x06090030), 4, r), FrameStatus::Ok);
  EXPECT_EQ(r.kind, SdoResponseKind::Abort);
  EXPECT_EQ(r.abortCode, 0x06090030u);
  // Expedited, size not indicated (0x42): 4 bytes, size 0.
  ASSERT_EQ(decodeSdoResponse(classic(0x584, {0x42, 0x61, 0x60, 0, 8, 0, 0, 0}), 4, r),
            FrameStatus::Ok);
  EXPECT_EQ(r.size, 0);
  EXPECT_EQ(r.value, 8u);
}

TEST(Sdo, RefusesOtherNode) {
  SdoResponse r;
  EXPECT_EQ(decodeSdoResponse(sdoDownloadResponse(5, 0x1400, 1), 4, r), FrameStatus::WrongId);
  EXPECT_EQ(decodeSdoResponse(sdoDownloadRequest(4, 0x1400, 1, 0, 4), 4, r),
            FrameStatus::WrongId);  // our own request
}

TEST(Sdo, RefusesFdFrame) {
  SdoResponse r;
  CanFrame f = sdoDownloadResponse(4, 0x1400, 1);
  f.fd = true;
  EXPECT_EQ(decodeSdoResponse(f, 4, r), FrameStatus::WrongFormat);
}

TEST(Sdo, RefusesShortFrame) {
  SdoResponse r;
  EXPECT_EQ(decodeSdoResponse(classic(0x584, {0x60, 0x00, 0x14, 0x01}), 4, r),
            FrameStatus::WrongLength);
}

TEST(Sdo, RefusesSegmentedUpload) {
  SdoResponse r;
  EXPECT_EQ(decodeSdoResponse(classic(0x584, {0x41, 0x08, 0x10, 0, 20, 0, 0, 0}), 4, r),
            FrameStatus::BadContent);
}

TEST(Sdo, RefusesUnknownCommand) {
  SdoResponse r;
  EXPECT_EQ(decodeSdoResponse(classic(0x584, {0xA0, 0x08, 0x10, 0, 0, 0, 0, 0}), 4, r),
            FrameStatus::BadContent);
}

TEST(SdoAbort, StandardCodesAreNamed) {
  const std::pair<std::uint32_t, const char*> table[] = {
      {0x05030000, "toggle bit not alternated"},
      {0x05040000, "SDO protocol timed out"},
      {0x06010000, "unsupported access to an object"},
      {0x06020000, "object does not exist in the object dictionary"},
      {0x06040041, "object cannot be mapped to the PDO"},
      {0x06040042, "number and length of the objects to be mapped would exceed PDO length"},
      {0x06070010, "data type does not match, length of service parameter does not match"},
      {0x06090011, "sub-index does not exist"},
      {0x06090030, "invalid value for parameter (download only)"},
      {0x08000000, "general error"},
      {0x08000020, "data cannot be transferred or stored to the application"},
      {0x08000021,
       "data cannot be transferred or stored to the application because of local control"},
      {0x08000022,
       "data cannot be transferred or stored to the application because of the present device "
       "state"},
  };
  for (const auto& [code, name] : table) EXPECT_STREQ(sdoAbortName(code), name) << std::hex << code;
  EXPECT_STREQ(sdoAbortName(0x12345678), "unknown abort code");
}

TEST(SdoTransaction, WriteAcknowledged) {
  SdoTransaction t;
  const CanFrame req = t.start({SdoRequest::Access::Write, 2, 0x6060, 0, 1, 8}, 1000, 50'000'000);
  EXPECT_EQ(req.id, 0x602u);
  EXPECT_EQ(t.state(), SdoTransaction::State::Waiting);
  EXPECT_EQ(t.onFrame(heartbeatFrame(2, NmtState::PreOperational)),
            SdoTransaction::State::Waiting);  // not an SDO response: ignored
  EXPECT_EQ(t.onFrame(sdoDownloadResponse(3, 0x6060, 0)),
            SdoTransaction::State::Waiting);  // another node's
  EXPECT_EQ(t.onFrame(sdoDownloadResponse(2, 0x6060, 0)), SdoTransaction::State::Done);
  EXPECT_TRUE(t.finished());
}

TEST(SdoTransaction, ReadReturnsValue) {
  SdoTransaction t;
  t.start({SdoRequest::Access::Read, 2, 0x6061, 0, 1, 0}, 0, 50'000'000);
  EXPECT_EQ(t.onFrame(sdoUploadResponse(2, 0x6061, 0, 8, 1)), SdoTransaction::State::Done);
  EXPECT_EQ(t.value(), 8u);
}

TEST(SdoTransaction, AbortNamesNodeObjectAndCode) {
  SdoTransaction t;
  t.start({SdoRequest::Access::Write, 9, 0x6060, 0, 1, 8}, 0, 50'000'000);
  EXPECT_EQ(t.onFrame(sdoAbortFrame(sdoTxId(9), 0x6060, 0, 0x06090030)),
            SdoTransaction::State::Aborted);
  EXPECT_EQ(t.abortCode(), 0x06090030u);
  const std::string text = t.describe();
  EXPECT_NE(text.find("node 9"), std::string::npos) << text;
  EXPECT_NE(text.find("0x6060:00"), std::string::npos) << text;
  EXPECT_NE(text.find("0x06090030"), std::string::npos) << text;
  EXPECT_NE(text.find("invalid value for parameter"), std::string::npos) << text;
}

TEST(SdoTransaction, TimesOutOnlyAfterTheDeadline) {
  SdoTransaction t;
  t.start({SdoRequest::Access::Read, 4, 0x1018, 1, 4, 0}, 1'000'000, 10'000'000);
  EXPECT_EQ(t.poll(11'000'000), SdoTransaction::State::Waiting);  // exactly at the deadline
  EXPECT_EQ(t.poll(11'000'001), SdoTransaction::State::TimedOut);
  const CanFrame abort = t.abortFrame();
  EXPECT_EQ(abort.id, 0x604u);
  EXPECT_EQ(abort.data[0], 0x80);
  EXPECT_EQ(abort.data[4] | abort.data[5] << 8 | abort.data[6] << 16 | abort.data[7] << 24,
            0x05040000);
  const std::string text = t.describe();
  EXPECT_NE(text.find("node 4: SDO read 0x1018:01 timed out"), std::string::npos) << text;
  // A late response does not revive it.
  EXPECT_EQ(t.onFrame(sdoUploadResponse(4, 0x1018, 1, 1, 4)), SdoTransaction::State::TimedOut);
}

TEST(SdoTransaction, ResponseForAnotherObjectIsAProtocolError) {
  SdoTransaction t;
  t.start({SdoRequest::Access::Write, 4, 0x1400, 1, 4, 0x204}, 0, 1'000'000);
  EXPECT_EQ(t.onFrame(sdoDownloadResponse(4, 0x1400, 2)), SdoTransaction::State::ProtocolError);
  EXPECT_NE(t.describe().find("another object"), std::string::npos);
}

TEST(SdoTransaction, WrongKindOrSizeIsAProtocolError) {
  SdoTransaction w;
  w.start({SdoRequest::Access::Write, 4, 0x6060, 0, 1, 8}, 0, 1'000'000);
  EXPECT_EQ(w.onFrame(sdoUploadResponse(4, 0x6060, 0, 8, 1)), SdoTransaction::State::ProtocolError);
  SdoTransaction r;
  r.start({SdoRequest::Access::Read, 4, 0x6061, 0, 1, 0}, 0, 1'000'000);
  EXPECT_EQ(r.onFrame(sdoDownloadResponse(4, 0x6061, 0)), SdoTransaction::State::ProtocolError);
  SdoTransaction s;
  s.start({SdoRequest::Access::Read, 4, 0x6061, 0, 1, 0}, 0, 1'000'000);
  EXPECT_EQ(s.onFrame(sdoUploadResponse(4, 0x6061, 0, 8, 2)), SdoTransaction::State::ProtocolError);
  SdoTransaction m;
  m.start({SdoRequest::Access::Read, 4, 0x6061, 0, 1, 0}, 0, 1'000'000);
  EXPECT_EQ(m.onFrame(classic(0x584, {0x60, 0x61, 0x60})), SdoTransaction::State::ProtocolError);
}

TEST(Pdo, RoundTrips) {
  const Rpdo1 rp{0x000F, -123456789};
  Rpdo1 rb;
  const CanFrame rf = encodeRpdo1(12, rp);
  EXPECT_EQ(rf.id, 0x20Cu);
  EXPECT_EQ(rf.length, 6);
  EXPECT_EQ(rf.data[0], 0x0F);  // little-endian
  ASSERT_EQ(decodeRpdo1(rf, 12, rb), FrameStatus::Ok);
  EXPECT_EQ(rb.controlword, rp.controlword);
  EXPECT_EQ(rb.targetPosition, rp.targetPosition);

  const Tpdo1 t1{0x1237, 2147483647};
  Tpdo1 t1b;
  ASSERT_EQ(decodeTpdo1(encodeTpdo1(12, t1), 12, t1b), FrameStatus::Ok);
  EXPECT_EQ(t1b.statusword, t1.statusword);
  EXPECT_EQ(t1b.positionActual, t1.positionActual);

  const Tpdo2 t2{-5000000, -1000};
  Tpdo2 t2b;
  ASSERT_EQ(decodeTpdo2(encodeTpdo2(12, t2), 12, t2b), FrameStatus::Ok);
  EXPECT_EQ(t2b.velocityActual, t2.velocityActual);
  EXPECT_EQ(t2b.torqueActual, t2.torqueActual);
}

TEST(Pdo, DecodesKnownBytes) {
  Tpdo1 t;
  // statusword 0x0637, position 0x00012345
  ASSERT_EQ(decodeTpdo1(classic(0x181, {0x37, 0x06, 0x45, 0x23, 0x01, 0x00}), 1, t),
            FrameStatus::Ok);
  EXPECT_EQ(t.statusword, 0x0637);
  EXPECT_EQ(t.positionActual, 0x12345);
  Tpdo2 v;
  ASSERT_EQ(decodeTpdo2(classic(0x281, {0xFF, 0xFF, 0xFF, 0xFF, 0x18, 0xFC}), 1, v),
            FrameStatus::Ok);
  EXPECT_EQ(v.velocityActual, -1);
  EXPECT_EQ(v.torqueActual, -1000);
}

TEST(Pdo, RefusesOtherPdoOrNode) {
  Tpdo1 t;
  EXPECT_EQ(decodeTpdo1(encodeTpdo2(1, {}), 1, t), FrameStatus::WrongId);
  EXPECT_EQ(decodeTpdo1(encodeTpdo1(2, {}), 1, t), FrameStatus::WrongId);
}

TEST(Pdo, RefusesRemoteFrame) {
  Tpdo2 t;
  CanFrame f = encodeTpdo2(1, {});
  f.remote = true;
  EXPECT_EQ(decodeTpdo2(f, 1, t), FrameStatus::WrongFormat);
}

TEST(Pdo, RefusesWrongLength) {
  Rpdo1 r;
  CanFrame f = encodeRpdo1(1, {});
  f.length = 8;
  EXPECT_EQ(decodeRpdo1(f, 1, r), FrameStatus::WrongLength);
}

TEST(Pdo, CodecsDoNotAllocate) {
  test::AllocGuard guard;
  Tpdo1 t1;
  Tpdo2 t2;
  for (std::uint8_t n = 1; n <= 30; ++n) {
    const CanFrame f = encodeRpdo1(n, {0x0F, n});
    (void)decodeTpdo1(encodeTpdo1(n, {0x27, n}), n, t1);
    (void)decodeTpdo2(encodeTpdo2(n, {n, 1}), n, t2);
    EXPECT_EQ(f.length, 6);
  }
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(Emcy, DecodesCodeRegisterAndManufacturerBytes) {
  Emergency e;
  ASSERT_EQ(decodeEmcy(classic(0x08B, {0x10, 0x81, 0x11, 1, 2, 3, 4, 5}), e), FrameStatus::Ok);
  EXPECT_EQ(e.node, 11);
  EXPECT_EQ(e.errorCode, 0x8110);
  EXPECT_EQ(e.errorRegister, 0x11);
  EXPECT_EQ(e.manufacturer[0], 1);
  EXPECT_EQ(e.manufacturer[4], 5);
  EXPECT_STREQ(emcyDescription(e.errorCode), "CAN overrun (objects lost)");
  Emergency back;
  ASSERT_EQ(decodeEmcy(encodeEmcy(e), back), FrameStatus::Ok);
  EXPECT_EQ(back.errorCode, e.errorCode);
  EXPECT_EQ(back.manufacturer, e.manufacturer);
}

TEST(Emcy, ClassesOfTheCia301Table) {
  const std::pair<std::uint16_t, EmcyClass> table[] = {
      {0x0000, EmcyClass::NoError},        {0x1000, EmcyClass::Generic},
      {0x2310, EmcyClass::Current},        {0x3210, EmcyClass::Voltage},
      {0x4310, EmcyClass::Temperature},    {0x5000, EmcyClass::Hardware},
      {0x6100, EmcyClass::Software},       {0x7300, EmcyClass::Additional},
      {0x8130, EmcyClass::Monitoring},     {0x9000, EmcyClass::External},
      {0xFF00, EmcyClass::DeviceSpecific}, {0x1100, EmcyClass::Unknown},
      {0xA000, EmcyClass::Unknown},
  };
  for (const auto& [code, cls] : table) EXPECT_EQ(emcyClass(code), cls) << std::hex << code;
  EXPECT_STREQ(emcyDescription(0x8120), "CAN in error passive mode");
  EXPECT_STREQ(emcyDescription(0x8130), "life guard error or heartbeat error");
  EXPECT_STREQ(emcyDescription(0x8140), "recovered from bus off");
  EXPECT_STREQ(emcyDescription(0x4310), "temperature");
  EXPECT_STREQ(emcyDescription(0x0000), "error reset or no error");
}

TEST(Emcy, RefusesSync) {
  Emergency e;
  EXPECT_EQ(decodeEmcy(syncFrame(), e), FrameStatus::WrongId);
}

TEST(Emcy, RefusesExtendedFd) {
  Emergency e;
  CanFrame f = classic(0x08B, {0, 0, 0, 0, 0, 0, 0, 0});
  f.fd = true;
  EXPECT_EQ(decodeEmcy(f, e), FrameStatus::WrongFormat);
}

TEST(Emcy, RefusesShortFrame) {
  Emergency e;
  EXPECT_EQ(decodeEmcy(classic(0x08B, {0x10, 0x81, 0x11}), e), FrameStatus::WrongLength);
}

TEST(DriveConfig, CspSequenceMapsThePdosAndSelectsCsp) {
  const std::vector<SdoStep> steps = cspConfigurationSequence({5, 100, 127, 300, 2});
  auto find = [&](std::uint16_t index, std::uint8_t sub) -> const SdoStep* {
    const SdoStep* last = nullptr;
    for (const SdoStep& s : steps) {
      if (s.index == index && s.subIndex == sub) last = &s;
    }
    return last;
  };
  auto value = [&](std::uint16_t index, std::uint8_t sub) {
    const SdoStep* s = find(index, sub);
    EXPECT_NE(s, nullptr) << std::hex << index << ":" << int{sub};
    return s == nullptr ? 0xDEADBEEFu : s->value;
  };
  EXPECT_EQ(value(0x1600, 1), 0x60400010u);
  EXPECT_EQ(value(0x1600, 2), 0x607A0020u);
  EXPECT_EQ(value(0x1600, 0), 2u);  // the last write of the count
  EXPECT_EQ(value(0x1A00, 1), 0x60410010u);
  EXPECT_EQ(value(0x1A00, 2), 0x60640020u);
  EXPECT_EQ(value(0x1A01, 1), 0x606C0020u);
  EXPECT_EQ(value(0x1A01, 2), 0x60770010u);
  EXPECT_EQ(value(0x1400, 2), 1u);
  EXPECT_EQ(value(0x1800, 2), 1u);
  EXPECT_EQ(value(0x1801, 2), 1u);
  EXPECT_EQ(value(0x1400, 1), 0x205u);  // enabled last
  EXPECT_EQ(value(0x1800, 1), 0x185u);
  EXPECT_EQ(value(0x1801, 1), 0x285u);
  EXPECT_EQ(value(0x1802, 1), 0x80000385u);  // unused PDOs stay disabled
  EXPECT_EQ(value(0x1803, 1), 0x80000485u);
  EXPECT_EQ(value(0x1401, 1), 0x80000305u);
  EXPECT_EQ(value(0x1017, 0), 100u);
  EXPECT_EQ(value(0x1016, 1), (127u << 16) | 300u);
  EXPECT_EQ(value(0x60C2, 1), 2u);
  EXPECT_EQ(value(0x60C2, 2), 0xFDu);  // -3: milliseconds
  EXPECT_EQ(value(0x6060, 0), 8u);
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps.back().access, SdoStep::Access::ReadVerify);
  EXPECT_EQ(steps.back().index, 0x6061);
  EXPECT_EQ(steps.back().value, 8u);
  // Every mapping is written only while its PDO is disabled and its count is 0.
  std::set<std::uint16_t> disabled;
  std::set<std::uint16_t> mappingOpen;
  for (const SdoStep& s : steps) {
    EXPECT_TRUE(s.size == 1 || s.size == 2 || s.size == 4);
    EXPECT_NE(std::string(s.what), "");
    const unsigned hi = s.index & 0xFF00u;
    if ((hi == 0x1400 || hi == 0x1800) && s.subIndex == 1) {  // PDO COB-ID
      if ((s.value & 0x80000000u) != 0) {
        disabled.insert(s.index);
      } else {
        disabled.erase(s.index);
      }
    }
    if (hi == 0x1600 || hi == 0x1A00) {  // PDO mapping
      const auto comm = static_cast<std::uint16_t>(s.index - 0x200);
      EXPECT_TRUE(disabled.count(comm) == 1) << std::hex << s.index;
      if (s.subIndex == 0) {
        if (s.value == 0) {
          mappingOpen.insert(s.index);
        } else {
          mappingOpen.erase(s.index);
        }
      } else {
        EXPECT_TRUE(mappingOpen.count(s.index) == 1) << std::hex << s.index;
      }
    }
  }
  EXPECT_TRUE(mappingOpen.empty());
}

TEST(DriveConfig, NoConsumerWithoutMasterHeartbeat) {
  for (const SdoStep& s : cspConfigurationSequence({5, 100, 0, 0, 2})) EXPECT_NE(s.index, 0x1016);
}

}  // namespace
}  // namespace mimetic::hal::canopen
