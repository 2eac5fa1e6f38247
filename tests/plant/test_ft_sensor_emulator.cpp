// The emulated ATI NETCANOEM sensor against hal's master side: CalibrationReader reads its
// calibration, NetCanOemReader its READ_SG replies; the wrench comes back after the tare.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "mimetic/hal/ft/netcanoem.hpp"
#include "mimetic/plant/ft_sensor_emulator.hpp"
#include "mimetic/plant/netcanoem_replies.hpp"
#include "plant_test_support.hpp"

namespace mimetic::plant {
namespace {

using namespace hal::ft;
using hal::can::CanFrame;
using test::RecordingSink;

constexpr std::uint8_t kBase = 5;

FtCalibration readCalibration(FtSensorEmulator& sensor, std::array<char, 9>* serial = nullptr) {
  CalibrationReader reader(kBase);
  RecordingSink out;
  for (int i = 0; i < 20 && !reader.done(); ++i) {
    out.clear();
    sensor.onFrame(reader.request(), out);
    for (const CanFrame& f : out.frames) {
      EXPECT_EQ(reader.onFrame(f), FrameStatus::Ok) << reader.stepName();
    }
  }
  EXPECT_TRUE(reader.done());
  if (serial != nullptr) *serial = reader.serial();
  return reader.calibration();
}

NetCanOemReader::Status readOnce(FtSensorEmulator& sensor, NetCanOemReader& reader) {
  RecordingSink out;
  sensor.onFrame(reader.start(0), out);
  EXPECT_EQ(out.size(), 2u);
  for (const CanFrame& f : out.frames) reader.onFrame(f);
  return reader.status();
}

double norm(const Wrench& w) {
  double s = 0.0;
  for (double v : w) s += v * v;
  return std::sqrt(s);
}

TEST(FtSensorEmulator, CalibrationReaderReadsTheSensorsCalibration) {
  FtSensorParams p;
  p.baseId = kBase;
  FtSensorEmulator sensor(p);
  std::array<char, 9> serial{};
  const FtCalibration cal = readCalibration(sensor, &serial);
  EXPECT_STREQ(serial.data(), "FT000005");
  EXPECT_EQ(cal.countsPerForce, 1'000'000);
  EXPECT_EQ(cal.countsPerTorque, 1'000'000);
  EXPECT_EQ(cal.forceToNewton, 1.0);
  EXPECT_EQ(cal.torqueToNewtonMetre, 1.0);
  const FtCalibration expected = sensor.calibration();
  for (std::size_t r = 0; r < 6; ++r) {
    for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(cal.matrix[r][c], expected.matrix[r][c]);
  }
}

TEST(FtSensorEmulator, DefaultMatrixIsNonDiagonalAndDiffersPerSensor) {
  const auto a = defaultCalibrationMatrix(1, 1'000'000, 1'000'000);
  const auto b = defaultCalibrationMatrix(2, 1'000'000, 1'000'000);
  int offDiagonal = 0;
  bool differ = false;
  for (std::size_t r = 0; r < 6; ++r) {
    double rowSum = 0.0;
    for (std::size_t c = 0; c < 6; ++c) {
      if (r != c) {
        offDiagonal += a[r][c] != 0.0F ? 1 : 0;
        rowSum += std::abs(static_cast<double>(a[r][c]));
      }
      differ = differ || a[r][c] != b[r][c];
    }
    EXPECT_LT(rowSum, 0.6 * static_cast<double>(a[r][r]));  // diagonally dominant: well conditioned
  }
  EXPECT_GE(offDiagonal, 25);
  EXPECT_TRUE(differ);
}

TEST(FtSensorEmulator, ReadSgGivesTheSetWrenchAfterTare) {
  FtSensorParams p;
  p.baseId = kBase;
  FtSensorEmulator sensor(p);
  NetCanOemReader reader(kBase, readCalibration(sensor), 5'000'000);
  // Without a tare the constant gauge bias shows as a wrench.
  ASSERT_EQ(readOnce(sensor, reader), NetCanOemReader::Status::Ok);
  EXPECT_GT(norm(reader.wrench()), 1.0);
  ASSERT_TRUE(reader.tare());
  for (double v : reader.wrench()) EXPECT_EQ(v, 0.0);
  const Wrench set{12.5, -30.0, 48.0, 1.25, -2.5, 0.75};
  sensor.setWrench(set);
  ASSERT_EQ(readOnce(sensor, reader), NetCanOemReader::Status::Ok);
  const double scale = norm(set);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(reader.wrench()[i], set[i], 1e-3 * scale) << "axis " << i;
  }
  // The bias the reader holds is the sensor's gauge bias.
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(reader.bias()[i], sensor.params().bias[i]);
}

TEST(FtSensorEmulator, TwoRepliesPerReadInProtocolOrder) {
  FtSensorParams p;
  p.baseId = kBase;
  FtSensorEmulator sensor(p);
  RecordingSink out;
  sensor.onFrame(readSgRequest(kBase), out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.frames[0].id, netCanOemId(kBase, Opcode::ReadSg));
  EXPECT_EQ(out.frames[0].length, 8);
  EXPECT_EQ(out.frames[1].id, netCanOemId(kBase, Opcode::ReadSgSecond));
  EXPECT_EQ(out.frames[1].length, 6);
  EXPECT_EQ(sensor.readCount(), 1u);
}

TEST(FtSensorEmulator, InjectedSaturationIsFlagged) {
  FtSensorParams p;
  p.baseId = kBase;
  FtSensorEmulator sensor(p);
  NetCanOemReader reader(kBase, readCalibration(sensor), 5'000'000);
  sensor.setSaturated(true);
  EXPECT_TRUE(sensor.saturated());
  EXPECT_EQ(readOnce(sensor, reader), NetCanOemReader::Status::Saturated);
  EXPECT_EQ(reader.saturatedMask(), 0x3F);
  sensor.setSaturated(false);
  EXPECT_EQ(readOnce(sensor, reader), NetCanOemReader::Status::Ok);
}

TEST(FtSensorEmulator, AnOverloadSaturatesTheGauges) {
  FtSensorParams p;
  p.baseId = kBase;
  FtSensorEmulator sensor(p);
  NetCanOemReader reader(kBase, readCalibration(sensor), 5'000'000);
  sensor.setWrench({0.0, 0.0, 2000.0, 0.0, 0.0, 0.0});  // far beyond the 160 N range
  EXPECT_EQ(readOnce(sensor, reader), NetCanOemReader::Status::Saturated);
  EXPECT_NE(reader.saturatedMask(), 0);
}

TEST(FtSensorEmulator, InjectedStatusWordIsAStatusError) {
  FtSensorParams p;
  p.baseId = kBase;
  FtSensorEmulator sensor(p);
  NetCanOemReader reader(kBase, readCalibration(sensor), 5'000'000);
  sensor.setStatusWord(0x8020);
  EXPECT_EQ(readOnce(sensor, reader), NetCanOemReader::Status::StatusError);
  EXPECT_EQ(reader.statusWord(), 0x8020);
  EXPECT_STREQ(statusName(reader.statusWord()), "power supply too low");
  sensor.setStatusWord(0);
  EXPECT_EQ(readOnce(sensor, reader), NetCanOemReader::Status::Ok);
}

TEST(FtSensorEmulator, OtherRequestsAndForeignFrames) {
  FtSensorParams p;
  p.baseId = kBase;
  FtSensorEmulator sensor(p);
  RecordingSink out;
  sensor.onFrame(simpleRequest(kBase, Opcode::ReadFirmware), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out.frames[0].id, netCanOemId(kBase, Opcode::ReadFirmware));
  ASSERT_EQ(out.frames[0].length, 4);
  EXPECT_EQ(out.frames[0].data[0], 2);
  EXPECT_EQ(out.frames[0].data[1], 1);
  EXPECT_EQ(out.frames[0].data[3], 7);
  out.clear();
  sensor.onFrame(setActiveCalibrationRequest(kBase, 0), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out.frames[0].length, 1);
  out.clear();
  sensor.onFrame(readSgRequest(kBase + 1), out);           // another sensor
  sensor.onFrame(encodeSgFirst(kBase, 0, Gauges{}), out);  // a reply, not a request
  sensor.onFrame(readMatrixRequest(kBase, 6), out);        // no such axis
  sensor.onFrame(simpleRequest(kBase, Opcode::Reset), out);
  CanFrame remote = readSgRequest(kBase);
  remote.remote = true;
  sensor.onFrame(remote, out);
  EXPECT_EQ(out.size(), 0u);
  EXPECT_EQ(sensor.readCount(), 0u);
}

TEST(FtSensorEmulator, NonFiniteWrenchComponentsAreIgnored) {
  FtSensorParams p;
  p.baseId = kBase;
  FtSensorEmulator sensor(p);
  sensor.setWrench({1.0, 2.0, 3.0, 0.1, 0.2, 0.3});
  sensor.setWrench({NAN, 5.0, INFINITY, 0.1, 0.2, 0.3});
  EXPECT_EQ(sensor.wrench()[0], 1.0);
  EXPECT_EQ(sensor.wrench()[1], 5.0);
  EXPECT_EQ(sensor.wrench()[2], 3.0);
}

TEST(FtSensorEmulator, InvalidParametersAreRefused) {
  FtSensorParams p;
  p.baseId = 200;
  EXPECT_THROW(FtSensorEmulator{p}, std::invalid_argument);
  p = FtSensorParams{};
  p.countsPerForce = 0;
  EXPECT_THROW(FtSensorEmulator{p}, std::invalid_argument);
  p = FtSensorParams{};
  p.matrix[0] = {1, 1, 1, 1, 1, 1};
  p.matrix[1] = {1, 1, 1, 1, 1, 1};  // rank-deficient
  EXPECT_THROW(FtSensorEmulator{p}, std::invalid_argument);
}

TEST(NetCanOemReplies, SerialFirmwareAndDiagnosticLayouts) {
  const CanFrame serial = encodeSerial(3, {'A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'});
  std::array<char, 9> text{};
  ASSERT_EQ(decodeSerial(serial, 3, text), FrameStatus::Ok);
  EXPECT_STREQ(text.data(), "ABCDEFGH");
  const CanFrame fw = encodeFirmware(3, 4, 5, 0x1234);
  EXPECT_EQ(fw.id, 0x3Fu);
  EXPECT_EQ(fw.data[2], 0x12);  // big-endian build
  EXPECT_EQ(fw.data[3], 0x34);
  const CanFrame diag = encodeDiagnostic(3, -2);
  EXPECT_EQ(diag.id, 0x39u);
  EXPECT_EQ(diag.data[0], 0xFF);
  EXPECT_EQ(diag.data[1], 0xFE);
}

}  // namespace
}  // namespace mimetic::plant
