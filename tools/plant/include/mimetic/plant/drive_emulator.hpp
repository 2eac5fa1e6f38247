#pragma once
// One emulated CiA 402 joint drive: one CANopen node (CiA 301) in cyclic synchronous position
// mode, as the master in hal/ configures and runs it (hal/canopen/drive_config.hpp).
//
//   NMT        power-up / reset node / reset communication -> boot-up (0x700 + node, byte 0x00)
//              -> pre-operational; start -> operational; stop -> stopped; enter pre-operational.
//              Reset communication restores 0x1000-0x1FFF (PDOs, heartbeat times) to factory
//              values; reset node also 0x6000-0x6FFF and clears faults. The position is kept:
//              it is the joint's physical angle.
//   heartbeat  producer every 0x1017 ms (factory value DriveParams::factoryHeartbeatMs);
//              consumer 0x1016:01 (master node << 16 | ms): armed by the first heartbeat of
//              that node after the entry is written; a gap longer than the time sends EMCY
//              0x8130 once and puts CiA 402 into Fault (the NMT state is unchanged).
//   SDO        expedited server at 0x600 + node / 0x580 + node (pre-operational and
//              operational; silent when stopped). Requests that are not 8 bytes are ignored.
//              Aborts: NoObject, NoSubIndex, ReadOnly, LengthMismatch, ValueRange (0x6060 other
//              than 8, a COB-ID change of a valid PDO, reserved transmission types, ...),
//              UnsupportedAccess (mapping a valid PDO, segmented transfers), CannotMap,
//              PdoLengthExceeded, UnknownCommand; plus injected ones (injectSdoAbort).
//   PDO        operational only. Generic mapping of 0x1600-0x1603 / 0x1A00-0x1A03 (byte-aligned
//              entries of mappable objects); factory: RPDO1 = 0x6040, TPDO1 = 0x6041, type
//              255, the others disabled. RPDO types 0..240 are acted on at the next SYNC,
//              254/255 on reception; a shorter RPDO than mapped sends EMCY 0x8210 and is
//              dropped. TPDO types 0..240 are sent every max(type, 1) SYNCs, in TPDO order;
//              254/255 (event-driven) are never sent.
//   SYNC       (operational) apply the pending RPDOs -> controlword to the CiA 402 state
//              machine (cia402_device.hpp) -> in Operation enabled with 0x6061 = 8 one step of
//              the position loop towards 0x607A (position_loop.hpp, dt = 0x60C2), else hold ->
//              update 0x6041/0x6064/0x606C/0x6077 -> send the TPDOs. All replies are sent from
//              inside onFrame(), so the TPDOs follow the SYNC at once.
//   EMCY       0x080 + node, in pre-operational and operational (suppressed when stopped).
//
// Objects: 0x1000 device type, 0x1001 error register, 0x1016:01, 0x1017, 0x1018:01-04,
// 0x1400-0x1403:01-02, 0x1600-0x1603:00-08, 0x1800-0x1803:01,02,03,05, 0x1A00-0x1A03:00-08,
// 0x603F error code, 0x6040, 0x6041, 0x6060, 0x6061, 0x6064, 0x606C, 0x6076 (mNm, read-only),
// 0x6077, 0x607A, 0x60C2:01-02.
//
// Construction allocates (the object dictionary); onFrame/poll/inject* are noexcept and
// allocation-free. Times are nanoseconds on the caller's clock, passed in.

#include <array>
#include <cstdint>

#include "mimetic/hal/canopen/bytes.hpp"
#include "mimetic/hal/canopen/cob_id.hpp"
#include "mimetic/hal/canopen/joint_units.hpp"
#include "mimetic/plant/cia402_device.hpp"
#include "mimetic/plant/frame_sink.hpp"
#include "mimetic/plant/object_dictionary.hpp"
#include "mimetic/plant/position_loop.hpp"

