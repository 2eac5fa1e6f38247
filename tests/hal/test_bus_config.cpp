// Bus planning: frame bit counts and loads against hand calculations, the default config
// against the default robot, and one test per validation error of the bus file.
#include <gtest/gtest.h>

#include <string>

#include "mimetic/hal/bus/bus_load.hpp"
#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "paths.hpp"

namespace mimetic::hal::bus {
namespace {

TEST(BusLoad, ClassicFrameBitsWorstCase) {
  // 8n + 47 + floor((34 + 8n - 1) / 4)
  EXPECT_EQ(classicFrameBits(0), 55u);         // 47 + 8
  EXPECT_EQ(classicFrameBits(1), 65u);         // 55 + 10
  EXPECT_EQ(classicFrameBits(6), 115u);        // 95 + 20
  EXPECT_EQ(classicFrameBits(8), 135u);        // 111 + 24
  EXPECT_EQ(classicFrameBits(8, true), 160u);  // 64 + 67 + floor(117 / 4) = 29
}

TEST(BusLoad, FdFrameBitsWorstCase) {
  // nominal: 17 + floor(16 / 4) + 13 = 34
  // data, 8 bytes: 1 + 4 + 64 + floor(68 / 4) + 4 + 17 + ceil(21 / 4) = 69 + 17 + 21 + 6 = 113
  const FdFrameBits b8 = fdFrameBits(8);
  EXPECT_EQ(b8.nominal, 34u);
  EXPECT_EQ(b8.data, 113u);
  // data, 64 bytes: 1 + 4 + 512 + floor(516 / 4) + 4 + 21 + ceil(25 / 4) = 517 + 129 + 25 + 7
  EXPECT_EQ(fdFrameBits(64).data, 678u);
  EXPECT_EQ(fdPayloadLength(9), 12u);
  EXPECT_EQ(fdPayloadLength(33), 48u);
  // 8 bytes at 1 / 5 Mbit/s: 34 us + 113 / 5 us = 56.6 us
  EXPECT_NEAR(frameSeconds(8, true, true, 1e6, 5e6), 56.6e-6, 1e-12);
  EXPECT_NEAR(frameSeconds(8, true, false, 1e6, 5e6), 147e-6, 1e-12);
  EXPECT_NEAR(frameSeconds(8, false, false, 1e6, 0), 135e-6, 1e-12);
}

const char* kValid = R"(schema: mimetic-can/1
cycle_period_s: 0.002
master: {node_id: 127, heartbeat_ms: 50}
timing: {drive_heartbeat_ms: 100, heartbeat_timeout_ms: 300}
buses:
  - {name: arm, interface: vcan0, bitrate_bps: 1000000}
  - {name: leg, interface: vcan1, bitrate_bps: 1000000, fd: false}
drives:
  - {joint: r_elbow_p, bus: arm, node_id: 1, counts_per_rev: 4096, gear_ratio: 100}
  - {joint: r_wrist_y, bus: arm, node_id: 2, counts_per_rev: 4096, gear_ratio: 100, direction: -1}
  - {joint: r_knee_p, bus: leg, node_id: 1, counts_per_rev: 4096, gear_ratio: 160}
ft_sensors:
  - {wrist: right, bus: arm, base_id: 1}
)";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The message of the ConfigError that loading `text` throws ("" if it loads).
std::string errorOf(const std::string& text, const RobotModel* robot = nullptr) {
  try {
    loadCanConfigString(text, "test.yaml", robot);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REFUSED(text, fragment)                                          \
  do {                                                                          \
    const std::string message = errorOf(text);                                  \
    EXPECT_NE(message.find(fragment), std::string::npos) << "got: " << message; \
  } while (false)

TEST(BusConfig, ValidConfigLoads) {
  const CanConfig cfg = loadCanConfigString(kValid, "test.yaml");
  ASSERT_EQ(cfg.buses.size(), 2u);
  ASSERT_EQ(cfg.drives.size(), 3u);
  EXPECT_EQ(cfg.drives[1].scale.direction, -1);
  EXPECT_EQ(cfg.drives[0].scale.direction, 1);
  EXPECT_EQ(cfg.drives[2].scale.gearRatio, 160.0);
  EXPECT_EQ(cfg.masterNodeId, 127);
  EXPECT_EQ(cfg.sdoTimeoutMs, 100u);  // default
  ASSERT_EQ(cfg.sensors.size(), 1u);
  EXPECT_EQ(cfg.sensors[0].baseId, 1);
}

TEST(BusConfig, LoadMatchesTheHandCalculation) {
  const CanConfig cfg = loadCanConfigString(kValid, "test.yaml");
  ASSERT_EQ(cfg.loads.size(), 2u);
  // Bus "arm" at 1 Mbit/s (1 bit = 1 us), per 2 ms cycle:
  //   SYNC 55 + 2 drives x 3 PDOs x 115 = 690
  //   + drive heartbeats 2 x 65 x 2/100 = 2.6 + master heartbeat 65 x 2/50 = 2.6
  //   + F/T: request 55 + reply 135 + reply 115 = 305
  //   = 1055.2 us  ->  52.76 %
  const BusLoad& arm = cfg.loads[0];
  EXPECT_EQ(arm.bus, "arm");
  EXPECT_EQ(arm.drives, 2u);
  EXPECT_EQ(arm.sensors, 1u);
  EXPECT_NEAR(arm.busySeconds, 1055.2e-6, 1e-12);
  EXPECT_NEAR(arm.load, 0.5276, 1e-9);
  EXPECT_NEAR(arm.framesPerCycle, 1 + 6 + 0.04 + 0.04 + 3, 1e-12);
  // Bus "leg": 55 + 345 + 1.3 + 2.6 = 403.9 us
  EXPECT_NEAR(cfg.loads[1].busySeconds, 403.9e-6, 1e-12);
}

TEST(BusConfig, FdBusCarriesMoreDrives) {
  // Four drives on one classic 1 Mbit/s bus: 55 + 4 x 345 + 4 x 1.3 = 1440.2 us = 72 % > 70 %.
  std::string four = R"(schema: mimetic-can/1
cycle_period_s: 0.002
timing: {drive_heartbeat_ms: 100, heartbeat_timeout_ms: 300}
buses:
  - {name: b, interface: can0, bitrate_bps: 1000000}
drives:
  - {joint: j1, bus: b, node_id: 1, counts_per_rev: 4096, gear_ratio: 100}
  - {joint: j2, bus: b, node_id: 2, counts_per_rev: 4096, gear_ratio: 100}
  - {joint: j3, bus: b, node_id: 3, counts_per_rev: 4096, gear_ratio: 100}
  - {joint: j4, bus: b, node_id: 4, counts_per_rev: 4096, gear_ratio: 100}
)";
  const std::string message = errorOf(four);
  EXPECT_NE(message.find("bus 'b' (can0): worst-case load 72.0 %"), std::string::npos) << message;
  // The same on FD at 1 / 5 Mbit/s (34 nominal bits each, data phase at 5 Mbit/s):
  //   6-byte PDO: 34 + (5 + 48 + floor(52 / 4) + 4 + 17 + 6) / 5 = 34 + 93 / 5 = 52.6 us
  //   SYNC:       34 + (5 + 0 + floor(4 / 4) + 27) / 5 = 34 + 33 / 5 = 40.6 us
  //   heartbeat:  34 + (5 + 8 + floor(12 / 4) + 27) / 5 = 34 + 43 / 5 = 42.6 us
  //   40.6 + 12 x 52.6 + 4 x 0.02 x 42.6 = 675.208 us = 33.8 %
  const CanConfig fd =
      loadCanConfigString(with(four, "bitrate_bps: 1000000}",
                               "bitrate_bps: 1000000, fd: true, data_bitrate_bps: 5000000}"),
                          "fd.yaml");
  EXPECT_NEAR(fd.loads[0].busySeconds, 675.208e-6, 1e-12);
}

TEST(BusConfig, OverloadedBusIsRefusedNamingTheBusAndItsFrames) {
  std::string text = kValid;
  text = with(text, "ft_sensors:",
              R"(  - {joint: r_wrist_r, bus: arm, node_id: 3, counts_per_rev: 4096, gear_ratio: 100}
  - {joint: r_wrist_p, bus: arm, node_id: 4, counts_per_rev: 4096, gear_ratio: 100}
ft_sensors:)");
  const std::string message = errorOf(text);
  EXPECT_NE(message.find("test.yaml:6:"), std::string::npos) << message;  // the bus's line
  EXPECT_NE(message.find("bus 'arm' (vcan0)"), std::string::npos) << message;
  EXPECT_NE(message.find("exceeds 70 %"), std::string::npos) << message;
  EXPECT_NE(message.find("RPDO1 r_wrist_p 0x204"), std::string::npos) << message;
  EXPECT_NE(message.find("F/T right reply 1 0x010 8 B"), std::string::npos) << message;
  EXPECT_EQ(message.find("r_knee_p"), std::string::npos) << message;  // other bus
}

TEST(BusConfig, RefusesWrongSchema) {
  EXPECT_REFUSED(with(kValid, "mimetic-can/1", "mimetic-can/2"),
                 "schema: expected 'mimetic-can/1'");
}

TEST(BusConfig, RefusesUnknownKey) {
  EXPECT_REFUSED(with(kValid, "cycle_period_s", "cycle_period_ms"), "cycle_period_ms");
}

TEST(BusConfig, RefusesEmptyBusList) {
  const std::string text = R"(schema: mimetic-can/1
cycle_period_s: 0.002
timing: {drive_heartbeat_ms: 100, heartbeat_timeout_ms: 300}
buses: []
drives: []
)";
  EXPECT_REFUSED(text, "at least one bus is needed");
}

TEST(BusConfig, RefusesDuplicateBusName) {
  EXPECT_REFUSED(with(kValid, "name: leg", "name: arm"), "bus 'arm' listed twice");
}

TEST(BusConfig, RefusesDuplicateInterface) {
  EXPECT_REFUSED(with(kValid, "vcan1", "vcan0"), "interface 'vcan0' is used by another bus");
}

TEST(BusConfig, RefusesBitrateOutOfRange) {
  EXPECT_REFUSED(with(kValid, "bitrate_bps: 1000000}", "bitrate_bps: 2000000}"), "bitrate_bps");
}

TEST(BusConfig, RefusesFdWithoutDataBitrate) {
  EXPECT_REFUSED(with(kValid, "fd: false", "fd: true"), "an FD bus needs data_bitrate_bps");
}

TEST(BusConfig, RefusesDataBitrateBelowNominal) {
  EXPECT_REFUSED(with(kValid, "fd: false", "fd: true, data_bitrate_bps: 500000"),
                 "must not be below bitrate_bps");
}

TEST(BusConfig, RefusesDataBitrateOnClassicBus) {
  EXPECT_REFUSED(with(kValid, "fd: false", "data_bitrate_bps: 5000000"),
                 "data_bitrate_bps is for FD buses");
}

TEST(BusConfig, RefusesNonBooleanFd) {
  EXPECT_REFUSED(with(kValid, "fd: false", "fd: maybe"), "expected true or false, got 'maybe'");
}

TEST(BusConfig, RefusesUnknownBus) {
  EXPECT_REFUSED(with(kValid, "bus: leg, node_id: 1", "bus: legs, node_id: 1"),
                 "no bus 'legs' (buses: arm, leg)");
}

TEST(BusConfig, RefusesNodeIdOutOfRange) {
  EXPECT_REFUSED(with(kValid, "bus: leg, node_id: 1", "bus: leg, node_id: 0"), "drives[2].node_id");
  EXPECT_REFUSED(with(kValid, "bus: leg, node_id: 1", "bus: leg, node_id: 128"),
                 "drives[2].node_id");
}

TEST(BusConfig, RefusesFractionalNodeId) {
  EXPECT_REFUSED(with(kValid, "bus: leg, node_id: 1", "bus: leg, node_id: 1.5"),
                 "expected an integer, got 1.5");
}

TEST(BusConfig, RefusesDuplicateNodeIdOnABus) {
  EXPECT_REFUSED(with(kValid, "bus: arm, node_id: 2", "bus: arm, node_id: 1"),
                 "node id 1 is already used on bus 'arm' by joint 'r_elbow_p'");
}

TEST(BusConfig, SameNodeIdOnTwoBusesIsFine) {
  EXPECT_EQ(errorOf(kValid), "");  // r_elbow_p and r_knee_p are both node 1
}

TEST(BusConfig, RefusesJointWithTwoDrives) {
  EXPECT_REFUSED(with(kValid, "joint: r_knee_p", "joint: r_elbow_p"),
                 "joint 'r_elbow_p' already has a drive");
}

TEST(BusConfig, RefusesTheMastersNodeId) {
  EXPECT_REFUSED(with(kValid, "bus: leg, node_id: 1", "bus: leg, node_id: 127"),
                 "node id 127 is the master's");
}

TEST(BusConfig, RefusesDirectionZero) {
  EXPECT_REFUSED(with(kValid, "direction: -1", "direction: 0"), "expected 1 or -1, got 0");
}

TEST(BusConfig, RefusesHeartbeatTimeoutBelowPeriod) {
  EXPECT_REFUSED(with(kValid, "heartbeat_timeout_ms: 300", "heartbeat_timeout_ms: 100"),
                 "must exceed drive_heartbeat_ms (100)");
}

TEST(BusConfig, RefusesUnknownWrist) {
  EXPECT_REFUSED(with(kValid, "wrist: right", "wrist: middle"), "expected right or left");
}

TEST(BusConfig, RefusesTwoSensorsOnOneWrist) {
  EXPECT_REFUSED(with(kValid, "  - {wrist: right, bus: arm, base_id: 1}",
                      "  - {wrist: right, bus: arm, base_id: 1}\n  - {wrist: right, bus: leg, "
                      "base_id: 2}"),
                 "the right wrist already has a sensor");
}

TEST(BusConfig, RefusesBaseIdOutOfRange) {
  EXPECT_REFUSED(with(kValid, "base_id: 1", "base_id: 128"), "ft_sensors[0].base_id");
}

TEST(BusConfig, RefusesDuplicateBaseIdOnABus) {
  EXPECT_REFUSED(with(kValid, "  - {wrist: right, bus: arm, base_id: 1}",
                      "  - {wrist: right, bus: arm, base_id: 1}\n  - {wrist: left, bus: arm, "
                      "base_id: 1}"),
                 "base id 1 is already used on bus 'arm' by the right sensor");
}

TEST(BusConfig, RefusesBaseIdCollidingWithCanopen) {
  // base 0x20: 0x200..0x20F, which includes RPDO1 of node 1 (0x201) on bus arm.
  EXPECT_REFUSED(with(kValid, "base_id: 1", "base_id: 32"),
                 "0x200..0x20F, which include 0x201 (RPDO1 of r_elbow_p) on bus 'arm'");
  // base 0x08: 0x080..0x08F: SYNC.
  EXPECT_REFUSED(with(kValid, "base_id: 1", "base_id: 8"), "0x080 (SYNC)");
}

class BusConfigRobot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_ = new RobotModel(loadRobot(test::source("config/robots/default.yaml")));
  }
  static void TearDownTestSuite() {
    delete robot_;
    robot_ = nullptr;
  }
  static RobotModel* robot_;
};
RobotModel* BusConfigRobot::robot_ = nullptr;

