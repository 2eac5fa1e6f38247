#pragma once
// The cyclic part of the CANopen master for one bus of CiA 402 drives in cyclic synchronous
// position mode (after bus_boot.hpp configured and started them). Per control cycle:
//
//   onFrame()  for every received frame (the caller drains the channel): TPDO1/TPDO2 feedback,
//              heartbeats (the master's heartbeat consumer), EMCY -> latched drive faults
//   send()     closes the feedback window of the previous SYNC (stale drives are counted),
//              steps each drive's CiA 402 state machine, sends RPDO1 {controlword, target}
//              per drive, then one SYNC, then the master's heartbeat when it is due
//
// The TPDOs a SYNC triggers are the feedback of the next cycle: a drive whose TPDO1 or TPDO2
// has not arrived by then is stale (flagged per drive; feedbackComplete() tells a caller that
// can wait, as the HIL tests do). A drive that enters Fault is not reset automatically: its
// target drops to Switch on disabled until clearFaults() and enable() ask again.
//
// Real-time safe after construction: onFrame, send and the accessors are noexcept and never
// allocate. Construction (configure time) allocates.

#include <cstdint>
#include <span>
#include <vector>

#include "mimetic/hal/can/can_channel.hpp"
#include "mimetic/hal/canopen/cia402.hpp"
#include "mimetic/hal/canopen/cob_id.hpp"
#include "mimetic/hal/canopen/joint_units.hpp"

namespace mimetic::hal::canopen {

/// Latched fault bits of one drive (DriveFaults::bits).
namespace drive_fault {
inline constexpr std::uint16_t kEmergency = 1u << 0;          ///< an EMCY with a non-zero code
inline constexpr std::uint16_t kHeartbeatLost = 1u << 1;      ///< no heartbeat within the timeout
inline constexpr std::uint16_t kNmtState = 1u << 2;           ///< heartbeat: not Operational
inline constexpr std::uint16_t kDriveFault = 1u << 3;         ///< statusword: Fault (reaction)
inline constexpr std::uint16_t kTransitionTimeout = 1u << 4;  ///< a CiA 402 transition stuck
inline constexpr std::uint16_t kFeedbackStale = 1u << 5;      ///< stale for staleLimit cycles
inline constexpr std::uint16_t kBadFrame = 1u << 6;    ///< a frame with its PDO id did not decode
inline constexpr std::uint16_t kBadCommand = 1u << 7;  ///< a non-finite or out-of-range target
}  // namespace drive_fault

/// "EMCY", "heartbeat lost", ... for one bit (static strings).
const char* driveFaultName(std::uint16_t bit) noexcept;

struct DriveFaults {
  std::uint16_t bits = 0;                     ///< drive_fault bits, latched until clearFaults()
  std::uint16_t emcyCode = 0;                 ///< the last non-zero EMCY error code
  std::uint8_t emcyRegister = 0;              ///< its error register (0x1001)
  std::uint32_t emcyCount = 0;                ///< EMCY frames received (including resets, code 0)
  NmtState nmtState = NmtState::Operational;  ///< the state the last heartbeat reported
  std::uint64_t firstFaultNs = 0;             ///< time of the first latched bit
  std::uint64_t lastHeartbeatNs = 0;          ///< when the last heartbeat came (0: never)
};

/// What the master knows of one drive after the latest frames.
struct DriveFeedback {
  double position = 0.0;  ///< [rad] joint angle (0x6064 through the joint's scale)
  double velocity = 0.0;  ///< [rad/s] (0x606C)
  double torque = 0.0;    ///< [Nm] joint torque (0x6077 per mille of rated torque)
  std::int32_t positionCounts = 0;
  std::uint16_t statusword = 0;
  Cia402State state = Cia402State::Unknown;
  bool received = false;          ///< TPDO1 and TPDO2 have been received at least once
  bool fresh = false;             ///< both TPDOs arrived after the last SYNC sent
  std::uint32_t staleCycles = 0;  ///< consecutive closed windows without fresh feedback
  std::uint64_t staleTotal = 0;   ///< all such windows since construction
  std::uint64_t timestampNs = 0;  ///< receive time of the last TPDO1 [CLOCK_MONOTONIC ns]
};

/// Per-drive results of the last send().
struct DriveCommand {
  std::uint16_t controlword = 0;
  std::int32_t targetCounts = 0;  ///< what RPDO1 carried
  Cia402Drive::Status status = Cia402Drive::Status::InProgress;
  bool reseeded = false;  ///< this send entered Operation enabled: restart from the measurement
};

struct BusCounters {
  std::uint64_t framesReceived = 0;
  std::uint64_t unexpectedFrames = 0;  ///< ids that are no drive of this bus (or SDO leftovers)
  std::uint64_t badFrames = 0;         ///< a drive's ids, but a frame that did not decode
  std::uint64_t errorFrames = 0;       ///< controller error frames
  std::uint64_t sendFailures = 0;      ///< frames the channel did not accept
  std::uint64_t cycles = 0;            ///< SYNCs sent
};

struct CspBusParams {
  std::uint64_t heartbeatTimeoutNs = 300'000'000;   ///< master's consumer time; 0 disables
  std::uint64_t transitionTimeoutNs = 500'000'000;  ///< per CiA 402 transition
  std::uint32_t staleLimit = 3;   ///< consecutive stale windows that latch kFeedbackStale
  std::uint8_t masterNodeId = 0;  ///< 0: the master sends no heartbeat
  std::uint64_t masterHeartbeatPeriodNs = 0;  ///< its period
};

struct CspDriveSpec {
  std::uint8_t node = 1;
  JointScale scale;
};

class CspBus {
 public:
  /// `channel` must outlive the bus. Throws std::invalid_argument for an invalid or repeated
  /// node id. Configure time.
  CspBus(can::CanChannel& channel, std::vector<CspDriveSpec> drives, const CspBusParams& params);

