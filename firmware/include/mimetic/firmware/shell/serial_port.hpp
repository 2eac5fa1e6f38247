#pragma once
// The device the shell talks through (issue 9): a serial port in raw mode at a configured baud
// rate (on the robot), or a pseudo-terminal the daemon creates (in development and tests) whose
// slave path an operator opens with `picocom /run/mimetic/shell`. Opening throws
// std::system_error naming the path and the reason; I/O is non-blocking, noexcept and reports
// std::error_code (STYLE.md practice 6). Not real-time: the shell thread owns it.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <system_error>

namespace mimetic::firmware::shell {

struct SerialConfig {
  /// Serial device, e.g. "/dev/ttyS1". Empty: create a pty instead.
  std::string device;
  /// Baud rate of `device` in bit/s (one of the standard rates, 9600 ... 4000000).
  int baud = 115200;
  /// pty only: if not empty, a symlink published here (atomically) pointing at the pty slave,
  /// e.g. "/run/mimetic/shell". Its parent directory is created if missing.
  std::string ptySymlink;
};

class SerialPort {
 public:
  /// Opens `path` read/write, non-blocking, without becoming its controlling terminal, and sets
  /// raw mode (8N1, no flow control, no echo, no line editing) at `baud` bit/s. Throws
  /// std::system_error: "shell: cannot open serial device '<path>': <reason>", "... is not a
  /// serial device ...", or std::invalid_argument for an unsupported baud rate.
  static SerialPort openDevice(const std::string& path, int baud);

  /// Creates a pty in raw mode (the slave never echoes what the shell writes). The port keeps a
  /// slave descriptor open so clients may come and go without the master hanging up. If
  /// `symlinkPath` is not empty, publishes it (symlink to a temporary name, then rename) pointing
  /// at the slave path. Throws std::system_error naming the failing step and path.
  static SerialPort createPty(const std::string& symlinkPath = {});

  /// openDevice(config.device, config.baud), or createPty(config.ptySymlink) if device is empty.
  static SerialPort open(const SerialConfig& config);

  ~SerialPort();  ///< Closes the descriptors; removes the symlink if it still points at us.
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// The descriptor the shell reads and writes (the device, or the pty master). For poll().
  int fd() const noexcept { return fd_; }
  bool isPty() const noexcept { return slaveFd_ >= 0; }
  /// The device path, or the pty slave path (e.g. "/dev/pts/3") a client opens.
  const std::string& path() const noexcept { return path_; }
  /// The published symlink (empty if none).
  const std::string& symlinkPath() const noexcept { return symlink_; }

  /// Reads what is available now into `buffer`. Returns the byte count; 0 with ec clear when
  /// nothing is waiting; 0 with ec set on an error (e.g. EIO when a USB adapter vanished).
  std::size_t read(std::span<char> buffer, std::error_code& ec) noexcept;
  /// Writes as much of `data` as the device accepts now; returns that count (0 with ec clear when
  /// the device is full: the client is not reading).
  std::size_t write(std::string_view data, std::error_code& ec) noexcept;

  /// pty only: if a client switched the slave to echo, switch it back (an echoing slave would feed
  /// the shell's own output back to it as commands). No-op for a device.
  void keepSlaveQuiet() noexcept;

 private:
  SerialPort() = default;
  void close() noexcept;

  int fd_ = -1;
  int slaveFd_ = -1;
  std::string path_;
  std::string symlink_;
};

}  // namespace mimetic::firmware::shell
