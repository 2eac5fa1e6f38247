// Expedited SDO client (CiA 301 7.2.4.3).
#include "mimetic/hal/canopen/sdo.hpp"

#include <cstdio>

#include "mimetic/hal/canopen/bytes.hpp"

namespace mimetic::hal::canopen {

namespace {

constexpr std::uint8_t kCcsDownload = 0x20;  // ccs 1 (initiate download)
constexpr std::uint8_t kCcsUpload = 0x40;    // ccs 2 (initiate upload)
constexpr std::uint8_t kScsDownload = 0x60;  // scs 3
constexpr std::uint8_t kScsUpload = 0x40;    // scs 2
constexpr std::uint8_t kAbort = 0x80;
constexpr std::uint8_t kExpedited = 0x02;
constexpr std::uint8_t kSizeIndicated = 0x01;

CanFrame sdoFrame(std::uint32_t id, std::uint8_t command, std::uint16_t index,
                  std::uint8_t subIndex) noexcept {
  CanFrame f;
  f.id = id;
  f.length = 8;
  f.data[0] = command;
  putLe(f.data, 1, 2, index);
  f.data[3] = subIndex;
  return f;
}

// Expedited command byte: n = 4 - size unused bytes in bits 3..2, e = 1, s = 1.
std::uint8_t expeditedCommand(std::uint8_t base, std::uint8_t size) noexcept {
  const auto n = static_cast<std::uint8_t>((4u - size) & 3u);
  return static_cast<std::uint8_t>(base | (n << 2) | kExpedited | kSizeIndicated);
}

}  // namespace

const char* sdoAbortName(std::uint32_t code) noexcept {
  switch (static_cast<SdoAbort>(code)) {
    case SdoAbort::ToggleBit:
      return "toggle bit not alternated";
    case SdoAbort::Timeout:
      return "SDO protocol timed out";
    case SdoAbort::UnknownCommand:
      return "client/server command specifier not valid or unknown";
    case SdoAbort::InvalidBlockSize:
      return "invalid block size";
    case SdoAbort::InvalidSequence:
      return "invalid sequence number";
    case SdoAbort::CrcError:
      return "CRC error";
    case SdoAbort::OutOfMemory:
      return "out of memory";
    case SdoAbort::UnsupportedAccess:
      return "unsupported access to an object";
    case SdoAbort::WriteOnly:
      return "attempt to read a write only object";
    case SdoAbort::ReadOnly:
      return "attempt to write a read only object";
    case SdoAbort::NoObject:
      return "object does not exist in the object dictionary";
    case SdoAbort::CannotMap:
      return "object cannot be mapped to the PDO";
    case SdoAbort::PdoLengthExceeded:
      return "number and length of the objects to be mapped would exceed PDO length";
    case SdoAbort::ParameterIncompatible:
      return "general parameter incompatibility reason";
    case SdoAbort::DeviceIncompatible:
      return "general internal incompatibility in the device";
    case SdoAbort::HardwareError:
      return "access failed due to a hardware error";
    case SdoAbort::LengthMismatch:
      return "data type does not match, length of service parameter does not match";
    case SdoAbort::LengthTooHigh:
      return "data type does not match, length of service parameter too high";
    case SdoAbort::LengthTooLow:
      return "data type does not match, length of service parameter too low";
    case SdoAbort::NoSubIndex:
      return "sub-index does not exist";
    case SdoAbort::ValueRange:
      return "invalid value for parameter (download only)";
    case SdoAbort::ValueTooHigh:
      return "value of parameter written too high";
    case SdoAbort::ValueTooLow:
      return "value of parameter written too low";
    case SdoAbort::MaxBelowMin:
      return "maximum value is less than minimum value";
    case SdoAbort::ResourceUnavailable:
      return "resource not available: SDO connection";
    case SdoAbort::General:
      return "general error";
    case SdoAbort::CannotStore:
      return "data cannot be transferred or stored to the application";
    case SdoAbort::CannotStoreLocalControl:
      return "data cannot be transferred or stored to the application because of local control";
    case SdoAbort::CannotStoreDeviceState:
      return "data cannot be transferred or stored to the application because of the present "
             "device state";
    case SdoAbort::NoDictionary:
      return "object dictionary dynamic generation fails or no object dictionary is present";
    case SdoAbort::NoData:
      return "no data available";
  }
  return "unknown abort code";
}

CanFrame sdoDownloadRequest(std::uint8_t node, std::uint16_t index, std::uint8_t subIndex,
                            std::uint32_t value, std::uint8_t size) noexcept {
  const std::uint8_t bytes = size == 1 || size == 2 ? size : 4;
  CanFrame f = sdoFrame(sdoRxId(node), expeditedCommand(kCcsDownload, bytes), index, subIndex);
  putLe(f.data, 4, bytes, value);
  return f;
}

CanFrame sdoUploadRequest(std::uint8_t node, std::uint16_t index, std::uint8_t subIndex) noexcept {
  return sdoFrame(sdoRxId(node), kCcsUpload, index, subIndex);
}

CanFrame sdoAbortFrame(std::uint32_t cobId, std::uint16_t index, std::uint8_t subIndex,
                       std::uint32_t code) noexcept {
  CanFrame f = sdoFrame(cobId, kAbort, index, subIndex);
  putLe(f.data, 4, 4, code);
  return f;
}

CanFrame sdoDownloadResponse(std::uint8_t node, std::uint16_t index,
                             std::uint8_t subIndex) noexcept {
  return sdoFrame(sdoTxId(node), kScsDownload, index, subIndex);
}

CanFrame sdoUploadResponse(std::uint8_t node, std::uint16_t index, std::uint8_t subIndex,
                           std::uint32_t value, std::uint8_t size) noexcept {
  const std::uint8_t bytes = size >= 1 && size <= 4 ? size : 4;
  CanFrame f = sdoFrame(sdoTxId(node), expeditedCommand(kScsUpload, bytes), index, subIndex);
  putLe(f.data, 4, bytes, value);
  return f;
}

FrameStatus decodeSdoResponse(const CanFrame& frame, std::uint8_t node, SdoResponse& out) noexcept {
  if (frame.extended || frame.id != sdoTxId(node)) return FrameStatus::WrongId;
  if (!isClassicData(frame)) return FrameStatus::WrongFormat;
  if (frame.length != 8) return FrameStatus::WrongLength;
  const std::uint8_t cmd = frame.data[0];
  SdoResponse r;
  r.index = static_cast<std::uint16_t>(getLe(frame.data, 1, 2));
  r.subIndex = frame.data[3];
  if (cmd == kAbort) {
    r.kind = SdoResponseKind::Abort;
    r.abortCode = getLe(frame.data, 4, 4);
  } else if (cmd == kScsDownload) {
    r.kind = SdoResponseKind::DownloadAck;
  } else if ((cmd & 0xE0) == kScsUpload) {
    if ((cmd & kExpedited) == 0) return FrameStatus::BadContent;  // segmented: unsupported
    r.kind = SdoResponseKind::UploadData;
    r.size = (cmd & kSizeIndicated) != 0 ? static_cast<std::uint8_t>(4 - ((cmd >> 2) & 3)) : 0;
    r.value = getLe(frame.data, 4, r.size == 0 ? 4 : r.size);
  } else {
    return FrameStatus::BadContent;
  }
  out = r;
  return FrameStatus::Ok;
}

CanFrame SdoTransaction::start(const SdoRequest& request, std::uint64_t nowNs,
                               std::uint64_t timeoutNs) noexcept {
  request_ = request;
  state_ = State::Waiting;
  startNs_ = nowNs;
  timeoutNs_ = timeoutNs;
  value_ = 0;
  abortCode_ = 0;
  protocolProblem_ = "";
  if (request.access == SdoRequest::Access::Write) {
    return sdoDownloadRequest(request.node, request.index, request.subIndex, request.value,
                              request.size);
  }
  return sdoUploadRequest(request.node, request.index, request.subIndex);
}

SdoTransaction::State SdoTransaction::onFrame(const CanFrame& frame) noexcept {
  if (state_ != State::Waiting) return state_;
  SdoResponse r;
  const FrameStatus status = decodeSdoResponse(frame, request_.node, r);
  if (status == FrameStatus::WrongId) return state_;
  if (status != FrameStatus::Ok) {
    protocolProblem_ = status == FrameStatus::BadContent
                           ? "unsupported response (segmented transfer or unknown command)"
                           : "malformed response frame";
    state_ = State::ProtocolError;
    return state_;
  }
  if (r.index != request_.index || r.subIndex != request_.subIndex) {
    protocolProblem_ = "response names another object";
    state_ = State::ProtocolError;
    return state_;
  }
  const bool write = request_.access == SdoRequest::Access::Write;
  switch (r.kind) {
    case SdoResponseKind::Abort:
      abortCode_ = r.abortCode;
      state_ = State::Aborted;
      break;
    case SdoResponseKind::DownloadAck:
      if (write) {
        state_ = State::Done;
      } else {
        protocolProblem_ = "download acknowledge to an upload request";
        state_ = State::ProtocolError;
      }
      break;
    case SdoResponseKind::UploadData:
      if (write) {
        protocolProblem_ = "upload data in response to a download request";
        state_ = State::ProtocolError;
      } else if (request_.size != 0 && r.size != 0 && r.size != request_.size) {
        protocolProblem_ = "upload size differs from the expected size";
        state_ = State::ProtocolError;
      } else {
        value_ = r.value;
        state_ = State::Done;
      }
      break;
  }
  return state_;
}

SdoTransaction::State SdoTransaction::poll(std::uint64_t nowNs) noexcept {
  if (state_ == State::Waiting && nowNs >= startNs_ && nowNs - startNs_ > timeoutNs_) {
    state_ = State::TimedOut;
  }
  return state_;
}

CanFrame SdoTransaction::abortFrame() const noexcept {
  return sdoAbortFrame(sdoRxId(request_.node), request_.index, request_.subIndex,
                       static_cast<std::uint32_t>(SdoAbort::Timeout));
}

std::string SdoTransaction::describe() const {
  char object[96];
  std::snprintf(object, sizeof object, "node %u: SDO %s 0x%04X:%02X", request_.node,
                request_.access == SdoRequest::Access::Write ? "write" : "read", request_.index,
                request_.subIndex);
  std::string text = object;
  char detail[160];
  switch (state_) {
    case State::Idle:
      return text + " not started";
    case State::Waiting:
      return text + " waiting for the response";
    case State::Done:
      return text + " done";
    case State::Aborted:
      std::snprintf(detail, sizeof detail, " aborted: 0x%08X %s", abortCode_,
                    sdoAbortName(abortCode_));
      return text + detail;
    case State::TimedOut:
      std::snprintf(detail, sizeof detail, " timed out after %.1f ms without a response",
                    static_cast<double>(timeoutNs_) * 1e-6);
      return text + detail;
    case State::ProtocolError:
      return text + " protocol error: " + protocolProblem_;
  }
  return text;
}

const char* toString(SdoTransaction::State state) noexcept {
  switch (state) {
    case SdoTransaction::State::Idle:
      return "idle";
    case SdoTransaction::State::Waiting:
      return "waiting";
    case SdoTransaction::State::Done:
      return "done";
    case SdoTransaction::State::Aborted:
      return "aborted";
    case SdoTransaction::State::TimedOut:
      return "timed out";
    case SdoTransaction::State::ProtocolError:
      return "protocol error";
  }
  return "?";
}

}  // namespace mimetic::hal::canopen
