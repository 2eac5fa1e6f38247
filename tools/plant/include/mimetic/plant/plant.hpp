#pragma once
// The plant: every CAN device of a bus configuration (config/can/), emulated on the channels a
// factory opens, one per bus: SocketCAN channels in the `mimetic-plant` binary, in-process
// channels in tests. poll() drains every channel, hands each frame to the devices of its bus
// and runs their time-based events; the fault-injection calls act at once.
//
// Bus silence models a bus whose devices stop answering: they still receive (so their state
// keeps following the master's NMT, SDO and PDOs), but nothing they send reaches the bus
// (counted as dropped). Un-silencing resumes the traffic where the devices are.
//
// Construction allocates and throws; poll() and the injections are noexcept and allocation-free
// except the name lookups, which throw std::invalid_argument naming the unknown name and listing
// the valid ones. Single-threaded: call everything from one thread.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/hal/can/can_channel.hpp"
#include "mimetic/plant/drive_emulator.hpp"
#include "mimetic/plant/ft_sensor_emulator.hpp"
#include "mimetic/plant/hand_contact.hpp"

namespace mimetic::plant {

/// Opens the channel of one bus (throws on failure: the plant does not start without it).
using ChannelFactory =
    std::function<std::unique_ptr<hal::can::CanChannel>(const hal::bus::BusSpec&)>;

struct PlantOptions {
  DriveDynamics dynamics;  ///< every drive's; per-joint velocity limits below override
  /// Initial joint angles [rad] by joint name; joints not listed start at 0. An unknown joint
  /// name throws std::invalid_argument.
  std::map<std::string, double> initialJointRad;
  /// Joint velocity limits [rad/s] by joint name (e.g. the robot's URDF limits).
  std::map<std::string, double> maxVelocityRadPerS;
  /// Frames taken from one channel per poll() at most (the rest waits for the next poll).
  std::size_t maxFramesPerPoll = 4096;
  /// The robot (must outlive the plant), or none. With it the wrist sensors feel the hand's
  /// weight and the contact bodies of setContactBody (hand_contact.hpp), on top of any
  /// injected wrench; joints without a drive stay at the robot's home posture.
  const RobotModel* robot = nullptr;
};

/// Traffic counters of one bus.
struct BusCounters {
  std::uint64_t received = 0;       ///< data frames received
  std::uint64_t errorFrames = 0;    ///< controller error frames received (ignored)
  std::uint64_t sent = 0;           ///< frames the devices sent that were queued
  std::uint64_t dropped = 0;        ///< frames the devices sent while the bus was silenced
  std::uint64_t sendErrors = 0;     ///< frames the channel refused (queue full, ...)
  std::uint64_t receiveErrors = 0;  ///< receive calls that failed (not "nothing pending")
};

class Plant {
 public:
  /// One drive per config.drives entry (node id, joint scale, 0x1017 factory value =
  /// config.driveHeartbeatMs, 0x60C2 = config.cyclePeriodS), one sensor per config.sensors
  /// entry, one channel per bus from `factory`. Throws std::invalid_argument (bad options) or
  /// whatever the factory throws.
  Plant(const hal::bus::CanConfig& config, const ChannelFactory& factory,
        const PlantOptions& options = {});
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// Receives every pending frame of every bus, dispatches it, then runs the devices'
  /// time-based events at `nowNs` (CLOCK_MONOTONIC in the binary). Real-time safe.
  void poll(std::uint64_t nowNs) noexcept;
  /// poll() in parts, for an event loop that knows which channel is readable: receive and
  /// dispatch one bus's pending frames (bus index in configuration order), and run every
  /// device's time-based events. Real-time safe.
  void receiveBus(std::size_t bus, std::uint64_t nowNs) noexcept;
  void runTimers(std::uint64_t nowNs) noexcept;

  // -- fault injection; names are looked up (throws std::invalid_argument when unknown) --
  /// EMCY `errorCode` (non-zero, else std::invalid_argument) + CiA 402 Fault on `joint`.
  void injectDriveFault(const std::string& joint, std::uint16_t errorCode);
  void setHeartbeatStopped(const std::string& joint, bool stopped);
  /// The next SDO access to index:sub of `joint` aborts with `code` (std::length_error when
  /// kMaxSdoAbortInjections are pending).
  void injectSdoAbort(const std::string& joint, std::uint16_t index, std::uint8_t subIndex,
                      std::uint32_t code);
  void setSensorSaturated(const std::string& wrist, bool on);
  void setSensorStatusWord(const std::string& wrist, std::uint16_t word);
  /// Fx Fy Fz [N], Tx Ty Tz [Nm]; non-finite values throw std::invalid_argument.
  void setSensorWrench(const std::string& wrist, const Wrench& wrench);
  void setBusSilent(const std::string& bus, bool silent);
  /// A sphere the wrist's hand may press into (robot base frame), or none. Needs the robot
  /// (PlantOptions::robot), else std::invalid_argument; so does a non-positive radius or
  /// stiffness.
  void setContactBody(const std::string& wrist, const std::optional<ContactBody>& body);
  /// The hand's last penetration into its contact body [m] (0: none).
  double contactDepth(const std::string& wrist) const;
  /// The hand's palm point in the base frame (nullptr without a robot).
  const Eigen::Vector3d* palm(const std::string& wrist) const;
  /// Where the drives hold the joints, indexed like the robot's q (undriven joints at home);
  /// nullptr without a robot.
  const Eigen::VectorXd* jointPositions() const noexcept;

  // -- lookup (throw std::invalid_argument naming the name and listing the valid ones) --
  DriveEmulator& drive(const std::string& joint);
  const DriveEmulator& drive(const std::string& joint) const;
  FtSensorEmulator& sensor(const std::string& wrist);
  bool busSilent(const std::string& bus) const;
  const BusCounters& counters(const std::string& bus) const;

  std::size_t driveCount() const noexcept;
  std::size_t sensorCount() const noexcept;
  std::size_t busCount() const noexcept;
  /// A multi-line report: per bus its interface, silence and counters; per drive its node, NMT
  /// and CiA 402 states and position; per sensor its wrench and status. Allocates.
  std::string status() const;

 private:
  struct Bus;
  struct DriveSlot;
  struct SensorSlot;
  struct Model;
  void updateModel() noexcept;
  std::size_t busIndex(const std::string& name) const;
  std::size_t driveIndex(const std::string& joint) const;
  std::size_t sensorIndex(const std::string& wrist) const;

  std::vector<std::unique_ptr<Bus>> buses_;
  std::vector<std::unique_ptr<DriveSlot>> drives_;
  std::vector<std::unique_ptr<SensorSlot>> sensors_;
  std::unique_ptr<Model> model_;
  std::size_t maxFramesPerPoll_ = 4096;
};

/// "unknown joint 'x' (valid: a, b, c)": the message of the lookup errors.
std::string unknownNameMessage(const std::string& what, const std::string& name,
                               const std::vector<std::string>& valid);

}  // namespace mimetic::plant
