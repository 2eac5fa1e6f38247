#pragma once
// The CANopen boot of the CiA 402 drives on one or more buses, before the cycle starts
// (csp_bus.hpp). All buses and all nodes proceed in parallel, one SDO transfer per node at a
// time:
//
//   1. NMT reset communication to every configured node; wait for each boot-up message
//      (heartbeat state 0), a timeout per node
//   2. the SDO configuration of drive_config.hpp (PDO mapping, heartbeat producer and consumer,
//      interpolation period, CSP mode verified through 0x6061), expedited, with timeouts; an
//      abort ends the boot with the drive, the object and the decoded abort code
//   3. NMT start per node; wait for a heartbeat reporting Operational
//
// Configure time only: allocates, blocks (waits through BootClock::idle) and throws BootError
// whose message names the bus, the drive, the step and what went wrong.

#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mimetic/hal/can/can_channel.hpp"
#include "mimetic/hal/canopen/drive_config.hpp"

namespace mimetic::hal::canopen {

class BootError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BootNode {
  std::uint8_t node = 1;
  std::string name;  ///< e.g. "drive r_elbow_p": how messages name it
};

struct BootBus {
  can::CanChannel* channel = nullptr;  ///< must stay valid during the boot
  std::string name;                    ///< e.g. "bus 'r_elbow' (can3)"
  std::vector<BootNode> nodes;
};

struct BootTiming {
  std::uint64_t bootUpTimeoutNs = 2'000'000'000;       ///< per node after reset communication
  std::uint64_t sdoTimeoutNs = 100'000'000;            ///< per SDO transfer
  std::uint64_t operationalTimeoutNs = 1'000'000'000;  ///< heartbeat Operational after start
};

/// How the boot tells time and waits. now(): CLOCK_MONOTONIC [ns]; idle(): called when no
/// frame is pending (the system clock sleeps 100 us; tests step an emulator and a simulated
/// clock instead); log(): progress lines (may be empty).
struct BootClock {
  std::function<std::uint64_t()> now;
  std::function<void()> idle;
  std::function<void(const std::string&)> log;
};
/// CLOCK_MONOTONIC and a 100 us sleep, no log.
BootClock systemBootClock();

/// Boots every node of `buses`. `settings` is the template of each drive's CSP settings (its
/// node field is replaced per node). Throws BootError; on return every node is Operational.
void bootDrives(std::span<BootBus> buses, const CspDriveSettings& settings,
                const BootTiming& timing, const BootClock& clock);

}  // namespace mimetic::hal::canopen
