#pragma once
// One CAN frame as every part of the HAL passes it: classic CAN 2.0 (up to 8 data bytes) or
// CAN FD (up to 64), 11-bit or 29-bit identifier, with the receive timestamp the channel
// filled in. Plain data, fixed size: frames are copied, never allocated.

#include <array>
#include <cstdint>

namespace mimetic::hal::can {

struct CanFrame {
  std::uint32_t id = 0;           ///< 11-bit (standard) or 29-bit (extended) identifier
  std::uint8_t length = 0;        ///< data bytes: 0..8 classic, 0..64 FD (valid FD lengths only)
  bool extended = false;          ///< 29-bit identifier
  bool fd = false;                ///< CAN FD frame
  bool bitrateSwitch = false;     ///< FD: data phase at the data bitrate
  bool remote = false;            ///< remote transmission request (classic only)
  bool error = false;             ///< an error frame reported by the controller (see error class)
  std::uint64_t timestampNs = 0;  ///< receive time, CLOCK_MONOTONIC [ns]; 0 if unknown
  std::array<std::uint8_t, 64> data{};
};

}  // namespace mimetic::hal::can
