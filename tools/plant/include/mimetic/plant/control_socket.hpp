#pragma once
// The plant's control socket: a Unix datagram socket bound to a path (or, for "@name", to
// Linux's abstract namespace: no socket file), one command per
// datagram, one reply datagram to the sender ("ok", "ok\n<report>" or "error: ..."). A client
// must have an address of its own to get a reply (controlRequest autobinds one). Not real-time
// code; receive() never blocks.

#include <sys/socket.h>
#include <sys/un.h>
#include <chrono>
#include <string>
#include <string_view>

namespace mimetic::plant {

class ControlSocket {
 public:
  /// Binds a non-blocking datagram socket at `path` (a stale socket file there is removed
  /// first; anything else there is an error). Throws std::system_error naming the path and
  /// the failing step, std::invalid_argument for a path longer than sun_path.
  explicit ControlSocket(std::string path);
  /// Closes the socket and removes the socket file.
  ~ControlSocket();
  ControlSocket(const ControlSocket&) = delete;
  ControlSocket& operator=(const ControlSocket&) = delete;

  /// Takes one pending datagram into `command`; false when none is pending. The sender is
  /// remembered for reply(). Throws std::system_error on a socket failure.
  bool receive(std::string& command);
  /// Sends `text` to the sender of the last received datagram (ignored when it has no
  /// address). Returns false when the reply could not be sent.
  bool reply(std::string_view text) noexcept;

  const std::string& path() const noexcept { return path_; }
  int nativeHandle() const noexcept { return fd_; }

 private:
  std::string path_;
  int fd_ = -1;
  sockaddr_un peer_{};
  socklen_t peerLength_ = 0;
};

/// Client side: sends `command` to the control socket at `path` from an autobound address
/// and waits up to `timeout` for the reply. Throws std::system_error (no socket there, ...)
/// or std::runtime_error on timeout. For tests and tools.
std::string controlRequest(const std::string& path, std::string_view command,
                           std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));

}  // namespace mimetic::plant
