#include "mimetic/firmware/shell/serial_port.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace mimetic::firmware::shell {

namespace {

struct BaudRate {
  int bitsPerSecond;
  speed_t speed;
};

constexpr std::array kBaudRates = {
    BaudRate{9600, B9600},       BaudRate{19200, B19200},     BaudRate{38400, B38400},
    BaudRate{57600, B57600},     BaudRate{115200, B115200},   BaudRate{230400, B230400},
    BaudRate{460800, B460800},   BaudRate{500000, B500000},   BaudRate{576000, B576000},
    BaudRate{921600, B921600},   BaudRate{1000000, B1000000}, BaudRate{1152000, B1152000},
    BaudRate{1500000, B1500000}, BaudRate{2000000, B2000000}, BaudRate{2500000, B2500000},
    BaudRate{3000000, B3000000}, BaudRate{3500000, B3500000}, BaudRate{4000000, B4000000},
};

[[noreturn]] void throwErrno(int error, const std::string& what) {
  throw std::system_error(error, std::generic_category(), what);
}

bool wouldBlock(int error) noexcept {
  return error == EAGAIN || error == EWOULDBLOCK || error == EINTR;
}

}  // namespace

SerialPort SerialPort::openDevice(const std::string& path, int baud) {
  speed_t speed = B0;
  for (const BaudRate& b : kBaudRates) {
    if (b.bitsPerSecond == baud) speed = b.speed;
  }
  if (speed == B0) {
    throw std::invalid_argument("shell: unsupported baud rate " + std::to_string(baud) +
                                " for serial device '" + path +
                                "' (standard rates 9600 ... 4000000)");
  }
  SerialPort port;
  port.path_ = path;
  port.fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (port.fd_ < 0) throwErrno(errno, "shell: cannot open serial device '" + path + "'");
  termios t{};
  if (::tcgetattr(port.fd_, &t) != 0) {
    throwErrno(errno, "shell: '" + path + "' is not a serial device");
  }
  ::cfmakeraw(&t);  // 8 data bits, no parity, no echo, no line editing, no CR/LF translation
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 ||
      ::tcsetattr(port.fd_, TCSANOW, &t) != 0) {
    throwErrno(errno, "shell: cannot set raw mode at " + std::to_string(baud) +
                          " baud on serial device '" + path + "'");
  }
  ::tcflush(port.fd_, TCIOFLUSH);  // drop what a previous user left behind
  return port;
}

SerialPort SerialPort::createPty(const std::string& symlinkPath) {
  SerialPort port;
  if (::openpty(&port.fd_, &port.slaveFd_, nullptr, nullptr, nullptr) != 0) {
    port.fd_ = port.slaveFd_ = -1;
    throwErrno(errno, "shell: cannot create a pty");
  }
  std::array<char, 128> name{};
  if (::ptsname_r(port.fd_, name.data(), name.size()) != 0) {
    throwErrno(errno, "shell: cannot name the pty slave");
  }
  port.path_ = name.data();
  for (const int fd : {port.fd_, port.slaveFd_}) {
    if (::fcntl(fd, F_SETFD, FD_CLOEXEC) != 0) {
      throwErrno(errno, "shell: cannot set close-on-exec on pty '" + port.path_ + "'");
    }
  }
  const int flags = ::fcntl(port.fd_, F_GETFL);
  if (flags < 0 || ::fcntl(port.fd_, F_SETFL, flags | O_NONBLOCK) != 0) {
    throwErrno(errno, "shell: cannot make pty '" + port.path_ + "' non-blocking");
  }
  // Raw slave: an echoing slave would send the shell's output straight back to it as input.
  termios t{};
  if (::tcgetattr(port.slaveFd_, &t) != 0) {
    throwErrno(errno, "shell: cannot read the modes of pty '" + port.path_ + "'");
  }
  ::cfmakeraw(&t);
  if (::tcsetattr(port.slaveFd_, TCSANOW, &t) != 0) {
    throwErrno(errno, "shell: cannot set raw mode on pty '" + port.path_ + "'");
  }

  if (!symlinkPath.empty()) {
    const std::filesystem::path link(symlinkPath);
    if (link.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(link.parent_path(), ec);
      if (ec) {
        throw std::system_error(ec, "shell: cannot create directory '" +
                                        link.parent_path().string() + "' for pty symlink '" +
                                        symlinkPath + "'");
      }
    }
    // Publish atomically: a client never sees a missing or half-made link.
    const std::string tmp = symlinkPath + ".tmp." + std::to_string(::getpid());
    ::unlink(tmp.c_str());
    if (::symlink(port.path_.c_str(), tmp.c_str()) != 0) {
      throwErrno(errno, "shell: cannot create symlink '" + tmp + "' to pty '" + port.path_ + "'");
    }
    if (::rename(tmp.c_str(), symlinkPath.c_str()) != 0) {
      const int error = errno;
      ::unlink(tmp.c_str());
      throwErrno(error, "shell: cannot publish pty symlink '" + symlinkPath + "'");
    }
    port.symlink_ = symlinkPath;
  }
  return port;
}

SerialPort SerialPort::open(const SerialConfig& config) {
  return config.device.empty() ? createPty(config.ptySymlink)
                               : openDevice(config.device, config.baud);
}

SerialPort::~SerialPort() {
  close();
}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      slaveFd_(std::exchange(other.slaveFd_, -1)),
      path_(std::move(other.path_)),
      symlink_(std::move(other.symlink_)) {
  other.symlink_.clear();
}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    slaveFd_ = std::exchange(other.slaveFd_, -1);
    path_ = std::move(other.path_);
    symlink_ = std::move(other.symlink_);
    other.symlink_.clear();
  }
  return *this;
}

void SerialPort::close() noexcept {
  if (!symlink_.empty()) {
    // Only remove the link if it is still ours (a newer daemon may have replaced it).
    std::array<char, 256> target{};
    const ssize_t n = ::readlink(symlink_.c_str(), target.data(), target.size() - 1);
    if (n > 0 && std::string_view(target.data(), static_cast<std::size_t>(n)) == path_) {
      ::unlink(symlink_.c_str());
    }
    symlink_.clear();
  }
  if (fd_ >= 0) ::close(fd_);
  if (slaveFd_ >= 0) ::close(slaveFd_);
  fd_ = slaveFd_ = -1;
}

std::size_t SerialPort::read(std::span<char> buffer, std::error_code& ec) noexcept {
  ec.clear();
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  if (n >= 0) return static_cast<std::size_t>(n);
  if (!wouldBlock(errno)) ec.assign(errno, std::generic_category());
  return 0;
}

std::size_t SerialPort::write(std::string_view data, std::error_code& ec) noexcept {
  ec.clear();
  if (data.empty()) return 0;
  const ssize_t n = ::write(fd_, data.data(), data.size());
  if (n >= 0) return static_cast<std::size_t>(n);
  if (!wouldBlock(errno)) ec.assign(errno, std::generic_category());
  return 0;
}

void SerialPort::keepSlaveQuiet() noexcept {
  if (slaveFd_ < 0) return;
  termios t{};
  if (::tcgetattr(slaveFd_, &t) != 0) return;
  const auto echoes = static_cast<tcflag_t>(ECHO | ECHONL);
  if ((t.c_lflag & echoes) == 0) return;
  t.c_lflag &= ~echoes;
  ::tcsetattr(slaveFd_, TCSANOW, &t);
}

}  // namespace mimetic::firmware::shell
