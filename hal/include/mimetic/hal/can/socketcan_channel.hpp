#pragma once
// The SocketCAN backend: one PF_CAN / SOCK_RAW / CAN_RAW socket bound to one interface,
// non-blocking, with kernel receive filters, error frames, optional CAN FD and kernel receive
// timestamps. Opening throws (setup); send/receive are noexcept and allocation-free.

#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "mimetic/hal/can/can_channel.hpp"

struct canfd_frame;  // <linux/can.h>
struct mmsghdr;      // <sys/socket.h>

namespace mimetic::hal::can {

struct SocketCanConfig {
  std::string interface;           ///< e.g. "can0", "vcan0"
  std::vector<CanFilter> filters;  ///< kernel receive filters; empty: receive every frame
  bool fd = false;                 ///< CAN FD (CAN_RAW_FD_FRAMES); the interface MTU must be 72
  bool errorFrames = true;         ///< receive controller error frames (CAN_RAW_ERR_FILTER)
  std::uint32_t errorClassMask = 0x1FFFFFFF;  ///< which error classes (CAN_ERR_* bits) to get
  /// Receive the frames this socket sent (CAN_RAW_RECV_OWN_MSGS). Off for the master.
  bool receiveOwnMessages = false;
  /// Frames sent here are seen by other sockets on this host, e.g. candump or an emulator on
  /// the same interface (CAN_RAW_LOOPBACK; the kernel's default).
  bool localLoopback = true;
  /// Kernel receive timestamps (SO_TIMESTAMPNS, CLOCK_REALTIME), converted to CLOCK_MONOTONIC
  /// with the offset between the clocks, measured at open and re-measured every second (a
  /// wall-clock step shows in the stamps for at most that second). Otherwise frames are stamped
  /// (CLOCK_MONOTONIC) when read.
  bool kernelTimestamps = true;
  int receiveBufferBytes = 0;  ///< SO_RCVBUF; 0 keeps the kernel default
};

class SocketCanChannel final : public CanChannel {
 public:
  /// A closed channel; open() it before use (I/O on it reports CanErrc::not_open).
  SocketCanChannel() = default;
  /// Opens at once; throws std::system_error (see open).
  explicit SocketCanChannel(const SocketCanConfig& config);
  ~SocketCanChannel() override;

  /// Opens the socket and binds it to config.interface. Throws std::system_error whose message
  /// names the interface and the failing step, e.g. "CAN interface 'can7': no such network
  /// interface", "CAN interface 'vcan0': socket(PF_CAN, SOCK_RAW, CAN_RAW): the kernel lacks CAN
  /// support (...)". Not real-time safe.
  void open(const SocketCanConfig& config);
  /// As open(), reporting the error in ec (the channel stays closed). Not real-time safe.
  void open(const SocketCanConfig& config, std::error_code& ec);
  void close() noexcept;
  bool isOpen() const noexcept { return fd_ >= 0; }

  std::string_view name() const noexcept override { return name_; }
  bool fdEnabled() const noexcept override { return fd_enabled_; }
  /// Kernel interface index of the bound interface (0 when closed).
  int interfaceIndex() const noexcept { return ifindex_; }
  /// Frames the kernel dropped because this socket's receive buffer was full (SO_RXQ_OVFL),
  /// as of the last frame received (the kernel stamps the count on each frame as it queues it,
  /// so drops after the last queued frame show with the next one). Real-time safe.
  std::uint32_t kernelDrops() const noexcept { return drops_; }
  /// The socket descriptor, for poll()/epoll by the caller (-1 when closed).
  int nativeHandle() const noexcept { return fd_; }
  int pollHandle() const noexcept override { return fd_; }

 private:
  bool doSend(const CanFrame& frame, std::error_code& ec) noexcept override;
  bool doReceive(CanFrame& frame, std::error_code& ec) noexcept override;
  /// recvmmsg / sendmmsg: up to 32 frames per system call.
  std::size_t doReceiveBatch(std::span<CanFrame> frames, std::error_code& ec) noexcept override;
  std::size_t doSendBatch(std::span<const CanFrame> frames, std::error_code& ec) noexcept override;
  std::error_code openSocket(const SocketCanConfig& config, const char*& step);
  void refreshClockOffset(std::uint64_t monoNowNs) noexcept;
  /// One received kernel frame into `frame` (false: a truncated or odd-sized message).
  bool fromKernel(const canfd_frame& k, const mmsghdr& m, std::uint64_t monoNow,
                  CanFrame& frame) noexcept;

  int fd_ = -1;
  int ifindex_ = 0;
  bool fd_enabled_ = false;
  std::uint32_t drops_ = 0;
  std::int64_t realMinusMonoNs_ = 0;    ///< CLOCK_REALTIME - CLOCK_MONOTONIC, measured
  std::uint64_t offsetMeasuredNs_ = 0;  ///< CLOCK_MONOTONIC time of that measurement
  std::string name_;
};

/// The context an open() failure is reported with: "CAN interface 'NAME'" and, unless the error
/// is about the interface itself, the failing step ("CAN interface 'vcan0': socket(PF_CAN,
/// SOCK_RAW, CAN_RAW)"); the thrown std::system_error appends ": " and ec.message(). Not
/// real-time safe.
std::string openErrorContext(std::string_view interface, const char* step, std::error_code ec);

}  // namespace mimetic::hal::can
