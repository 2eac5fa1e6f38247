#pragma once
// A non-blocking IPv4 UDP socket (RAII). Setup calls throw std::system_error naming what
// failed; the cyclic calls are noexcept and report std::error_code (STYLE.md practice 6).

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <system_error>

namespace mimetic::hal {

/// "127.0.0.1:5005" -> address and port; throws std::invalid_argument naming the text.
sockaddr_in parseEndpoint(const std::string& hostPort);
/// "127.0.0.1" -> address (port 0); throws std::invalid_argument.
in_addr parseIpv4(const std::string& host);

class UdpSocket {
 public:
  /// Binds to address:port (port 0 picks a free one). Throws std::system_error.
  UdpSocket(const std::string& bindAddress, std::uint16_t port);
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  std::uint16_t port() const noexcept;
  /// The descriptor, for poll() by a thread that waits for datagrams (-1 when closed).
  int nativeHandle() const noexcept { return fd_; }

  /// Receives one datagram if any is waiting. Returns its full length (which may exceed
  /// buffer.size(): the datagram was truncated) or 0 with ec = would_block when none waits.
  std::size_t receive(std::span<std::byte> buffer, sockaddr_in& from, std::error_code& ec) noexcept;

  /// Sends one datagram.
  void sendTo(std::span<const std::byte> data, const sockaddr_in& to, std::error_code& ec) noexcept;

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace mimetic::hal
