// EMCY decoding (CiA 301 7.2.7.3.1, table 21).
#include "mimetic/hal/canopen/emcy.hpp"

#include "mimetic/hal/canopen/bytes.hpp"

namespace mimetic::hal::canopen {

FrameStatus decodeEmcy(const CanFrame& frame, Emergency& out) noexcept {
  const CobId cob = classifyCobId(frame.extended ? 0xFFFFFFFFu : frame.id);
  if (cob.kind != CobKind::Emcy) return FrameStatus::WrongId;
  if (!isClassicData(frame)) return FrameStatus::WrongFormat;
  if (frame.length != 8) return FrameStatus::WrongLength;
  out.node = cob.node;
  out.errorCode = static_cast<std::uint16_t>(getLe(frame.data, 0, 2));
  out.errorRegister = frame.data[2];
  for (std::size_t i = 0; i < out.manufacturer.size(); ++i) out.manufacturer[i] = frame.data[3 + i];
  return FrameStatus::Ok;
}

CanFrame encodeEmcy(const Emergency& emcy) noexcept {
  CanFrame f;
  f.id = emcyId(emcy.node);
  f.length = 8;
  putLe(f.data, 0, 2, emcy.errorCode);
  f.data[2] = emcy.errorRegister;
  for (std::size_t i = 0; i < emcy.manufacturer.size(); ++i) f.data[3 + i] = emcy.manufacturer[i];
  return f;
}

EmcyClass emcyClass(std::uint16_t code) noexcept {
  if ((code & 0xFF00) == 0x0000) return EmcyClass::NoError;
  if ((code & 0xFF00) == 0x1000) return EmcyClass::Generic;
  if ((code & 0xFF00) == 0xFF00) return EmcyClass::DeviceSpecific;
  switch (code >> 12) {
    case 0x2:
      return EmcyClass::Current;
    case 0x3:
      return EmcyClass::Voltage;
    case 0x4:
      return EmcyClass::Temperature;
    case 0x5:
      return EmcyClass::Hardware;
    case 0x6:
      return EmcyClass::Software;
    case 0x7:
      return EmcyClass::Additional;
    case 0x8:
      return EmcyClass::Monitoring;
    case 0x9:
      return EmcyClass::External;
    default:
      return EmcyClass::Unknown;
  }
}

const char* toString(EmcyClass c) noexcept {
  switch (c) {
    case EmcyClass::NoError:
      return "error reset or no error";
    case EmcyClass::Generic:
      return "generic error";
    case EmcyClass::Current:
      return "current";
    case EmcyClass::Voltage:
      return "voltage";
    case EmcyClass::Temperature:
      return "temperature";
    case EmcyClass::Hardware:
      return "device hardware";
    case EmcyClass::Software:
      return "device software";
    case EmcyClass::Additional:
      return "additional modules";
    case EmcyClass::Monitoring:
      return "monitoring";
    case EmcyClass::External:
      return "external error";
    case EmcyClass::DeviceSpecific:
      return "device specific";
    case EmcyClass::Unknown:
      return "unknown error class";
  }
  return "?";
}

const char* emcyDescription(std::uint16_t code) noexcept {
  switch (code) {
    case 0x8100:
      return "communication";
    case 0x8110:
      return "CAN overrun (objects lost)";
    case 0x8120:
      return "CAN in error passive mode";
    case 0x8130:
      return "life guard error or heartbeat error";
    case 0x8140:
      return "recovered from bus off";
    case 0x8150:
      return "CAN-ID collision";
    case 0x8200:
      return "protocol error";
    case 0x8210:
      return "PDO not processed due to length error";
    case 0x8220:
      return "PDO length exceeded";
    case 0x8230:
      return "DAM MPDO not processed, destination object not available";
    case 0x8240:
      return "unexpected SYNC data length";
    case 0x8250:
      return "RPDO timeout";
    default:
      return toString(emcyClass(code));
  }
}

}  // namespace mimetic::hal::canopen