namespace mimetic::plant {

using hal::can::CanFrame;
using hal::canopen::NmtState;

/// The emulated joint's dynamics (joint side).
struct DriveDynamics {
  double naturalFrequencyRadPerS = 60.0;  ///< position loop wn [rad/s]
  double dampingRatio = 1.0;              ///< position loop zeta
  double maxVelocityRadPerS = 8.0;        ///< joint velocity limit [rad/s]
  double inertiaKgM2 = 0.02;              ///< torque model: tau = J qdd + b qd [kg m^2]
  double viscousNmsPerRad = 0.1;          ///< b [Nm s / rad]
};

struct DriveParams {
  std::uint8_t node = 1;                 ///< CANopen node id 1..127
  hal::canopen::JointScale scale;        ///< counts <-> radians, rated torque
  double initialJointRad = 0.0;          ///< the joint angle at power-up [rad]
  DriveDynamics dynamics;                ///< position loop and torque model
  std::uint16_t factoryHeartbeatMs = 0;  ///< 0x1017 after reset [ms]; 0: no heartbeat
  std::uint8_t factoryPeriodValue = 2;   ///< 0x60C2:01 after reset node
  std::int8_t factoryPeriodIndex = -3;   ///< 0x60C2:02 after reset node (10^index s)
  std::uint32_t serialNumber = 0;        ///< 0x1018:04; 0: the node id
};

/// Device type 0x1000: CiA 402 drive profile (0x0192), servo drive (0x0002 in bits 16..23).
inline constexpr std::uint32_t kDeviceType = 0x00020192;
inline constexpr std::uint32_t kVendorId = 0x4D494D45;  ///< 0x1018:01 ("MIME")
inline constexpr std::uint32_t kProductCode = 0x00000402;
inline constexpr std::uint32_t kRevision = 0x00010000;
inline constexpr std::uint16_t kEmcyHeartbeat = 0x8130;  ///< heartbeat or life guard error
inline constexpr std::uint16_t kEmcyPdoLength = 0x8210;  ///< PDO not processed: length
inline constexpr std::size_t kMaxSdoAbortInjections = 8;

class DriveEmulator {
 public:
  /// Builds the object dictionary with factory values, CiA 402 in Switch on disabled, the NMT
  /// state Initialising: the first poll() sends the boot-up and enters pre-operational.
  /// Throws std::invalid_argument for a node id outside 1..127, a non-positive scale or
  /// dynamics value, or an initial angle whose counts do not fit int32.
  explicit DriveEmulator(const DriveParams& params);

  /// One received frame (anything on the bus; frames for others are ignored). Replies go to
  /// `out` at once. Real-time safe.
  void onFrame(const CanFrame& frame, std::uint64_t nowNs, FrameSink& out) noexcept;
  /// Time-based events: the boot-up after power-up, heartbeats, the consumer timeout.
  /// Real-time safe.
  void poll(std::uint64_t nowNs, FrameSink& out) noexcept;

  // -- fault injection (real-time safe) --
  /// A drive fault: error register, 0x603F = code, EMCY `code` (if pre-operational or
  /// operational) and CiA 402 Fault until a fault reset.
  void injectFault(std::uint16_t errorCode, FrameSink& out) noexcept;
  /// Stops (true) or resumes the heartbeat producer, boot-up messages included.
  void setHeartbeatStopped(bool stopped) noexcept { heartbeatStopped_ = stopped; }
  /// The next SDO access (read or write) to index:sub is answered with abort `code`, once.
  /// Returns false when kMaxSdoAbortInjections are already pending.
  bool injectSdoAbort(std::uint16_t index, std::uint8_t subIndex, std::uint32_t code) noexcept;