TEST_F(BusConfigRobot, DefaultConfigLoadsAndPasses) {
  const CanConfig cfg = loadCanConfig(test::source("config/can/default.yaml"), robot_);
  EXPECT_EQ(cfg.drives.size(), robot_->controlled.size());
  EXPECT_EQ(cfg.sensors.size(), 2u);
  ASSERT_EQ(cfg.loads.size(), cfg.buses.size());
  for (const BusLoad& l : cfg.loads) {
    EXPECT_LE(l.load, kMaxBusLoad) << l.bus;
    EXPECT_GT(l.load, 0.0) << l.bus;
  }
  for (const BusSpec& b : cfg.buses) {
    EXPECT_FALSE(b.fd) << b.name;
    EXPECT_EQ(b.bitrateBps, 1'000'000u) << b.name;
  }
  const std::string table = formatLoadTable(cfg);
  EXPECT_NE(table.find("30 drives, 2 F/T sensors"), std::string::npos) << table;
}

TEST_F(BusConfigRobot, RefusesUnknownJoint) {
  const std::string message = errorOf(with(kValid, "joint: r_knee_p", "joint: r_knee"), robot_);
  EXPECT_NE(message.find("drives[2].joint: no controlled joint 'r_knee' in robot 'default'"),
            std::string::npos)
      << message;
}

TEST_F(BusConfigRobot, RefusesControlledJointWithoutDrive) {
  const std::string message = errorOf(kValid, robot_);
  EXPECT_NE(message.find("has no drive"), std::string::npos) << message;
}

}  // namespace
}  // namespace mimetic::hal::bus
