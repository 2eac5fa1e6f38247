#pragma once
// The process data objects of a CiA 402 drive in cyclic synchronous position mode, as this
// firmware maps them (drive_config.hpp writes the mapping). Little-endian, classic CAN.
//
//   RPDO1 (0x200 + node, 6 bytes): controlword 0x6040 u16, target position 0x607A i32
//   TPDO1 (0x180 + node, 6 bytes): statusword 0x6041 u16, position actual 0x6064 i32
//   TPDO2 (0x280 + node, 6 bytes): velocity actual 0x606C i32, torque actual 0x6077 i16
//
// Positions in encoder counts, velocity in counts/s, torque in per mille of the rated torque
// (0x6076). Real-time safe.

#include <cstdint>

#include "mimetic/hal/canopen/cob_id.hpp"

namespace mimetic::hal::canopen {

inline constexpr std::uint8_t kRpdo1Bytes = 6;
inline constexpr std::uint8_t kTpdo1Bytes = 6;
inline constexpr std::uint8_t kTpdo2Bytes = 6;

struct Rpdo1 {
  std::uint16_t controlword = 0;
  std::int32_t targetPosition = 0;  ///< [counts]
};
struct Tpdo1 {
  std::uint16_t statusword = 0;
  std::int32_t positionActual = 0;  ///< [counts]
};
struct Tpdo2 {
  std::int32_t velocityActual = 0;  ///< [counts/s]
  std::int16_t torqueActual = 0;    ///< [per mille of rated torque]
};

CanFrame encodeRpdo1(std::uint8_t node, const Rpdo1& pdo) noexcept;
CanFrame encodeTpdo1(std::uint8_t node, const Tpdo1& pdo) noexcept;
CanFrame encodeTpdo2(std::uint8_t node, const Tpdo2& pdo) noexcept;
FrameStatus decodeRpdo1(const CanFrame& frame, std::uint8_t node, Rpdo1& out) noexcept;
FrameStatus decodeTpdo1(const CanFrame& frame, std::uint8_t node, Tpdo1& out) noexcept;
FrameStatus decodeTpdo2(const CanFrame& frame, std::uint8_t node, Tpdo2& out) noexcept;

}  // namespace mimetic::hal::canopen
