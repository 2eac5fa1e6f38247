#pragma once
// The CAN channel the HAL talks through: an abstract interface (as lely-core's io_can_chan) with
// interchangeable backends, SocketCAN (socketcan_channel.hpp) for the robot and the HIL tests,
// and an in-process bus (inprocess_bus.hpp) for unit tests.
//
// Every I/O call has a noexcept form that reports a std::error_code (real-time safe: no
// allocation, no blocking, no exception) and a throwing form for setup and tools
// (std::system_error). Receiving is non-blocking: "nothing pending" is `false` with
// ec == std::errc::operation_would_block.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <system_error>

#include "mimetic/hal/can/can_error.hpp"
#include "mimetic/hal/can/can_frame.hpp"

namespace mimetic::hal::can {

/// A receive filter as the kernel applies it (CAN_RAW_FILTER): a frame passes when
/// (frame.id & mask) == (id & mask) and its format (11/29-bit) is the filter's; `invert` passes
/// the frames that do not match. A list of filters passes a frame that any filter passes.
/// Error frames are not filtered by these (see the channels' error-frame switch).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0x7FF;  ///< identifier bits that must match (0x7FF: one 11-bit id)
  bool extended = false;       ///< the filter applies to 29-bit frames (else to 11-bit frames)
  bool invert = false;
};

/// True when `filter` passes `frame` (the kernel's rule above). Real-time safe.
bool passes(const CanFilter& filter, const CanFrame& frame) noexcept;
/// True when any filter passes `frame`; an empty list passes every frame. Real-time safe.
bool passesAny(std::span<const CanFilter> filters, const CanFrame& frame) noexcept;

/// Checks a frame before sending: identifier range, length (classic 0..8, FD lengths), flags
/// (no remote FD, no bit-rate switch without FD, no error frames) and FD against `fdEnabled`.
/// Returns an empty code when the frame can be sent. Real-time safe.
std::error_code validateForSend(const CanFrame& frame, bool fdEnabled) noexcept;

class CanChannel {
 public:
  virtual ~CanChannel() = default;
  CanChannel(const CanChannel&) = delete;
  CanChannel& operator=(const CanChannel&) = delete;

  /// Queues one frame for transmission. Returns true when queued; false with ec set otherwise
  /// (a CanErrc for an invalid frame, operation_would_block / no_buffer_space when the transmit
  /// queue is full, or the errno of the write). Real-time safe.
  bool send(const CanFrame& frame, std::error_code& ec) noexcept { return doSend(frame, ec); }

  /// Takes the oldest pending frame, if any: true with `frame` filled (timestampNs in
  /// CLOCK_MONOTONIC ns); false with ec == operation_would_block when nothing is pending, or
  /// false with another ec on failure. Error frames come through as frames with `error` set
  /// (decodeErrorFrame). Never blocks. Real-time safe.
  bool receive(CanFrame& frame, std::error_code& ec) noexcept { return doReceive(frame, ec); }

  /// Receives up to frames.size() pending frames; returns how many. ec is empty after a full
  /// batch or when the queue ran empty (would_block is not an error here), set otherwise.
  /// Real-time safe.
  std::size_t receiveBatch(std::span<CanFrame> frames, std::error_code& ec) noexcept {
    return doReceiveBatch(frames, ec);
  }
  /// Queues frames in order; returns how many were queued (all of them, or up to the first
  /// refusal, whose reason is in ec). SocketCAN does it in one sendmmsg call per 32 frames: a
  /// cycle's RPDOs and SYNC cost one system call per bus. Real-time safe.
  std::size_t sendBatch(std::span<const CanFrame> frames, std::error_code& ec) noexcept {
    return doSendBatch(frames, ec);
  }

  /// Throwing forms (setup code, tools): std::system_error naming the channel.
  void send(const CanFrame& frame);
  /// Returns false when nothing is pending.
  bool receive(CanFrame& frame);

  /// The channel's name (interface name for SocketCAN, endpoint name in-process).
  virtual std::string_view name() const noexcept = 0;
  /// True when the channel sends and receives CAN FD frames.
  virtual bool fdEnabled() const noexcept = 0;
  /// A descriptor that poll()/epoll report readable when a frame is pending, or -1 when the
  /// backend has none (the in-process bus). For event loops outside the real-time path.
  virtual int pollHandle() const noexcept { return -1; }

 protected:
  CanChannel() = default;

 private:
  virtual bool doSend(const CanFrame& frame, std::error_code& ec) noexcept = 0;
  virtual bool doReceive(CanFrame& frame, std::error_code& ec) noexcept = 0;
  /// Defaults: one doReceive / doSend per frame.
  virtual std::size_t doReceiveBatch(std::span<CanFrame> frames, std::error_code& ec) noexcept;
  virtual std::size_t doSendBatch(std::span<const CanFrame> frames, std::error_code& ec) noexcept;
};

}  // namespace mimetic::hal::can
