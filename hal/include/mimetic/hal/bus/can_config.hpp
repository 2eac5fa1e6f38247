#pragma once
// The robot's CAN buses and the devices on them (schema: config/can/README.md), validated at
// load, and the worst-case load of every bus per control cycle. Configure time only: allocates
// and throws mimetic::ConfigError naming the file, line, key path and the problem.
//
// Frames per cycle and bus: one SYNC; per drive RPDO1 + TPDO1 + TPDO2 (6 bytes each, the
// mapping of canopen/drive_config.hpp); per F/T sensor a READ_SG request and its two replies
// (0, 8 and 6 bytes) per read; the heartbeats of the drives and of the master amortized over
// the cycle (1 byte every heartbeat period). Each frame at its worst-case bit stuffing
// (bus_load.hpp). A bus above 70 % is refused, naming the bus and listing its frames. On a CAN
// FD bus the CANopen frames are counted as FD frames with bit rate switch; the ATI sensors only
// speak classic CAN, so their frames stay classic. EMCY and SDO traffic are acyclic and left to
// the 30 % margin.

#include <cstdint>
#include <string>
#include <vector>

#include "mimetic/control/robot_model.hpp"
#include "mimetic/hal/canopen/joint_units.hpp"
#include "mimetic/loader/config_error.hpp"

namespace mimetic::hal::bus {

inline constexpr double kMaxBusLoad = 0.70;

struct BusSpec {
  std::string name;       ///< e.g. "r_arm_a"
  std::string interface;  ///< SocketCAN interface, e.g. "can0" or "vcan0"
  std::uint32_t bitrateBps = 1'000'000;
  bool fd = false;
  std::uint32_t dataBitrateBps = 0;  ///< FD only
};

struct DriveSpec {
  std::string joint;  ///< the robot's joint (coordinate) name
  std::string bus;
  std::uint8_t nodeId = 0;
  canopen::JointScale scale;
};

struct FtSensorSpec {
  std::string wrist;  ///< "right" or "left"
  std::string bus;
  std::uint8_t baseId = 0;
  unsigned readEveryCycles = 1;
};

struct PlannedFrame {
  std::string name;      ///< e.g. "RPDO1 r_elbow_p"
  std::uint32_t id = 0;  ///< 11-bit identifier
  unsigned bytes = 0;
  bool fd = false;
  double perCycle = 1.0;  ///< frames per cycle (fractions for heartbeats, slower reads)
  double seconds = 0.0;   ///< worst-case bus time of one frame [s]
};

struct BusLoad {
  std::string bus;
  std::vector<PlannedFrame> frames;
  double framesPerCycle = 0.0;
  double busySeconds = 0.0;  ///< worst-case bus time per cycle [s]
  double load = 0.0;         ///< busySeconds / cycle period
  unsigned drives = 0;
  unsigned sensors = 0;
};

struct CanConfig {
  std::string file;
  double cyclePeriodS = 0.002;
  std::uint16_t driveHeartbeatMs = 100;  ///< 0x1017 of every drive
  std::uint8_t masterNodeId = 0;         ///< 0: the master sends no heartbeat
  std::uint16_t masterHeartbeatMs = 0;
  std::uint16_t consumerTimeoutMs = 0;  ///< both directions (drive 0x1016, master)
  std::uint32_t sdoTimeoutMs = 100;
  std::uint32_t transitionTimeoutMs = 500;  ///< per CiA 402 transition
  std::vector<BusSpec> buses;
  std::vector<DriveSpec> drives;
  std::vector<FtSensorSpec> sensors;
  std::vector<BusLoad> loads;  ///< one per bus, in bus order

  const BusSpec* findBus(const std::string& name) const noexcept;
};

/// Loads and validates a bus file. With `robot`, every drive's joint must be a controlled joint
/// of the robot and every controlled joint must have a drive.
CanConfig loadCanConfig(const std::string& path, const RobotModel* robot = nullptr);
/// As loadCanConfig, from text; `name` stands for the file in messages.
CanConfig loadCanConfigString(const std::string& text, const std::string& name,
                              const RobotModel* robot = nullptr);

/// The worst-case loads of `config`'s buses (what loadCanConfig stores in `loads`).
std::vector<BusLoad> computeBusLoads(const CanConfig& config);

/// The table `mimetic model check --can` prints: one line per bus.
std::string formatLoadTable(const CanConfig& config);

}  // namespace mimetic::hal::bus
