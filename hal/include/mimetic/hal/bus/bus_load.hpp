#pragma once
// Worst-case CAN bus time of frames, for bus planning (configure time; pure).
//
// Classic CAN (ISO 11898-1), n data bytes, including the 3-bit interframe space:
//   11-bit id: 8n + 47 bits + floor((34 + 8n - 1) / 4) stuff bits   (n = 8: 135 bits)
//   29-bit id: 8n + 67 bits + floor((54 + 8n - 1) / 4) stuff bits
// CAN FD: the arbitration phase and the end of frame at the nominal bit rate, the data phase
// (ESI, DLC, data, stuff count, CRC 17 for n <= 16 or CRC 21 above, its fixed stuff bits) at the
// data bit rate when the bit rate switch is used:
//   nominal: SOF, id, RRS, IDE, FDF, res, BRS (17 bits, 36 with a 29-bit id) + floor((b-1)/4)
//            stuff bits, CRC delimiter, ACK, ACK delimiter, EOF 7, IFS 3 (13 bits)
//   data:    ESI 1 + DLC 4 + 8n + floor((5 + 8n - 1) / 4) + 4 + CRC + ceil((4 + CRC) / 4)
// The FD payload n must be a valid FD length (0..8, 12, 16, 20, 24, 32, 48, 64).

#include <cstdint>

namespace mimetic::hal::bus {

constexpr unsigned classicFrameBits(unsigned bytes, bool extendedId = false) noexcept {
  const unsigned fixed = extendedId ? 67 : 47;
  const unsigned stuffed = extendedId ? 54 : 34;
  return 8 * bytes + fixed + (stuffed + 8 * bytes - 1) / 4;
}

struct FdFrameBits {
  unsigned nominal = 0;  ///< bits at the nominal (arbitration) bit rate
  unsigned data = 0;     ///< bits at the data bit rate (nominal rate without bit rate switch)
};
constexpr FdFrameBits fdFrameBits(unsigned bytes, bool extendedId = false) noexcept {
  const unsigned head = extendedId ? 36 : 17;
  const unsigned crc = bytes <= 16 ? 17 : 21;
  FdFrameBits b;
  b.nominal = head + (head - 1) / 4 + 13;
  b.data = 1 + 4 + 8 * bytes + (5 + 8 * bytes - 1) / 4 + 4 + crc + (4 + crc + 3) / 4;
  return b;
}

/// Smallest valid CAN FD payload length holding `bytes` (0..64).
constexpr unsigned fdPayloadLength(unsigned bytes) noexcept {
  if (bytes <= 8) return bytes;
  constexpr unsigned kLengths[] = {12, 16, 20, 24, 32, 48, 64};
  for (unsigned l : kLengths) {
    if (bytes <= l) return l;
  }
  return 64;
}

/// Worst-case time on the bus of one frame [s].
double frameSeconds(unsigned bytes, bool fd, bool bitrateSwitch, double nominalBps, double dataBps,
                    bool extendedId = false) noexcept;

}  // namespace mimetic::hal::bus
