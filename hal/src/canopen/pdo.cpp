// RPDO1 / TPDO1 / TPDO2 codecs.
#include "mimetic/hal/canopen/pdo.hpp"

#include "mimetic/hal/canopen/bytes.hpp"

namespace mimetic::hal::canopen {

namespace {

CanFrame pdoFrame(std::uint32_t id, std::uint8_t length) noexcept {
  CanFrame f;
  f.id = id;
  f.length = length;
  return f;
}

FrameStatus check(const CanFrame& frame, std::uint32_t id, std::uint8_t length) noexcept {
  if (frame.extended || frame.id != id) return FrameStatus::WrongId;
  if (!isClassicData(frame)) return FrameStatus::WrongFormat;
  if (frame.length != length) return FrameStatus::WrongLength;
  return FrameStatus::Ok;
}

std::int32_t asI32(std::uint32_t v) noexcept {
  return static_cast<std::int32_t>(v);
}
std::int16_t asI16(std::uint32_t v) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(v));
}

}  // namespace

CanFrame encodeRpdo1(std::uint8_t node, const Rpdo1& pdo) noexcept {
  CanFrame f = pdoFrame(rpdoId(1, node), kRpdo1Bytes);
  putLe(f.data, 0, 2, pdo.controlword);
  putLe(f.data, 2, 4, static_cast<std::uint32_t>(pdo.targetPosition));
  return f;
}

CanFrame encodeTpdo1(std::uint8_t node, const Tpdo1& pdo) noexcept {
  CanFrame f = pdoFrame(tpdoId(1, node), kTpdo1Bytes);
  putLe(f.data, 0, 2, pdo.statusword);
  putLe(f.data, 2, 4, static_cast<std::uint32_t>(pdo.positionActual));
  return f;
}

CanFrame encodeTpdo2(std::uint8_t node, const Tpdo2& pdo) noexcept {
  CanFrame f = pdoFrame(tpdoId(2, node), kTpdo2Bytes);
  putLe(f.data, 0, 4, static_cast<std::uint32_t>(pdo.velocityActual));
  putLe(f.data, 4, 2, static_cast<std::uint16_t>(pdo.torqueActual));
  return f;
}

FrameStatus decodeRpdo1(const CanFrame& frame, std::uint8_t node, Rpdo1& out) noexcept {
  const FrameStatus s = check(frame, rpdoId(1, node), kRpdo1Bytes);
  if (s != FrameStatus::Ok) return s;
  out.controlword = static_cast<std::uint16_t>(getLe(frame.data, 0, 2));
  out.targetPosition = asI32(getLe(frame.data, 2, 4));
  return s;
}

FrameStatus decodeTpdo1(const CanFrame& frame, std::uint8_t node, Tpdo1& out) noexcept {
  const FrameStatus s = check(frame, tpdoId(1, node), kTpdo1Bytes);
  if (s != FrameStatus::Ok) return s;
  out.statusword = static_cast<std::uint16_t>(getLe(frame.data, 0, 2));
  out.positionActual = asI32(getLe(frame.data, 2, 4));
  return s;
}

FrameStatus decodeTpdo2(const CanFrame& frame, std::uint8_t node, Tpdo2& out) noexcept {
  const FrameStatus s = check(frame, tpdoId(2, node), kTpdo2Bytes);
  if (s != FrameStatus::Ok) return s;
  out.velocityActual = asI32(getLe(frame.data, 0, 4));
  out.torqueActual = asI16(getLe(frame.data, 4, 2));
  return s;
}

}  // namespace mimetic::hal::canopen
