#pragma once
// The result of decoding one received CAN frame as a given protocol object (CANopen, CiA 402,
// ATI NETCANOEM). Decoders never throw and never allocate: they return one of these and leave
// the output untouched unless the result is Ok. Real-time safe.

#include <cstdint>

namespace mimetic::hal::canopen {

enum class FrameStatus : std::uint8_t {
  Ok,
  WrongId,      ///< the frame is not this object (other COB-ID, node or opcode): not an error
  WrongFormat,  ///< right id but remote, error, extended or FD frame where classic is expected
  WrongLength,  ///< right id, wrong number of data bytes
  BadContent,   ///< right id and length, but a field holds a value the protocol does not allow
};

/// "ok", "wrong id", ... (static strings).
const char* toString(FrameStatus status) noexcept;

}  // namespace mimetic::hal::canopen
