#pragma once
// CANopen (CiA 301) identifiers of the pre-defined connection set, NMT commands, SYNC and the
// heartbeat / boot-up protocol. Pure functions on plain data: real-time safe (noexcept, no
// allocation).
//
//   object        COB-ID            direction
//   NMT           0x000             master -> nodes (2 bytes: command, node or 0 = all)
//   SYNC          0x080             master -> nodes (0 bytes)
//   EMCY          0x080 + node      node -> master (8 bytes)
//   TPDO1..4      0x180/0x280/0x380/0x480 + node   node -> master
//   RPDO1..4      0x200/0x300/0x400/0x500 + node   master -> node
//   SDO tx        0x580 + node      server (node) -> client (master)
//   SDO rx        0x600 + node      client (master) -> server (node)
//   heartbeat     0x700 + node      node -> all (1 byte: NMT state)

#include <cstdint>

#include "mimetic/hal/can/can_frame.hpp"
#include "mimetic/hal/canopen/frame_status.hpp"

namespace mimetic::hal::canopen {

using can::CanFrame;

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;
inline constexpr std::uint32_t kNmtId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kSdoTxBase = 0x580;  ///< server -> client (responses)
inline constexpr std::uint32_t kSdoRxBase = 0x600;  ///< client -> server (requests)
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

constexpr bool isValidNodeId(unsigned node) noexcept {
  return node >= kMinNodeId && node <= kMaxNodeId;
}

/// TPDO n (1..4) of `node`: 0x180, 0x280, 0x380, 0x480 + node.
constexpr std::uint32_t tpdoId(unsigned n, std::uint8_t node) noexcept {
  return 0x080u + 0x100u * n + node;
}
/// RPDO n (1..4) of `node`: 0x200, 0x300, 0x400, 0x500 + node.
constexpr std::uint32_t rpdoId(unsigned n, std::uint8_t node) noexcept {
  return 0x100u + 0x100u * n + node;
}
constexpr std::uint32_t emcyId(std::uint8_t node) noexcept {
  return kEmcyBase + node;
}
constexpr std::uint32_t sdoTxId(std::uint8_t node) noexcept {
  return kSdoTxBase + node;
}
constexpr std::uint32_t sdoRxId(std::uint8_t node) noexcept {
  return kSdoRxBase + node;
}
constexpr std::uint32_t heartbeatId(std::uint8_t node) noexcept {
  return kHeartbeatBase + node;
}

/// What a received 11-bit identifier is in the pre-defined connection set.
enum class CobKind : std::uint8_t { Nmt, Sync, Emcy, Tpdo, Rpdo, SdoTx, SdoRx, Heartbeat, Unknown };
struct CobId {
  CobKind kind = CobKind::Unknown;
  std::uint8_t node = 0;       ///< 1..127 for node objects, 0 for NMT / SYNC / unknown
  std::uint8_t pdoNumber = 0;  ///< 1..4 for TPDO / RPDO
};
/// Classifies an 11-bit identifier (values above 0x7FF are Unknown).
CobId classifyCobId(std::uint32_t id) noexcept;
const char* toString(CobKind kind) noexcept;

/// NMT commands (CiA 301 7.2.8.3.1).
enum class NmtCommand : std::uint8_t {
  Start = 0x01,
  Stop = 0x02,
  EnterPreOperational = 0x80,
  ResetNode = 0x81,
  ResetCommunication = 0x82,
};
/// The NMT frame addressing `node` (0 = all nodes).
CanFrame nmtFrame(NmtCommand command, std::uint8_t node) noexcept;
/// The SYNC frame (no counter: 0 data bytes).
CanFrame syncFrame() noexcept;

/// NMT states as a heartbeat reports them.
enum class NmtState : std::uint8_t {
  BootUp = 0x00,
  Stopped = 0x04,
  Operational = 0x05,
  PreOperational = 0x7F,
};
const char* toString(NmtState state) noexcept;

struct Heartbeat {
  std::uint8_t node = 0;
  NmtState state = NmtState::BootUp;  ///< BootUp: the boot-up message
};
/// Decodes a heartbeat / boot-up frame from any node (0x701..0x77F, 1 byte, a known state).
FrameStatus decodeHeartbeat(const CanFrame& frame, Heartbeat& out) noexcept;
/// The heartbeat a node (or the master) produces.
CanFrame heartbeatFrame(std::uint8_t node, NmtState state) noexcept;

/// A classic data frame (11-bit id, not remote, not FD): the common precondition of decoders.
constexpr bool isClassicData(const CanFrame& f) noexcept {
  return !f.extended && !f.fd && !f.remote && !f.error;
}

}  // namespace mimetic::hal::canopen
