// The CSP drive configuration sequence (CiA 301 PDO objects, CiA 402 objects).
#include "mimetic/hal/canopen/drive_config.hpp"

#include "mimetic/hal/canopen/cob_id.hpp"

namespace mimetic::hal::canopen {

namespace {

constexpr std::uint32_t kPdoInvalid = 0x80000000u;  // COB-ID bit 31: PDO does not exist

SdoStep write(std::uint16_t index, std::uint8_t sub, std::uint8_t size, std::uint32_t value,
              const char* what) {
  return {SdoStep::Access::Write, index, sub, size, value, what};
}

struct PdoPlan {
  std::uint16_t communication;
  std::uint16_t mapping;
  std::uint32_t cobId;
  std::uint32_t entries[2];
  const char* names[4];  // transmission type, clear mapping, entry 1, entry 2
  const char* enable;
  const char* count;
};

void addPdo(std::vector<SdoStep>& steps, const PdoPlan& p) {
  steps.push_back(write(p.communication, 2, 1, 1, p.names[0]));
  steps.push_back(write(p.mapping, 0, 1, 0, p.names[1]));
  steps.push_back(write(p.mapping, 1, 4, p.entries[0], p.names[2]));
  steps.push_back(write(p.mapping, 2, 4, p.entries[1], p.names[3]));
  steps.push_back(write(p.mapping, 0, 1, 2, p.count));
  steps.push_back(write(p.communication, 1, 4, p.cobId, p.enable));
}

}  // namespace

std::vector<SdoStep> cspConfigurationSequence(const CspDriveSettings& s) {
  const std::uint8_t n = s.node;
  std::vector<SdoStep> steps;
  steps.reserve(40);
  static const char* const kDisableRpdo[4] = {"disable RPDO1", "disable RPDO2", "disable RPDO3",
                                              "disable RPDO4"};
  static const char* const kDisableTpdo[4] = {"disable TPDO1", "disable TPDO2", "disable TPDO3",
                                              "disable TPDO4"};
  for (unsigned i = 0; i < 4; ++i) {
    steps.push_back(write(static_cast<std::uint16_t>(0x1400 + i), 1, 4,
                          kPdoInvalid | rpdoId(i + 1, n), kDisableRpdo[i]));
  }
  for (unsigned i = 0; i < 4; ++i) {
    steps.push_back(write(static_cast<std::uint16_t>(0x1800 + i), 1, 4,
                          kPdoInvalid | tpdoId(i + 1, n), kDisableTpdo[i]));
  }
  addPdo(steps, {0x1400,
                 0x1600,
                 rpdoId(1, n),
                 {pdoMappingEntry(0x6040, 0, 16), pdoMappingEntry(0x607A, 0, 32)},
                 {"RPDO1 transmission type 1 (SYNC)", "RPDO1 mapping: clear",
                  "RPDO1 mapping entry 1: controlword 0x6040",
                  "RPDO1 mapping entry 2: target "
                  "position 0x607A"},
                 "enable RPDO1",
                 "RPDO1 mapping: 2 entries"});
  addPdo(steps, {0x1800,
                 0x1A00,
                 tpdoId(1, n),
                 {pdoMappingEntry(0x6041, 0, 16), pdoMappingEntry(0x6064, 0, 32)},
                 {"TPDO1 transmission type 1 (every SYNC)", "TPDO1 mapping: clear",
                  "TPDO1 mapping entry 1: statusword 0x6041",
                  "TPDO1 mapping entry 2: position actual 0x6064"},
                 "enable TPDO1",
                 "TPDO1 mapping: 2 entries"});
  addPdo(steps, {0x1801,
                 0x1A01,
                 tpdoId(2, n),
                 {pdoMappingEntry(0x606C, 0, 32), pdoMappingEntry(0x6077, 0, 16)},
                 {"TPDO2 transmission type 1 (every SYNC)", "TPDO2 mapping: clear",
                  "TPDO2 mapping entry 1: velocity actual 0x606C",
                  "TPDO2 mapping entry 2: torque actual 0x6077"},
                 "enable TPDO2",
                 "TPDO2 mapping: 2 entries"});
  steps.push_back(write(0x1017, 0, 2, s.heartbeatProducerMs, "heartbeat producer time 0x1017"));
  if (s.masterNodeId != 0 && s.heartbeatConsumerMs != 0) {
    steps.push_back(write(0x1016, 1, 4,
                          static_cast<std::uint32_t>(s.masterNodeId) << 16 | s.heartbeatConsumerMs,
                          "heartbeat consumer 0x1016:01 (master)"));
  }
  steps.push_back(write(0x60C2, 1, 1, s.interpolationPeriodMs, "interpolation period value"));
  steps.push_back(write(0x60C2, 2, 1, static_cast<std::uint8_t>(-3 & 0xFF),
                        "interpolation period index (10^-3 s)"));
  steps.push_back(write(0x6060, 0, 1, static_cast<std::uint32_t>(kModeCsp),
                        "modes of operation 0x6060 = 8 (CSP)"));
  steps.push_back({SdoStep::Access::ReadVerify, 0x6061, 0, 1, static_cast<std::uint32_t>(kModeCsp),
                   "modes of operation display 0x6061 = 8 (CSP)"});
  return steps;
}

}  // namespace mimetic::hal::canopen
