#pragma once
// CiA 402 (IEC 61800-7-201) device control: the statusword -> state decoding, the controlword
// for the next transition towards a target, and a per-drive state machine with a timeout per
// transition, fault reset on a rising edge of controlword bit 7, and position re-seeding.
// Everything here is real-time safe (noexcept, no allocation); times are CLOCK_MONOTONIC
// nanoseconds passed in by the caller.
//
//   statusword bits: 0 ready to switch on, 1 switched on, 2 operation enabled, 3 fault,
//                    4 voltage enabled, 5 quick stop (active low), 6 switch on disabled
//   state                   mask    value
//   Not ready to switch on  0x004F  0x0000
//   Switch on disabled      0x004F  0x0040
//   Ready to switch on      0x006F  0x0021
//   Switched on             0x006F  0x0023
//   Operation enabled       0x006F  0x0027
//   Quick stop active       0x006F  0x0007
//   Fault reaction active   0x004F  0x000F
//   Fault                   0x004F  0x0008

#include <cstdint>

namespace mimetic::hal::canopen {

enum class Cia402State : std::uint8_t {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
  Unknown,  ///< a bit pattern no state has
};
const char* toString(Cia402State state) noexcept;

/// The state a statusword reports (pure; the table above).
Cia402State decodeStatusword(std::uint16_t statusword) noexcept;

/// Controlword commands (bits 0..3 and 7).
namespace controlword {
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kDisableOperation = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kFaultReset = 0x0080;  ///< acts on the rising edge of bit 7
}  // namespace controlword

enum class Cia402Target : std::uint8_t {
  SwitchOnDisabled,  ///< power stage off (via disable operation / shutdown / disable voltage)
  OperationEnabled,
};

/// The controlword to send now, in `state`, to move one transition towards `target`.
/// `previous` is the controlword sent last: a fault reset is the rising edge of bit 7, so in
/// Fault this gives 0x00 first, 0x80 after 0x00, and holds 0x80 while the drive resets.
/// Not ready to switch on and Fault reaction active are left by the drive alone (0x00).
std::uint16_t nextControlword(Cia402State state, Cia402Target target,
                              std::uint16_t previous) noexcept;

/// One drive's device-control state machine, stepped once per cycle with the latest feedback.
class Cia402Drive {
 public:
  enum class Status : std::uint8_t {
    InProgress,  ///< transitions under way
    Reached,     ///< in the target state
    Timeout,     ///< stuck in state() longer than the transition timeout (retried)
    Faulted,     ///< in Fault while the target is SwitchOnDisabled (no reset attempted)
  };
  struct Output {
    std::uint16_t controlword = 0;
    std::int32_t targetPosition = 0;  ///< [counts] the RPDO's 0x607A
    Status status = Status::InProgress;
    Cia402State state = Cia402State::Unknown;
    bool reseeded = false;  ///< this cycle entered Operation enabled: re-seed from seedPosition()
  };

  explicit Cia402Drive(std::uint64_t transitionTimeoutNs = 500'000'000) noexcept
      : timeoutNs_(transitionTimeoutNs) {}

  /// Sets the target; the next step starts moving towards it.
  void setTarget(Cia402Target target, std::uint64_t nowNs) noexcept;
  Cia402Target target() const noexcept { return target_; }

  /// One cycle. `statusword` and `measuredPosition` come from the latest TPDO1, `commanded` is
  /// the controller's target [counts]. Until the drive has been in Operation enabled for one
  /// full cycle the target position sent is the measured position (so enabling never makes the
  /// joint jump); the cycle that first sees Operation enabled sets `reseeded` and the caller
  /// must restart its trajectory from seedPosition(). After that `commanded` is passed through.
  Output step(std::uint16_t statusword, std::int32_t measuredPosition, std::int32_t commanded,
              std::uint64_t nowNs) noexcept;

  Cia402State state() const noexcept { return state_; }
  std::int32_t seedPosition() const noexcept { return seed_; }
  /// Number of transition timeouts since the last setTarget.
  unsigned timeouts() const noexcept { return timeouts_; }

 private:
  std::uint64_t timeoutNs_;
  Cia402Target target_ = Cia402Target::SwitchOnDisabled;
  Cia402State state_ = Cia402State::Unknown;
  std::uint64_t stateSinceNs_ = 0;
  std::uint16_t lastControlword_ = controlword::kDisableVoltage;
  std::int32_t seed_ = 0;
  bool enabledSeen_ = false;  // at least one step in Operation enabled since (re)entering it
  bool fresh_ = true;         // no step since setTarget / construction
  unsigned timeouts_ = 0;
};
const char* toString(Cia402Drive::Status status) noexcept;

}  // namespace mimetic::hal::canopen