  std::size_t driveCount() const noexcept { return drives_.size(); }
  const can::CanChannel& channel() const noexcept { return channel_; }

  /// Drive target states (the next send() starts moving). enable() asks for Operation enabled,
  /// and resets a drive's CiA 402 fault only after clearFaults() cleared its latched bits.
  void enable(std::uint64_t nowNs) noexcept;
  void disable(std::uint64_t nowNs) noexcept;
  void clearFaults() noexcept;
  /// Starts the heartbeat consumer of every drive as if a heartbeat arrived at `nowNs`: the
  /// boot consumed the drives' last heartbeats, and a drive that dies right after it must
  /// still be caught.
  void armHeartbeatConsumer(std::uint64_t nowNs) noexcept;

  /// Consumes one received frame if it belongs to this bus's CANopen traffic (true), else
  /// leaves it (false: the caller may route it elsewhere, e.g. to an F/T sensor).
  bool onFrame(const can::CanFrame& frame, std::uint64_t nowNs) noexcept;

  /// One cycle's transmission: `targets` [rad], one per drive in construction order. A
  /// non-finite or unrepresentable target holds the previous one and latches kBadCommand.
  void send(std::span<const double> targets, std::uint64_t nowNs) noexcept;

  /// True when every drive's TPDO1 and TPDO2 arrived after the last SYNC.
  bool feedbackComplete() const noexcept;
  /// True when no drive has a latched fault bit.
  bool healthy() const noexcept;
  /// True when every drive reports Operation enabled.
  bool allEnabled() const noexcept;

  const DriveFeedback& feedback(std::size_t i) const noexcept { return drives_[i].feedback; }
  const DriveFaults& faults(std::size_t i) const noexcept { return drives_[i].faults; }
  const DriveCommand& command(std::size_t i) const noexcept { return drives_[i].command; }
  std::uint8_t node(std::size_t i) const noexcept { return drives_[i].spec.node; }
  const BusCounters& counters() const noexcept { return counters_; }

 private:
  struct Drive {
    CspDriveSpec spec;
    Cia402Drive control;
    DriveFeedback feedback;
    DriveFaults faults;
    DriveCommand command;
    bool tpdo1 = false, tpdo2 = false;  // since the last SYNC
    bool heartbeatSeen = false;
  };
  void latch(Drive& d, std::uint16_t bit, std::uint64_t nowNs) noexcept;
  void closeFeedbackWindow(std::uint64_t nowNs) noexcept;

  can::CanChannel& channel_;
  std::vector<Drive> drives_;
  std::vector<can::CanFrame> tx_;  // one cycle's frames, sized at construction
  std::array<std::int16_t, 128> driveOfNode_{};
  CspBusParams params_;
  BusCounters counters_;
  std::uint64_t lastMasterHeartbeatNs_ = 0;
  bool masterHeartbeatSent_ = false;
};

}  // namespace mimetic::hal::canopen