  // -- observation --
  std::uint8_t node() const noexcept { return params_.node; }
  /// BootUp stands for Initialising (before the boot-up message).
  NmtState nmtState() const noexcept { return nmt_; }
  Cia402State cia402State() const noexcept { return device_.state(); }
  std::uint16_t statusword() const noexcept;
  std::int32_t positionCounts() const noexcept;
  double positionRad() const noexcept;
  std::int32_t targetCounts() const noexcept;
  double velocityCountsPerS() const noexcept { return loop_.velocity; }
  std::int16_t torquePerMille() const noexcept { return torque_; }
  bool heartbeatStopped() const noexcept { return heartbeatStopped_; }
  const ObjectDictionary& objects() const noexcept { return od_; }
  const DriveParams& params() const noexcept { return params_; }
  std::uint64_t syncCount() const noexcept { return syncs_; }
  std::uint64_t sdoAbortsSent() const noexcept { return sdoAborts_; }
  std::uint16_t lastEmcyCode() const noexcept { return lastEmcy_; }

 private:
  struct PendingRpdo {
    hal::canopen::FrameData data{};
    bool pending = false;
  };
  struct SdoInjection {
    std::uint32_t key = 0;
    std::uint32_t code = 0;
    bool active = false;
  };

  void boot(std::uint64_t nowNs, FrameSink& out) noexcept;
  void onNmt(const CanFrame& frame, std::uint64_t nowNs, FrameSink& out) noexcept;
  void onSync(FrameSink& out) noexcept;
  void onSdo(const CanFrame& frame, std::uint64_t nowNs, FrameSink& out) noexcept;
  void onRpdo(unsigned pdo, const CanFrame& frame, FrameSink& out) noexcept;
  std::uint32_t sdoWrite(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                         std::uint8_t size, std::uint64_t nowNs, FrameSink& out) noexcept;
  std::uint32_t validateWrite(std::uint16_t index, std::uint8_t sub,
                              std::uint32_t value) const noexcept;
  void afterWrite(std::uint16_t index, std::uint8_t sub, std::uint64_t nowNs,
                  FrameSink& out) noexcept;
  void applyRpdo(unsigned pdo, const hal::canopen::FrameData& data, FrameSink& out) noexcept;
  void applyControlword(FrameSink& out) noexcept;
  void sendTpdo(unsigned pdo, FrameSink& out) noexcept;
  void updateProcessValues() noexcept;
  void emcy(std::uint16_t code, std::uint8_t extraRegisterBits, FrameSink& out) noexcept;
  void enterFault(std::uint16_t code, std::uint8_t registerBits, FrameSink& out) noexcept;
  double periodSeconds() const noexcept;
  bool pdoValid(std::uint16_t communicationIndex) const noexcept;
  unsigned mappedBytes(std::uint16_t mappingIndex) const noexcept;

  DriveParams params_;
  ObjectDictionary od_;
  Cia402Device device_;
  PositionLoopParams loopParams_;
  PositionLoopState loop_;
  double targetWindowCounts_ = 1.0;  // |target - position| for "target reached" (1 mrad)
  std::int16_t torque_ = 0;
  NmtState nmt_ = NmtState::BootUp;
  bool bootPending_ = true;
  bool heartbeatStopped_ = false;
  std::uint64_t nextHeartbeatNs_ = 0;
  std::uint16_t heartbeatPeriodMs_ = 0;  // the 0x1017 value the schedule was made for
  // heartbeat consumer (0x1016:01)
  bool consumerArmed_ = false;  // a heartbeat of the monitored node arrived since configuring
  bool consumerFired_ = false;  // the timeout was reported; re-armed by the next heartbeat
  std::uint64_t lastMasterHeartbeatNs_ = 0;
  std::array<PendingRpdo, 4> rpdo_{};
  std::array<std::uint8_t, 4> tpdoSyncCount_{};
  std::array<SdoInjection, kMaxSdoAbortInjections> sdoInjections_{};
  std::uint64_t syncs_ = 0;
  std::uint64_t sdoAborts_ = 0;
  std::uint16_t lastEmcy_ = 0;
};

}  // namespace mimetic::plant
