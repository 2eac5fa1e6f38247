// NETCANOEM sensor replies missing from hal/ft/netcanoem.hpp.
#include "mimetic/plant/netcanoem_replies.hpp"

#include "mimetic/hal/canopen/bytes.hpp"

namespace mimetic::plant {

using hal::can::CanFrame;
using hal::ft::netCanOemId;
using hal::ft::Opcode;

namespace {

CanFrame reply(std::uint8_t baseId, Opcode op, std::uint8_t length) noexcept {
  CanFrame f;
  f.id = netCanOemId(baseId, op);
  f.length = length;
  return f;
}

}  // namespace

CanFrame encodeSerial(std::uint8_t baseId, const std::array<char, 8>& serial) noexcept {
  CanFrame f = reply(baseId, Opcode::ReadSerial, 8);
  for (std::size_t i = 0; i < serial.size(); ++i) f.data[i] = static_cast<std::uint8_t>(serial[i]);
  return f;
}

CanFrame encodeFirmware(std::uint8_t baseId, std::uint8_t major, std::uint8_t minor,
                        std::uint16_t build) noexcept {
  CanFrame f = reply(baseId, Opcode::ReadFirmware, 4);
  f.data[0] = major;
  f.data[1] = minor;
  hal::canopen::putBe(f.data, 2, 2, build);
  return f;
}

CanFrame encodeActiveCalibration(std::uint8_t baseId, std::uint8_t calibration) noexcept {
  CanFrame f = reply(baseId, Opcode::SetActiveCalibration, 1);
  f.data[0] = calibration;
  return f;
}

CanFrame encodeDiagnostic(std::uint8_t baseId, std::int16_t reading) noexcept {
  CanFrame f = reply(baseId, Opcode::ReadDiagnostic, 2);
  hal::canopen::putBe(f.data, 0, 2, static_cast<std::uint16_t>(reading));
  return f;
}

}  // namespace mimetic::plant
