#pragma once
// The firmware's motion-capture input: drains a non-blocking UDP socket, accepts datagrams
// only from configured source addresses, validates them (mocap_stream.hpp), drops stale and
// out-of-order frames, counts gaps, and keeps the newest valid frame. poll() is real-time
// safe: noexcept, no allocation, no blocking (everything is sized in the constructor).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mimetic/hal/mocap_stream.hpp"
#include "mimetic/hal/udp_socket.hpp"

namespace mimetic::hal {

struct MocapReceiverConfig {
  std::string bindAddress = "0.0.0.0";
  std::uint16_t port = 0;                   ///< 0: any free port (tests)
  std::vector<std::string> allowedSources;  ///< IPv4 addresses; empty: any source
  DecodeLimits limits;
};

struct MocapReceiverStats {
  std::uint64_t datagrams = 0;  ///< everything read from the socket
  std::uint64_t accepted = 0;
  std::uint64_t unauthorized = 0;  ///< from an address not in allowedSources
  std::uint64_t oversize = 0;      ///< longer than the largest valid datagram
  std::uint64_t stale = 0;         ///< sequence not newer than the last accepted (duplicate, late)
  std::uint64_t gaps = 0;          ///< frames missing between accepted sequence numbers
  std::uint64_t socketErrors = 0;
  std::array<std::uint64_t, kDecodeStatusCount> malformed{};  ///< per DecodeStatus
  std::uint64_t malformedTotal() const noexcept;
};

class MocapReceiver {
 public:
  static constexpr int kMaxAllowedSources = 8;

  /// Opens and binds the socket; throws std::system_error or std::invalid_argument.
  explicit MocapReceiver(const MocapReceiverConfig& config);

  /// Reads every waiting datagram; returns how many new frames were accepted.
  int poll() noexcept;

  bool hasFrame() const noexcept { return stats_.accepted > 0; }
  /// The newest accepted frame (valid if hasFrame()).
  const MocapFrame& latest() const noexcept { return latest_; }
  const MocapReceiverStats& stats() const noexcept { return stats_; }
  std::uint16_t port() const noexcept { return socket_.port(); }
  /// The socket's descriptor: poll() reports it readable when a datagram waits.
  int pollHandle() const noexcept { return socket_.nativeHandle(); }

 private:
  bool allowed(const sockaddr_in& from) const noexcept;

  UdpSocket socket_;
  DecodeLimits limits_;
  std::array<std::uint32_t, kMaxAllowedSources> allowed_{};
  int allowedCount_ = 0;
  std::array<std::byte, kMaxMocapDatagram + 1> buffer_{};
  MocapFrame scratch_{};
  MocapFrame latest_{};
  MocapReceiverStats stats_{};
};

}  // namespace mimetic::hal
