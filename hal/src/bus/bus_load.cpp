// Worst-case frame times.
#include "mimetic/hal/bus/bus_load.hpp"

namespace mimetic::hal::bus {

double frameSeconds(unsigned bytes, bool fd, bool bitrateSwitch, double nominalBps, double dataBps,
                    bool extendedId) noexcept {
  if (!fd) return classicFrameBits(bytes, extendedId) / nominalBps;
  const FdFrameBits b = fdFrameBits(fdPayloadLength(bytes), extendedId);
  return b.nominal / nominalBps + b.data / (bitrateSwitch ? dataBps : nominalBps);
}

}  // namespace mimetic::hal::bus
