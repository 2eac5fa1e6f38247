#pragma once
// The robot's I/O over CAN, as the 2 ms loop sees it: every bus of the configuration
// (bus/can_config.hpp) with its CiA 402 drives (canopen/csp_bus.hpp) and its wrist F/T sensors
// (ft/netcanoem.hpp), booted and calibrated at configure, then exchanged once per cycle:
//
//   receive(now)   drain every channel: drive feedback, heartbeats, EMCY, F/T replies
//   ...            the controllers compute the joint targets from feedback() and wrench()
//   send(q, now)   RPDO1 per drive and SYNC per bus, then the due F/T read requests
//
// Drives are indexed in the configuration's order (CanConfig::drives), sensors likewise.
// Lifecycle: construct (opens the channels: throws std::system_error naming the interface),
// configure() (boot and calibration: throws canopen::BootError naming the bus and device), then
// the real-time calls. Real-time safe: receive, send, enable, disable, clearFaults, tare and the
// accessors (noexcept, no allocation). describeFaults() and the name lookups allocate.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/hal/can/can_channel.hpp"
#include "mimetic/hal/canopen/bus_boot.hpp"
#include "mimetic/hal/canopen/csp_bus.hpp"
#include "mimetic/hal/ft/netcanoem.hpp"

namespace mimetic::hal {

/// Makes the channel of one bus: SocketCAN on the robot and in the HIL tests, in-process
/// channels in unit tests.
using ChannelFactory = std::function<std::unique_ptr<can::CanChannel>(const bus::BusSpec&)>;
/// SocketCAN on each bus's interface (CAN FD as the bus says), error frames on.
ChannelFactory socketCanChannels();

struct RobotIoOptions {
  /// Boot timeouts; sdoTimeoutNs 0 takes the configuration's sdo_timeout_ms (the HIL tests
  /// give more: user-mode Linux on a loaded host answers late).
  canopen::BootTiming boot{2'000'000'000, 0, 1'000'000'000};
  std::uint32_t staleLimit = 3;      ///< consecutive stale cycles that latch a drive fault
  std::uint64_t ftTimeoutNs = 0;     ///< a READ_SG's replies; 0: 1.5 cycle periods
  std::uint32_t ftTimeoutLimit = 3;  ///< consecutive F/T timeouts that make a sensor silent
};

/// Boot timeouts for drives emulated by another process (mimetic-plant over SocketCAN): it may
/// still be starting, and under user-mode Linux on a loaded host it answers late.
canopen::BootTiming plantProcessBootTiming() noexcept;

/// One wrist sensor's latest state.
struct SensorState {
  ft::NetCanOemReader::Status status = ft::NetCanOemReader::Status::Idle;  ///< of the last read
  bool fresh = false;  ///< a complete, valid read arrived this cycle
  std::uint32_t consecutiveTimeouts = 0;
  bool silent = false;  ///< ftTimeoutLimit consecutive timeouts (latched until clearFaults)
  std::uint64_t reads = 0, timeouts = 0, errors = 0;
};

class RobotIo {
 public:
  RobotIo(const bus::CanConfig& config, const ChannelFactory& channels,
          const RobotIoOptions& options = {});
  ~RobotIo();
  RobotIo(const RobotIo&) = delete;
  RobotIo& operator=(const RobotIo&) = delete;

  /// Boots every drive (bus_boot.hpp) and reads every sensor's calibration. Throws
  /// canopen::BootError. Configure time.
  void configure(const canopen::BootClock& clock);

  // ---- real-time cycle ----
  /// Drains every bus (receiveBus for each), then checks the sensors' read deadlines.
  void receive(std::uint64_t nowNs) noexcept;
  /// Drains one bus only: for a caller that waits with poll() and knows which bus is readable
  /// (pollHandles() order is bus order). Call checkDeadlines() after.
  void receiveBus(std::size_t bus, std::uint64_t nowNs) noexcept;
  void checkDeadlines(std::uint64_t nowNs) noexcept;
  /// `targets` [rad], one per drive in configuration order.
  void send(std::span<const double> targets, std::uint64_t nowNs) noexcept;
  /// Every drive's TPDOs and every requested F/T read arrived since the last send.
  bool feedbackComplete() const noexcept;
  void enable(std::uint64_t nowNs) noexcept;
  void disable(std::uint64_t nowNs) noexcept;
  void clearFaults() noexcept;
  /// True when no drive has a latched fault and no sensor is silent or in error.
  bool healthy() const noexcept;
  bool allEnabled() const noexcept;

  std::size_t driveCount() const noexcept { return driveRefs_.size(); }
  const canopen::DriveFeedback& feedback(std::size_t drive) const noexcept;
  const canopen::DriveFaults& faults(std::size_t drive) const noexcept;
  const canopen::DriveCommand& command(std::size_t drive) const noexcept;

  std::size_t sensorCount() const noexcept { return sensors_.size(); }
  /// The last complete wrench of a sensor (sensor frame, N and Nm, bias removed).
  const ft::Wrench& wrench(std::size_t sensor) const noexcept;
  const SensorState& sensorState(std::size_t sensor) const noexcept;
  const ft::NetCanOemReader& sensorReader(std::size_t sensor) const noexcept;
  /// The last complete gauge reading becomes the sensor's zero (false without one).
  bool tare(std::size_t sensor) noexcept;

  std::size_t busCount() const noexcept { return buses_.size(); }
  const canopen::BusCounters& busCounters(std::size_t bus) const noexcept;
  /// Frames that were neither CANopen traffic of the bus's drives nor its sensors' replies.
  std::uint64_t unroutedFrames(std::size_t bus) const noexcept;

  // ---- configure time / diagnostics (allocate) ----
  const bus::CanConfig& config() const noexcept { return config_; }
  /// The channels' poll descriptors (CanChannel::pollHandle), one per bus in bus order (-1 for
  /// a channel without one), for a caller that waits for feedback with poll().
  std::vector<int> pollHandles() const;
  /// The drive of a joint, or -1.
  int driveIndex(const std::string& joint) const;
  /// One line per faulted drive or sensor, e.g. "drive r_elbow_p (bus r_elbow, node 1): EMCY
  /// 0x2310 (current: ...)"; empty when healthy.
  std::string describeFaults() const;

 private:
  struct Sensor;
  struct Bus;
  struct DriveRef {
    std::size_t bus = 0, local = 0;
  };
  void missedRead(Sensor& sensor) noexcept;

  bus::CanConfig config_;
  RobotIoOptions options_;
  std::vector<std::unique_ptr<Bus>> buses_;
  std::vector<DriveRef> driveRefs_;
  std::vector<std::unique_ptr<Sensor>> sensors_;
};

}  // namespace mimetic::hal
