#pragma once
// The sensor-side NETCANOEM replies that hal/ft/netcanoem.hpp has no encoder for (it encodes
// READ_SG, matrix, counts-per-unit and unit-code replies; these complete the set for the
// emulator). Layouts as in netcanoem.hpp's table, big-endian. Real-time safe.

#include <array>
#include <cstdint>

#include "mimetic/hal/ft/netcanoem.hpp"

namespace mimetic::plant {

/// READ_SERIAL reply (opcode 0x5): 8 ASCII bytes, unused ones NUL.
hal::can::CanFrame encodeSerial(std::uint8_t baseId, const std::array<char, 8>& serial) noexcept;
/// READ_FIRMWARE reply (opcode 0xF): major u8, minor u8, build u16.
hal::can::CanFrame encodeFirmware(std::uint8_t baseId, std::uint8_t major, std::uint8_t minor,
                                  std::uint16_t build) noexcept;
/// SET_ACTIVE_CAL reply (opcode 0x6): the calibration now active, 1 byte.
hal::can::CanFrame encodeActiveCalibration(std::uint8_t baseId, std::uint8_t calibration) noexcept;
/// READ_DIAGNOSTIC reply (opcode 0x9): an int16 ADC reading.
hal::can::CanFrame encodeDiagnostic(std::uint8_t baseId, std::int16_t reading) noexcept;

}  // namespace mimetic::plant
