#pragma once
// Expedited SDO client (CiA 301 7.2.4): download (write 1, 2 or 4 bytes) and upload (read up
// to 4 bytes) of one object-dictionary entry, abort codes, and a transaction state machine
// with a timeout. Segmented and block transfers are not supported: a segmented upload
// response is reported as a protocol error. The frame codecs and SdoTransaction are real-time
// safe (noexcept, no allocation); describe() allocates (configure time only).
//
//   request  0x600 + node: [cmd][index lo][index hi][sub][data 0..3, little-endian]
//   response 0x580 + node: same layout; cmd 0x60 download ack, 0x4n upload data, 0x80 abort

#include <cstdint>
#include <string>

#include "mimetic/hal/canopen/cob_id.hpp"

namespace mimetic::hal::canopen {

/// Standard SDO abort codes (CiA 301 table 22).
enum class SdoAbort : std::uint32_t {
  ToggleBit = 0x05030000,
  Timeout = 0x05040000,
  UnknownCommand = 0x05040001,
  InvalidBlockSize = 0x05040002,
  InvalidSequence = 0x05040003,
  CrcError = 0x05040004,
  OutOfMemory = 0x05040005,
  UnsupportedAccess = 0x06010000,
  WriteOnly = 0x06010001,
  ReadOnly = 0x06010002,
  NoObject = 0x06020000,
  CannotMap = 0x06040041,
  PdoLengthExceeded = 0x06040042,
  ParameterIncompatible = 0x06040043,
  DeviceIncompatible = 0x06040047,
  HardwareError = 0x06060000,
  LengthMismatch = 0x06070010,
  LengthTooHigh = 0x06070012,
  LengthTooLow = 0x06070013,
  NoSubIndex = 0x06090011,
  ValueRange = 0x06090030,
  ValueTooHigh = 0x06090031,
  ValueTooLow = 0x06090032,
  MaxBelowMin = 0x06090036,
  ResourceUnavailable = 0x060A0023,
  General = 0x08000000,
  CannotStore = 0x08000020,
  CannotStoreLocalControl = 0x08000021,
  CannotStoreDeviceState = 0x08000022,
  NoDictionary = 0x08000023,
  NoData = 0x08000024,
};
/// The standard description of an abort code, e.g. "object does not exist in the object
/// dictionary"; "unknown abort code" for codes outside the table. Static strings.
const char* sdoAbortName(std::uint32_t code) noexcept;

/// Requests (client -> server, COB-ID 0x600 + node). `size` is 1, 2 or 4 for downloads.
CanFrame sdoDownloadRequest(std::uint8_t node, std::uint16_t index, std::uint8_t subIndex,
                            std::uint32_t value, std::uint8_t size) noexcept;
CanFrame sdoUploadRequest(std::uint8_t node, std::uint16_t index, std::uint8_t subIndex) noexcept;
/// An abort transfer sent by the client (e.g. after a timeout) or the server (emulator).
CanFrame sdoAbortFrame(std::uint32_t cobId, std::uint16_t index, std::uint8_t subIndex,
                       std::uint32_t code) noexcept;
/// Server responses (for the emulator and tests; COB-ID 0x580 + node).
CanFrame sdoDownloadResponse(std::uint8_t node, std::uint16_t index,
                             std::uint8_t subIndex) noexcept;
CanFrame sdoUploadResponse(std::uint8_t node, std::uint16_t index, std::uint8_t subIndex,
                           std::uint32_t value, std::uint8_t size) noexcept;

enum class SdoResponseKind : std::uint8_t { DownloadAck, UploadData, Abort };
struct SdoResponse {
  SdoResponseKind kind = SdoResponseKind::Abort;
  std::uint16_t index = 0;
  std::uint8_t subIndex = 0;
  std::uint32_t value = 0;      ///< UploadData: the value, little-endian, zero-extended
  std::uint8_t size = 0;        ///< UploadData: 1..4 bytes, or 0 when the server left it open
  std::uint32_t abortCode = 0;  ///< Abort
};
/// Decodes a response of `node`'s SDO server (COB-ID 0x580 + node, 8 bytes). BadContent: an
/// unknown command specifier or a segmented (non-expedited) upload.
FrameStatus decodeSdoResponse(const CanFrame& frame, std::uint8_t node, SdoResponse& out) noexcept;

/// One expedited access.
struct SdoRequest {
  enum class Access : std::uint8_t { Write, Read };
  Access access = Access::Write;
  std::uint8_t node = 0;
  std::uint16_t index = 0;
  std::uint8_t subIndex = 0;
  std::uint8_t size = 0;    ///< bytes: Write 1, 2 or 4; Read: expected size, 0 = any
  std::uint32_t value = 0;  ///< Write: the value
};

/// One SDO transfer: start() gives the request to send, onFrame() consumes responses, poll()
/// applies the timeout. Times are CLOCK_MONOTONIC nanoseconds passed in by the caller.
class SdoTransaction {
 public:
  enum class State : std::uint8_t {
    Idle,
    Waiting,
    Done,           ///< acknowledged (write) or value received (read): see value()
    Aborted,        ///< the server aborted: see abortCode()
    TimedOut,       ///< no response within the timeout: send abortFrame() to the server
    ProtocolError,  ///< a response for another object, of the wrong kind or size
  };

  /// Begins `request`; returns the frame to send.
  CanFrame start(const SdoRequest& request, std::uint64_t nowNs, std::uint64_t timeoutNs) noexcept;
  /// Feeds a received frame; frames that are not this node's SDO responses are ignored.
  State onFrame(const CanFrame& frame) noexcept;
  /// Checks the deadline; Waiting becomes TimedOut once nowNs - start > timeout.
  State poll(std::uint64_t nowNs) noexcept;

  State state() const noexcept { return state_; }
  bool finished() const noexcept { return state_ != State::Idle && state_ != State::Waiting; }
  const SdoRequest& request() const noexcept { return request_; }
  std::uint32_t value() const noexcept { return value_; }
  std::uint32_t abortCode() const noexcept { return abortCode_; }
  /// The client's abort (code 0x05040000 timeout) to send after TimedOut.
  CanFrame abortFrame() const noexcept;

  /// E.g. "node 3: SDO write 0x6060:00 aborted: 0x06090030 invalid value for parameter".
  /// Allocates: not for the cyclic path.
  std::string describe() const;

 private:
  SdoRequest request_{};
  State state_ = State::Idle;
  std::uint64_t startNs_ = 0;
  std::uint64_t timeoutNs_ = 0;
  std::uint32_t value_ = 0;
  std::uint32_t abortCode_ = 0;
  const char* protocolProblem_ = "";
};
const char* toString(SdoTransaction::State state) noexcept;

}  // namespace mimetic::hal::canopen
