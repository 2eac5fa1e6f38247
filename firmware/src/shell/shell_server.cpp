#include "mimetic/firmware/shell/shell_server.hpp"

#include <poll.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <stdexcept>
#include <utility>

#include "mimetic/firmware/build_info.hpp"

namespace mimetic::firmware::shell {

namespace {
constexpr std::size_t kReadChunk = 512;
// Bounds the work of one call, so a client pasting megabytes cannot keep the thread from
// returning to its caller (which may want to stop it).
constexpr std::size_t kMaxReadPerService = 4096;
}  // namespace

ShellServer::ShellServer(Shell& shell, SerialPort port, std::size_t outputCapacity)
    : shell_(shell), port_(std::move(port)), capacity_(outputCapacity) {
  if (capacity_ == 0) throw std::invalid_argument("shell: outputCapacity must be > 0");
  output_.reserve(capacity_);
  std::string banner = "mimeticd ";
  banner += version();
  banner += " diagnostics shell; type 'help'";
  banner += shell_.config().crlf ? "\r\n" : "\n";
  banner += kPrompt;
  output_.append(banner, 0, std::min(banner.size(), capacity_));
}

std::size_t ShellServer::flush(std::error_code& ec) noexcept {
  std::size_t total = 0;
  while (!output_.empty()) {
    const std::size_t n = port_.write(output_, ec);
    if (n == 0) break;
    output_.erase(0, n);  // within the reserved capacity: no allocation
    total += n;
  }
  return total;
}

std::size_t ShellServer::enqueue(std::string_view data, std::error_code& ec) {
  std::size_t written = flush(ec);
  if (output_.empty() && !ec) {
    const std::size_t n = port_.write(data, ec);
    data.remove_prefix(n);
    written += n;
  }
  const std::size_t room = capacity_ - output_.size();
  const std::size_t keep = std::min(room, data.size());
  output_.append(data.substr(0, keep));
  droppedBytes_ += data.size() - keep;
  return written;
}

ServiceResult ShellServer::serviceOnce(int timeoutMs) {
  ServiceResult result;
  port_.keepSlaveQuiet();
  pollfd p{};
  p.fd = port_.fd();
  p.events = static_cast<short>(POLLIN | (output_.empty() ? 0 : POLLOUT));
  const int ready = ::poll(&p, 1, timeoutMs);
  if (ready < 0) {
    if (errno != EINTR) result.error.assign(errno, std::generic_category());
    return result;
  }
  if (ready == 0) return result;

  std::error_code ec;
  if ((p.revents & POLLIN) != 0) {
    std::array<char, kReadChunk> buffer{};
    while (result.bytesRead < kMaxReadPerService) {
      const std::size_t n = port_.read(buffer, ec);
      if (ec) {
        result.error = ec;
        break;
      }
      if (n == 0) break;
      result.bytesRead += n;
      replies_.clear();
      result.linesHandled += shell_.feedBytes(std::string_view(buffer.data(), n), replies_);
      result.bytesWritten += enqueue(replies_, ec);
      if (ec) {
        result.error = ec;
        break;
      }
    }
  }
  if ((p.revents & POLLNVAL) != 0) {
    result.error = std::make_error_code(std::errc::bad_file_descriptor);
  } else if ((p.revents & (POLLHUP | POLLERR)) != 0 && (p.revents & POLLIN) == 0 && !result.error) {
    result.error = std::make_error_code(std::errc::io_error);  // the device went away
  }
  if (!result.error) {
    result.bytesWritten += flush(ec);
    if (ec) result.error = ec;
  }
  return result;
}

}  // namespace mimetic::firmware::shell
