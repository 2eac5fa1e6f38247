// CiA 301 pre-defined connection set, NMT, SYNC, heartbeat.
#include "mimetic/hal/canopen/cob_id.hpp"

#include "mimetic/hal/canopen/bytes.hpp"

namespace mimetic::hal::canopen {

const char* toString(FrameStatus status) noexcept {
  switch (status) {
    case FrameStatus::Ok:
      return "ok";
    case FrameStatus::WrongId:
      return "wrong id";
    case FrameStatus::WrongFormat:
      return "wrong frame format";
    case FrameStatus::WrongLength:
      return "wrong length";
    case FrameStatus::BadContent:
      return "bad content";
  }
  return "?";
}

CobId classifyCobId(std::uint32_t id) noexcept {
  if (id > 0x7FF) return {};
  if (id == kNmtId) return {CobKind::Nmt, 0, 0};
  if (id == kSyncId) return {CobKind::Sync, 0, 0};
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  if (node == 0) return {};
  const std::uint32_t function = id & 0x780;
  switch (function) {
    case 0x080:
      return {CobKind::Emcy, node, 0};
    case 0x180:
      return {CobKind::Tpdo, node, 1};
    case 0x280:
      return {CobKind::Tpdo, node, 2};
    case 0x380:
      return {CobKind::Tpdo, node, 3};
    case 0x480:
      return {CobKind::Tpdo, node, 4};
    case 0x200:
      return {CobKind::Rpdo, node, 1};
    case 0x300:
      return {CobKind::Rpdo, node, 2};
    case 0x400:
      return {CobKind::Rpdo, node, 3};
    case 0x500:
      return {CobKind::Rpdo, node, 4};
    case 0x580:
      return {CobKind::SdoTx, node, 0};
    case 0x600:
      return {CobKind::SdoRx, node, 0};
    case 0x700:
      return {CobKind::Heartbeat, node, 0};
    default:
      return {};
  }
}

const char* toString(CobKind kind) noexcept {
  switch (kind) {
    case CobKind::Nmt:
      return "NMT";
    case CobKind::Sync:
      return "SYNC";
    case CobKind::Emcy:
      return "EMCY";
    case CobKind::Tpdo:
      return "TPDO";
    case CobKind::Rpdo:
      return "RPDO";
    case CobKind::SdoTx:
      return "SDO tx";
    case CobKind::SdoRx:
      return "SDO rx";
    case CobKind::Heartbeat:
      return "heartbeat";
    case CobKind::Unknown:
      return "unknown";
  }
  return "?";
}

CanFrame nmtFrame(NmtCommand command, std::uint8_t node) noexcept {
  CanFrame f;
  f.id = kNmtId;
  f.length = 2;
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

CanFrame syncFrame() noexcept {
  CanFrame f;
  f.id = kSyncId;
  f.length = 0;
  return f;
}

const char* toString(NmtState state) noexcept {
  switch (state) {
    case NmtState::BootUp:
      return "boot-up";
    case NmtState::Stopped:
      return "stopped";
    case NmtState::Operational:
      return "operational";
    case NmtState::PreOperational:
      return "pre-operational";
  }
  return "?";
}

FrameStatus decodeHeartbeat(const CanFrame& frame, Heartbeat& out) noexcept {
  const CobId cob = classifyCobId(frame.extended ? 0xFFFFFFFFu : frame.id);
  if (cob.kind != CobKind::Heartbeat) return FrameStatus::WrongId;
  if (!isClassicData(frame)) return FrameStatus::WrongFormat;
  if (frame.length != 1) return FrameStatus::WrongLength;
  const std::uint8_t s = frame.data[0];
  if (s != 0x00 && s != 0x04 && s != 0x05 && s != 0x7F) return FrameStatus::BadContent;
  out.node = cob.node;
  out.state = static_cast<NmtState>(s);
  return FrameStatus::Ok;
}

CanFrame heartbeatFrame(std::uint8_t node, NmtState state) noexcept {
  CanFrame f;
  f.id = heartbeatId(node);
  f.length = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

}  // namespace mimetic::hal::canopen
