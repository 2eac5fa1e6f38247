#pragma once
// Drives a Shell over a SerialPort (issue 9): one serviceOnce() polls the port, reads what
// arrived, runs complete lines and writes replies. Writes are non-blocking into a bounded output
// buffer: if the client stops reading, output that does not fit is dropped and counted, never
// waited for. Runs in the shell's non-real-time thread: `while (running) server.serviceOnce(100);`

#include <cstddef>
#include <cstdint>
#include <string>
#include <system_error>

#include "mimetic/firmware/shell/serial_port.hpp"
#include "mimetic/firmware/shell/shell.hpp"

namespace mimetic::firmware::shell {

/// What one serviceOnce() did.
struct ServiceResult {
  std::size_t bytesRead = 0;     ///< bytes read from the port
  std::size_t linesHandled = 0;  ///< complete lines run (empty and overlong ones included)
  std::size_t bytesWritten = 0;  ///< bytes the port accepted
  std::error_code error;         ///< a read/poll error or hang-up (the daemon may reopen the port)
};

class ShellServer {
 public:
  /// `shell` must outlive the server. `outputCapacity` bytes (> 0; throws std::invalid_argument)
  /// are buffered for a slow client; the buffer is allocated here, once. Queues a banner and the
  /// first prompt.
  ShellServer(Shell& shell, SerialPort port, std::size_t outputCapacity = 16384);

  /// Waits at most `timeoutMs` (0: don't wait, -1: forever) for input or room to write, then
  /// reads at most a few KiB, runs complete lines and writes what the port accepts. Never blocks
  /// on a client that does not read. Throws only std::bad_alloc.
  ServiceResult serviceOnce(int timeoutMs);

  const SerialPort& port() const noexcept { return port_; }
  /// Bytes waiting in the output buffer (<= outputCapacity()).
  std::size_t pendingOutput() const noexcept { return output_.size(); }
  std::size_t outputCapacity() const noexcept { return capacity_; }
  /// Output bytes dropped because the client did not read (monotonic).
  std::uint64_t droppedBytes() const noexcept { return droppedBytes_; }

 private:
  std::size_t flush(std::error_code& ec) noexcept;
  std::size_t enqueue(std::string_view data, std::error_code& ec);

  Shell& shell_;
  SerialPort port_;
  std::size_t capacity_;
  std::string output_;   // pending bytes, capacity_ reserved once
  std::string replies_;  // scratch for one read's replies
  std::uint64_t droppedBytes_ = 0;
};

}  // namespace mimetic::firmware::shell
