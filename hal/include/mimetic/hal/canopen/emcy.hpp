#pragma once
// Emergency objects (CiA 301 7.2.7): COB-ID 0x080 + node, 8 bytes: error code u16 (LE), error
// register 0x1001 u8, 5 manufacturer-specific bytes. Error code 0x0000 means "error reset or no
// error" (the device left the error state). Real-time safe.

#include <array>
#include <cstdint>

#include "mimetic/hal/canopen/cob_id.hpp"

namespace mimetic::hal::canopen {

struct Emergency {
  std::uint8_t node = 0;
  std::uint16_t errorCode = 0;
  std::uint8_t errorRegister = 0;  ///< object 0x1001: bit 0 generic, 1 current, 2 voltage, ...
  std::array<std::uint8_t, 5> manufacturer{};
};

/// Error-code classes of CiA 301 table 21 (the high byte / nibble of the code).
enum class EmcyClass : std::uint8_t {
  NoError,         ///< 0x00xx: error reset or no error
  Generic,         ///< 0x10xx
  Current,         ///< 0x2xxx
  Voltage,         ///< 0x3xxx
  Temperature,     ///< 0x4xxx
  Hardware,        ///< 0x5xxx device hardware
  Software,        ///< 0x6xxx device software
  Additional,      ///< 0x7xxx additional modules
  Monitoring,      ///< 0x8xxx (communication, protocol)
  External,        ///< 0x9xxx external error
  DeviceSpecific,  ///< 0xFFxx
  Unknown,         ///< anything else (0x1100-0x1FFF, 0xA000-0xFEFF)
};

/// Decodes an EMCY of any node (0x081..0x0FF, exactly 8 bytes).
FrameStatus decodeEmcy(const CanFrame& frame, Emergency& out) noexcept;
CanFrame encodeEmcy(const Emergency& emcy) noexcept;

EmcyClass emcyClass(std::uint16_t errorCode) noexcept;
/// "current", "voltage", ... (static strings).
const char* toString(EmcyClass c) noexcept;
/// A specific description where CiA 301 names the code ("CAN overrun (objects lost)",
/// "heartbeat or life guard error", ...), else the class name. Static strings.
const char* emcyDescription(std::uint16_t errorCode) noexcept;

}  // namespace mimetic::hal::canopen
