#include "mimetic/hal/can/can_error.hpp"

#include <linux/can.h>
#include <linux/can/error.h>

namespace mimetic::hal::can {
namespace {

class CanCategory final : public std::error_category {
 public:
  const char* name() const noexcept override { return "mimetic.can"; }
  std::string message(int code) const override {
    switch (static_cast<CanErrc>(code)) {
      case CanErrc::invalid_id:
        return "identifier out of range (11-bit: 0..0x7FF, 29-bit: 0..0x1FFFFFFF)";
      case CanErrc::invalid_length:
        return "invalid data length (classic: 0..8, FD: 0..8, 12, 16, 20, 24, 32, 48, 64)";
      case CanErrc::fd_not_enabled:
        return "CAN FD frame on a channel opened without CAN FD";
      case CanErrc::invalid_flags:
        return "invalid frame flags (remote FD frame, bit-rate switch without FD, or error frame)";
      case CanErrc::malformed_frame:
        return "the kernel returned a CAN record of unexpected size";
      case CanErrc::no_kernel_can_support:
        return "the kernel lacks CAN support (socket(PF_CAN) failed with EAFNOSUPPORT: address "
               "family not supported); load the can and can-raw modules";
      case CanErrc::no_can_raw_support:
        return "the kernel lacks the CAN_RAW protocol (socket(PF_CAN, CAN_RAW) failed with "
               "EPROTONOSUPPORT); load the can-raw module";
      case CanErrc::interface_not_found:
        return "no such network interface";
      case CanErrc::invalid_interface_name:
        return "invalid interface name (empty or longer than 15 characters)";
      case CanErrc::not_a_can_interface:
        return "not a CAN interface";
      case CanErrc::interface_not_fd_capable:
        return "the interface is not CAN FD capable (its MTU is not 72; for a vcan: ip link set "
               "DEV mtu 72)";
      case CanErrc::too_many_filters:
        return "too many receive filters (the kernel accepts at most 512)";
      case CanErrc::not_open:
        return "the CAN channel is not open";
    }
    return "unknown CAN error " + std::to_string(code);
  }
};

const char* protocolLocationName(std::uint8_t loc) noexcept {
  switch (loc) {
    case CAN_ERR_PROT_LOC_SOF:
      return "start of frame";
    case CAN_ERR_PROT_LOC_ID28_21:
      return "ID bits 28-21";
    case CAN_ERR_PROT_LOC_ID20_18:
      return "ID bits 20-18";
    case CAN_ERR_PROT_LOC_SRTR:
      return "substitute RTR";
    case CAN_ERR_PROT_LOC_IDE:
      return "identifier extension";
    case CAN_ERR_PROT_LOC_ID17_13:
      return "ID bits 17-13";
    case CAN_ERR_PROT_LOC_ID12_05:
      return "ID bits 12-5";
    case CAN_ERR_PROT_LOC_ID04_00:
      return "ID bits 4-0";
    case CAN_ERR_PROT_LOC_RTR:
      return "RTR";
    case CAN_ERR_PROT_LOC_RES1:
      return "reserved bit 1";
    case CAN_ERR_PROT_LOC_RES0:
      return "reserved bit 0";
    case CAN_ERR_PROT_LOC_DLC:
      return "data length code";
    case CAN_ERR_PROT_LOC_DATA:
      return "data section";
    case CAN_ERR_PROT_LOC_CRC_SEQ:
      return "CRC sequence";
    case CAN_ERR_PROT_LOC_CRC_DEL:
      return "CRC delimiter";
    case CAN_ERR_PROT_LOC_ACK:
      return "ACK slot";
    case CAN_ERR_PROT_LOC_ACK_DEL:
      return "ACK delimiter";
    case CAN_ERR_PROT_LOC_EOF:
      return "end of frame";
    case CAN_ERR_PROT_LOC_INTERM:
      return "intermission";
    default:
      return "unspecified location";
  }
}

const char* transceiverName(std::uint8_t s) noexcept {
  switch (s) {
    case CAN_ERR_TRX_CANH_NO_WIRE:
      return "CANH no wire";
    case CAN_ERR_TRX_CANH_SHORT_TO_BAT:
      return "CANH short to battery";
    case CAN_ERR_TRX_CANH_SHORT_TO_VCC:
      return "CANH short to VCC";
    case CAN_ERR_TRX_CANH_SHORT_TO_GND:
      return "CANH short to ground";
    case CAN_ERR_TRX_CANL_NO_WIRE:
      return "CANL no wire";
    case CAN_ERR_TRX_CANL_SHORT_TO_BAT:
      return "CANL short to battery";
    case CAN_ERR_TRX_CANL_SHORT_TO_VCC:
      return "CANL short to VCC";
    case CAN_ERR_TRX_CANL_SHORT_TO_GND:
      return "CANL short to ground";
    case CAN_ERR_TRX_CANL_SHORT_TO_CANH:
      return "CANL short to CANH";
    default:
      return "unspecified";
  }
}

void appendList(std::string& out, const char* item, bool& first) {
  if (!first) out += ", ";
  out += item;
  first = false;
}

}  // namespace

const std::error_category& canCategory() noexcept {
  static const CanCategory category;
  return category;
}

std::error_code make_error_code(CanErrc e) noexcept {
  return {static_cast<int>(e), canCategory()};
}

const char* toString(CanBusState s) noexcept {
  switch (s) {
    case CanBusState::active:
      return "error active";
    case CanBusState::warning:
      return "error warning";
    case CanBusState::passive:
      return "error passive";
    case CanBusState::busOff:
      return "bus-off";
  }
  return "unknown";
}

CanBusState CanBusError::state() const noexcept {
  if (busOff) return CanBusState::busOff;
  if (controllerProblem && errorPassive()) return CanBusState::passive;
  if (countersValid && (txErrorCounter >= CAN_ERROR_PASSIVE_THRESHOLD ||
                        rxErrorCounter >= CAN_ERROR_PASSIVE_THRESHOLD)) {
    return CanBusState::passive;
  }
  if (controllerProblem && errorWarning()) return CanBusState::warning;
  if (countersValid && (txErrorCounter >= CAN_ERROR_WARNING_THRESHOLD ||
                        rxErrorCounter >= CAN_ERROR_WARNING_THRESHOLD)) {
    return CanBusState::warning;
  }
  return CanBusState::active;
}

bool decodeErrorFrame(const CanFrame& frame, CanBusError& out) noexcept {
  if (!frame.error) return false;
  const std::uint32_t c = frame.id;
  const auto& d = frame.data;
  CanBusError e;
  e.txTimeout = (c & CAN_ERR_TX_TIMEOUT) != 0;
  e.lostArbitration = (c & CAN_ERR_LOSTARB) != 0;
  e.controllerProblem = (c & CAN_ERR_CRTL) != 0;
  e.protocolViolation = (c & CAN_ERR_PROT) != 0;
  e.transceiverProblem = (c & CAN_ERR_TRX) != 0;
  e.ackMissing = (c & CAN_ERR_ACK) != 0;
  e.busOff = (c & CAN_ERR_BUSOFF) != 0;
  e.busError = (c & CAN_ERR_BUSERROR) != 0;
  e.restarted = (c & CAN_ERR_RESTARTED) != 0;
  e.countersValid = (c & CAN_ERR_CNT) != 0;
  if (e.lostArbitration) e.arbitrationBit = d[0];
  if (e.controllerProblem) e.controllerStatus = d[1];
  if (e.protocolViolation) {
    e.protocolType = d[2];
    e.protocolLocation = d[3];
  }
  if (e.transceiverProblem) e.transceiverStatus = d[4];
  // Drivers fill the counters in data[6..7] also without CAN_ERR_CNT; keep them when present.
  e.txErrorCounter = d[6];
  e.rxErrorCounter = d[7];
  out = e;
  return true;
}

std::string describe(const CanBusError& e) {
  std::string s;
  auto part = [&s](const std::string& p) {
    if (!s.empty()) s += "; ";
    s += p;
  };
  if (e.busOff) part("bus-off");
  if (e.restarted) part("controller restarted");
  if (e.controllerProblem) {
    std::string c = "controller: ";
    bool first = true;
    const std::uint8_t st = e.controllerStatus;
    if ((st & CAN_ERR_CRTL_RX_OVERFLOW) != 0) appendList(c, "RX buffer overflow", first);
    if ((st & CAN_ERR_CRTL_TX_OVERFLOW) != 0) appendList(c, "TX buffer overflow", first);
    if ((st & CAN_ERR_CRTL_RX_WARNING) != 0) appendList(c, "RX error warning", first);
    if ((st & CAN_ERR_CRTL_TX_WARNING) != 0) appendList(c, "TX error warning", first);
    if ((st & CAN_ERR_CRTL_RX_PASSIVE) != 0) appendList(c, "RX error passive", first);
    if ((st & CAN_ERR_CRTL_TX_PASSIVE) != 0) appendList(c, "TX error passive", first);
    if ((st & CAN_ERR_CRTL_ACTIVE) != 0) appendList(c, "back to error active", first);
    if (first) c += "unspecified problem";
    part(c);
  }
  if (e.ackMissing) part("no ACK on transmission (no other node on the bus?)");
  if (e.protocolViolation) {
    std::string p = "protocol violation: ";
    bool first = true;
    const std::uint8_t t = e.protocolType;
    if ((t & CAN_ERR_PROT_BIT) != 0) appendList(p, "bit error", first);
    if ((t & CAN_ERR_PROT_FORM) != 0) appendList(p, "form error", first);
    if ((t & CAN_ERR_PROT_STUFF) != 0) appendList(p, "bit stuffing error", first);
    if ((t & CAN_ERR_PROT_BIT0) != 0) appendList(p, "unable to send dominant bit", first);
    if ((t & CAN_ERR_PROT_BIT1) != 0) appendList(p, "unable to send recessive bit", first);
    if ((t & CAN_ERR_PROT_OVERLOAD) != 0) appendList(p, "bus overload", first);
    if ((t & CAN_ERR_PROT_ACTIVE) != 0) appendList(p, "active error announcement", first);
    if ((t & CAN_ERR_PROT_TX) != 0) appendList(p, "on transmission", first);
    if (first) p += "unspecified";
    p += std::string(" at ") + protocolLocationName(e.protocolLocation);
    part(p);
  }
  if (e.transceiverProblem)
    part(std::string("transceiver: ") + transceiverName(e.transceiverStatus));
  if (e.lostArbitration) {
    part(e.arbitrationBit == 0 ? std::string("lost arbitration")
                               : "lost arbitration at bit " + std::to_string(e.arbitrationBit));
  }
  if (e.txTimeout) part("TX timeout");
  if (e.busError) part("bus error");
  if (e.countersValid) {
    part("TEC " + std::to_string(e.txErrorCounter) + " REC " + std::to_string(e.rxErrorCounter));
  }
  if (s.empty()) s = "error frame without error class";
  return s;
}

}  // namespace mimetic::hal::can
