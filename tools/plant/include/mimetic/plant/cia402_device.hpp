#pragma once
// The device side of CiA 402 device control (IEC 61800-7-201, 6.3): the state machine a drive
// runs on the controlword it receives, and the statusword it reports. The master side
// (nextControlword, Cia402Drive) lives in hal/canopen/cia402.hpp; this is its counterpart.
//
//   transition  from                  controlword (bits 7,3..0)  to
//   2           Switch on disabled    shutdown   0xxx x110       Ready to switch on
//   3           Ready to switch on    switch on  0xxx 0111/1111  Switched on
//   4           Switched on           enable op  0xxx 1111       Operation enabled
//   5           Operation enabled     disable op 0xxx 0111       Switched on
//   6 / 8       Switched on / Op. en. shutdown                   Ready to switch on
//   7, 9, 10    Ready / Switched / Op disable voltage 0xxx xx0x  Switch on disabled
//   7, 10       Ready / Switched on   quick stop 0xxx x01x       Switch on disabled
//   11          Operation enabled     quick stop                 Quick stop active
//   12          Quick stop active     disable voltage            Switch on disabled
//   16          Quick stop active     enable op                  Operation enabled
//   13+14       any                   (fault event)              Fault (reaction is immediate)
//   15          Fault                 rising edge of bit 7       Switch on disabled
// Not ready to switch on (transition 1) is passed at power-up; one controlword makes at most
// one transition (0x0F in Ready to switch on goes to Switched on, the next one to Operation
// enabled). While bit 7 is set no other command is acted on. Real-time safe.

#include <cstdint>

#include "mimetic/hal/canopen/cia402.hpp"

namespace mimetic::plant {

using hal::canopen::Cia402State;

/// Extra statusword bits the drive reports besides the state bits.
namespace statusbits {
inline constexpr std::uint16_t kVoltageEnabled = 0x0010;  ///< bit 4
inline constexpr std::uint16_t kRemote = 0x0200;          ///< bit 9: controlled over CAN
inline constexpr std::uint16_t kTargetReached = 0x0400;   ///< bit 10
inline constexpr std::uint16_t kInternalLimit = 0x0800;   ///< bit 11: velocity limit active
inline constexpr std::uint16_t kFollowsTarget = 0x1000;   ///< bit 12 in CSP: follows 0x607A
}  // namespace statusbits

class Cia402Device {
 public:
  enum class Event : std::uint8_t {
    None,        ///< no transition
    Transition,  ///< the state changed (not a fault reset)
    FaultReset,  ///< transition 15: the fault was cleared
  };

  /// Acts on one received controlword. Real-time safe.
  Event apply(std::uint16_t controlword) noexcept;
  /// A fault occurred (transitions 13 + 14). Real-time safe.
  void fault() noexcept { state_ = Cia402State::Fault; }
  /// Power-up / reset node: Switch on disabled, no fault, no controlword seen.
  void reset() noexcept {
    state_ = Cia402State::SwitchOnDisabled;
    lastControlword_ = 0;
  }

  Cia402State state() const noexcept { return state_; }
  /// The state bits of the statusword (the values of hal/canopen/cia402.hpp's table) plus
  /// voltage enabled and remote; the caller adds target reached / limit / follows target.
  std::uint16_t statusword() const noexcept;

 private:
  Cia402State state_ = Cia402State::SwitchOnDisabled;
  std::uint16_t lastControlword_ = 0;
};

}  // namespace mimetic::plant
