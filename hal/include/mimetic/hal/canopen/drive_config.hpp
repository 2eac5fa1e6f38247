#pragma once
// The SDO configuration of a CiA 402 drive for cyclic synchronous position (CSP) mode, as data:
// the master runs these steps in order with SdoTransaction (pre-operational state, before NMT
// start). Configure time: allocates.
//
//   1. disable every PDO (COB-ID bit 31) before touching its mapping: RPDO1..4, TPDO1..4
//   2. RPDO1 0x1400/0x1600: controlword 0x6040 (16) + target position 0x607A (32), type 1
//      TPDO1 0x1800/0x1A00: statusword 0x6041 (16) + position actual 0x6064 (32), type 1
//      TPDO2 0x1801/0x1A01: velocity actual 0x606C (32) + torque actual 0x6077 (16), type 1
//      (transmission type 1: RPDO acted on / TPDO sent at every SYNC); mapping count 0 while
//      mapping, then the number of entries; then the COB-ID with bit 31 clear
//   3. heartbeat producer 0x1017 (ms), heartbeat consumer 0x1016:01 (master node, ms)
//   4. interpolation period 0x60C2:01 = period, 0x60C2:02 = -3 (10^-3 s)
//   5. modes of operation 0x6060 = 8 (CSP), verified by reading 0x6061 (display) = 8.
// RPDO2..4 and TPDO3..4 stay disabled, so a drive's factory mapping adds no bus load.

#include <cstdint>
#include <vector>

namespace mimetic::hal::canopen {

inline constexpr std::int8_t kModeCsp = 8;

struct SdoStep {
  enum class Access : std::uint8_t { Write, ReadVerify };
  Access access = Access::Write;
  std::uint16_t index = 0;
  std::uint8_t subIndex = 0;
  std::uint8_t size = 0;    ///< bytes: 1, 2 or 4
  std::uint32_t value = 0;  ///< Write: written; ReadVerify: the value the read must return
  const char* what = "";    ///< e.g. "RPDO1 mapping entry 1 (controlword 0x6040)"
};

struct CspDriveSettings {
  std::uint8_t node = 1;
  std::uint16_t heartbeatProducerMs = 100;  ///< 0x1017; 0 disables
  std::uint8_t masterNodeId = 0;            ///< node id of the master's heartbeat; 0: none
  std::uint16_t heartbeatConsumerMs = 0;    ///< 0x1016:01 timeout; 0 disables
  std::uint8_t interpolationPeriodMs = 2;   ///< 0x60C2, the cycle period
};

/// The steps for one drive, in order.
std::vector<SdoStep> cspConfigurationSequence(const CspDriveSettings& settings);

/// PDO mapping entry: index << 16 | sub-index << 8 | bit length.
constexpr std::uint32_t pdoMappingEntry(std::uint16_t index, std::uint8_t subIndex,
                                        std::uint8_t bits) noexcept {
  return static_cast<std::uint32_t>(index) << 16 | static_cast<std::uint32_t>(subIndex) << 8 | bits;
}

}  // namespace mimetic::hal::canopen
