// ATI NETCANOEM: identifiers, READ_SG replies, calibration read, wrench against a hand-computed
// example, bias, saturation, status errors, timeouts, and every decode error branch.
#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "can_frames.hpp"
#include "mimetic/hal/ft/netcanoem.hpp"

namespace mimetic::hal::ft {
namespace {

constexpr std::uint8_t kBase = 0x01;

CanFrame raw(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  return test::canFrame(id, bytes);
}

// The hand-computed example: rows Fx..Tz of C, counts per force 100, per torque 1000.
const std::array<std::array<float, 6>, 6> kMatrix{{
    {2, 0, 0, 0, 0, 1},
    {0, 4, 0, 0, 0, 0},
    {1, 1, 1, 1, 1, 1},
    {0, 0, 0, 10, 0, 0},
    {0, 0, 0, 0, -2, 0},
    {0.5f, 0, 0, 0, 0, 0},
}};

FtCalibration readCalibration(std::uint8_t forceUnit = 2, std::uint8_t torqueUnit = 3) {
  CalibrationReader reader(kBase);
  // serial
  EXPECT_EQ(reader.request().id, 0x015u);
  EXPECT_EQ(reader.onFrame(reader.request()), FrameStatus::WrongId);  // own request echoed
  EXPECT_EQ(reader.onFrame(raw(0x015, {'F', 'T', '1', '2', '3', '4', '5', 0})), FrameStatus::Ok);
  // counts per unit
  EXPECT_EQ(reader.request().id, 0x017u);
  EXPECT_EQ(reader.onFrame(encodeCountsPerUnit(kBase, 100, 1000)), FrameStatus::Ok);
  // unit codes
  EXPECT_EQ(reader.request().id, 0x018u);
  EXPECT_EQ(reader.onFrame(encodeUnitCodes(kBase, forceUnit, torqueUnit)), FrameStatus::Ok);
  for (std::uint8_t axis = 0; axis < 6; ++axis) {
    const CanFrame req = reader.request();
    EXPECT_EQ(req.id, 0x012u);
    EXPECT_EQ(req.length, 1);
    EXPECT_EQ(req.data[0], axis);
    EXPECT_EQ(reader.onFrame(req), FrameStatus::WrongId);
    for (int part : {2, 0, 1}) {  // any order
      EXPECT_EQ(reader.onFrame(encodeMatrixPart(kBase, part, kMatrix[axis])), FrameStatus::Ok);
    }
  }
  EXPECT_TRUE(reader.done());
  EXPECT_STREQ(reader.serial().data(), "FT12345");
  return reader.calibration();
}

Gauges gauges(std::int16_t a, std::int16_t b, std::int16_t c, std::int16_t d, std::int16_t e,
              std::int16_t f) {
  return {a, b, c, d, e, f};
}

NetCanOemReader::Status read(NetCanOemReader& r, const Gauges& g, std::uint16_t status = 0,
                             std::uint64_t now = 0) {
  const CanFrame req = r.start(now);
  EXPECT_EQ(req.id, netCanOemId(r.baseId(), Opcode::ReadSg));
  EXPECT_EQ(req.length, 0);
  r.onFrame(req);  // a looped-back request is ignored
  r.onFrame(encodeSgFirst(r.baseId(), status, g));
  return r.onFrame(encodeSgSecond(r.baseId(), g));
}

TEST(NetCanOem, Identifiers) {
  EXPECT_EQ(netCanOemId(0x01, Opcode::ReadSg), 0x010u);
  EXPECT_EQ(netCanOemId(0x01, Opcode::ReadSgSecond), 0x011u);
  EXPECT_EQ(netCanOemId(0x7F, Opcode::ReadFirmware), 0x7FFu);
  EXPECT_EQ(netCanOemId(0x20, Opcode::ReadCountsPerUnit), 0x207u);
}

TEST(NetCanOem, SgRepliesAreBigEndianAndInterleaved) {
  // status 0x0000; SG0 = 0x0102, SG2 = -2 (0xFFFE), SG4 = 0x7FFF | SG1 = 3, SG3 = -32768, SG5 = 5
  const CanFrame first = raw(0x010, {0x00, 0x00, 0x01, 0x02, 0xFF, 0xFE, 0x7F, 0xFF});
  const CanFrame second = raw(0x011, {0x00, 0x03, 0x80, 0x00, 0x00, 0x05});
  Gauges g{};
  std::uint16_t status = 1;
  ASSERT_EQ(decodeSgFirst(first, 0x01, status, g), FrameStatus::Ok);
  ASSERT_EQ(decodeSgSecond(second, 0x01, g), FrameStatus::Ok);
  EXPECT_EQ(status, 0);
  EXPECT_EQ(g, gauges(0x0102, 3, -2, -32768, 32767, 5));
  EXPECT_EQ(saturatedGauges(g), 0b011000);  // SG3, SG4
  // Encoders produce the same bytes.
  EXPECT_EQ(encodeSgFirst(0x01, 0, g).data, first.data);
  EXPECT_EQ(encodeSgSecond(0x01, g).data, second.data);
}

TEST(NetCanOem, SgFirstRefusesOtherSensor) {
  Gauges g{};
  std::uint16_t s = 0;
  EXPECT_EQ(decodeSgFirst(encodeSgFirst(0x02, 0, g), 0x01, s, g), FrameStatus::WrongId);
}

TEST(NetCanOem, SgFirstRefusesFdFrame) {
  Gauges g{};
  std::uint16_t s = 0;
  CanFrame f = encodeSgFirst(0x01, 0, g);
  f.fd = true;
  EXPECT_EQ(decodeSgFirst(f, 0x01, s, g), FrameStatus::WrongFormat);
}

TEST(NetCanOem, SgFirstRefusesWrongLength) {
  Gauges g{};
  std::uint16_t s = 0;
  EXPECT_EQ(decodeSgFirst(raw(0x010, {0, 0, 1, 2, 3, 4}), 0x01, s, g), FrameStatus::WrongLength);
}

TEST(NetCanOem, SgSecondRefusesWrongLength) {
  Gauges g{};
  EXPECT_EQ(decodeSgSecond(raw(0x011, {0, 0, 1, 2, 3, 4, 5, 6}), 0x01, g),
            FrameStatus::WrongLength);
}

TEST(NetCanOem, MatrixPartRefusesNonFiniteValue) {
  std::array<double, 6> row{};
  int part = -1;
  EXPECT_EQ(decodeMatrixPart(raw(0x013, {0x7F, 0xC0, 0, 0, 0, 0, 0, 0}), 0x01, part, row),
            FrameStatus::BadContent);  // NaN
  EXPECT_EQ(decodeMatrixPart(raw(0x015, {0, 0, 0, 0, 0, 0, 0, 0}), 0x01, part, row),
            FrameStatus::WrongId);  // opcode 5 is not a matrix part
  EXPECT_EQ(decodeMatrixPart(raw(0x013, {0, 0, 0, 0}), 0x01, part, row), FrameStatus::WrongLength);
  ASSERT_EQ(decodeMatrixPart(raw(0x013, {0x3F, 0x80, 0, 0, 0xC0, 0, 0, 0}), 0x01, part, row),
            FrameStatus::Ok);
  EXPECT_EQ(part, 1);
  EXPECT_EQ(row[2], 1.0);
  EXPECT_EQ(row[3], -2.0);
}

TEST(NetCanOem, CountsPerUnitRefusesZero) {
  std::int32_t f = 0;
  std::int32_t t = 0;
  EXPECT_EQ(decodeCountsPerUnit(encodeCountsPerUnit(1, 0, 1000), 1, f, t), FrameStatus::BadContent);
  EXPECT_EQ(decodeCountsPerUnit(raw(0x017, {0, 0, 0, 1}), 1, f, t), FrameStatus::WrongLength);
  ASSERT_EQ(decodeCountsPerUnit(raw(0x017, {0, 0, 0x03, 0xE8, 0, 0x01, 0, 0}), 1, f, t),
            FrameStatus::Ok);
  EXPECT_EQ(f, 1000);
  EXPECT_EQ(t, 65536);
}

TEST(NetCanOem, UnitCodesRefuseUnknownCode) {
  std::uint8_t f = 0;
  std::uint8_t t = 0;
  EXPECT_EQ(decodeUnitCodes(encodeUnitCodes(1, 7, 3), 1, f, t), FrameStatus::BadContent);
  EXPECT_EQ(decodeUnitCodes(encodeUnitCodes(1, 2, 0), 1, f, t), FrameStatus::BadContent);
  EXPECT_EQ(forceUnitToNewton(1), 4.4482216152605);
  EXPECT_EQ(torqueUnitToNewtonMetre(4), 0.001);
}

TEST(NetCanOem, SerialRefusesControlCharacters) {
  std::array<char, 9> serial{};
  EXPECT_EQ(decodeSerial(raw(0x015, {'F', 'T', 0x07, '1', '2', '3', '4', '5'}), 1, serial),
            FrameStatus::BadContent);
}

TEST(NetCanOem, StatusNames) {
  EXPECT_STREQ(statusName(0), "ok");
  EXPECT_STREQ(statusName(0x8000 | 0x4000), "CAN bus error");
  EXPECT_STREQ(statusName(0x8000 | 0x0020), "power supply too low");
  EXPECT_STREQ(statusName(0x8000), "error (summary)");
}

TEST(NetCanOem, WrenchMatchesTheHandComputedExample) {
  const FtCalibration cal = readCalibration();
  NetCanOemReader reader(kBase, cal, 1'000'000);
  // Tare on g0 = [100, 0, 0, 0, 0, 0].
  ASSERT_EQ(read(reader, gauges(100, 0, 0, 0, 0, 0)), NetCanOemReader::Status::Ok);
  ASSERT_TRUE(reader.tare());
  EXPECT_EQ(reader.bias()[0], 100.0);
  for (double w : reader.wrench()) EXPECT_EQ(w, 0.0);
  // g = [1100, -200, 300, 400, -500, 600], g - bias = [1000, -200, 300, 400, -500, 600]
  //   C (g - b) = [2*1000 + 600, 4*-200, 1600, 10*400, -2*-500, 0.5*1000]
  //             = [2600, -800, 1600, 4000, 1000, 500]
  //   / [100 100 100 1000 1000 1000] = [26, -8, 16] N, [4, 1, 0.5] Nm
  ASSERT_EQ(read(reader, gauges(1100, -200, 300, 400, -500, 600)), NetCanOemReader::Status::Ok);
  const Wrench expected{26, -8, 16, 4, 1, 0.5};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(reader.wrench()[i], expected[i], 1e-12) << i;
}

TEST(NetCanOem, UnitCodesScaleToSi) {
  const FtCalibration cal = readCalibration(1, 1);  // lbf, lbf-in
  const Wrench w = computeWrench(cal, gauges(1000, 0, 0, 0, 0, 0), GaugeBias{});
  EXPECT_NEAR(w[0], 20 * 4.4482216152605, 1e-9);       // 2000 / 100 lbf
  EXPECT_NEAR(w[5], 0.5 * 0.1129848290276167, 1e-12);  // 500 / 1000 lbf-in
}

TEST(NetCanOem, RepliesInEitherOrder) {
  NetCanOemReader reader(kBase, readCalibration(), 1'000'000);
  reader.start(0);
  const Gauges g = gauges(1, 2, 3, 4, 5, 6);
  EXPECT_EQ(reader.onFrame(encodeSgSecond(kBase, g)), NetCanOemReader::Status::Waiting);
  EXPECT_EQ(reader.onFrame(encodeSgFirst(kBase, 0, g)), NetCanOemReader::Status::Ok);
  EXPECT_EQ(reader.gauges(), g);
}

TEST(NetCanOem, SaturationIsReported) {
  NetCanOemReader reader(kBase, readCalibration(), 1'000'000);
  EXPECT_EQ(read(reader, gauges(0, 0, 32767, 0, 0, 0)), NetCanOemReader::Status::Saturated);
  EXPECT_EQ(reader.saturatedMask(), 0b100);
  EXPECT_EQ(read(reader, gauges(0, 0, 0, 0, 0, -32767)), NetCanOemReader::Status::Saturated);
  EXPECT_EQ(read(reader, gauges(0, 0, 32766, 0, 0, -32766)), NetCanOemReader::Status::Ok);
}

TEST(NetCanOem, StatusErrorIsReported) {
  NetCanOemReader reader(kBase, readCalibration(), 1'000'000);
  EXPECT_EQ(read(reader, gauges(0, 0, 0, 0, 0, 0), 0xC000), NetCanOemReader::Status::StatusError);
  EXPECT_EQ(reader.statusWord(), 0xC000);
  EXPECT_STREQ(statusName(reader.statusWord()), "CAN bus error");
}

TEST(NetCanOem, MissingReplyTimesOut) {
  NetCanOemReader reader(kBase, readCalibration(), 1'000'000);
  reader.start(5'000'000);
  reader.onFrame(encodeSgFirst(kBase, 0, Gauges{}));
  EXPECT_EQ(reader.poll(6'000'000), NetCanOemReader::Status::Waiting);
  EXPECT_EQ(reader.poll(6'000'001), NetCanOemReader::Status::Timeout);
}

TEST(NetCanOem, MalformedReplyIsAProtocolError) {
  NetCanOemReader reader(kBase, readCalibration(), 1'000'000);
  reader.start(0);
  EXPECT_EQ(reader.onFrame(raw(0x011, {1, 2})), NetCanOemReader::Status::ProtocolError);
}

TEST(NetCanOem, OtherSensorsFramesAreIgnored) {
  NetCanOemReader reader(kBase, readCalibration(), 1'000'000);
  reader.start(0);
  EXPECT_EQ(reader.onFrame(encodeSgFirst(0x02, 0, Gauges{})), NetCanOemReader::Status::Waiting);
  EXPECT_EQ(reader.onFrame(raw(0x181, {1, 2, 3, 4, 5, 6})), NetCanOemReader::Status::Waiting);
}

TEST(NetCanOem, CyclicReadDoesNotAllocate) {
  NetCanOemReader reader(kBase, readCalibration(), 1'000'000);
  test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) read(reader, gauges(1, 2, 3, 4, 5, static_cast<std::int16_t>(i)));
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace mimetic::hal::ft
