// The plant's Unix datagram control socket and its client.
#include "mimetic/plant/control_socket.hpp"

#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>
#include <array>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace mimetic::plant {

namespace {

constexpr std::size_t kMaxDatagram = 65536;

[[noreturn]] void throwErrno(const std::string& context) {
  throw std::system_error(errno, std::generic_category(), context);
}

// "@name" is Linux's abstract namespace (no file: works where the filesystem cannot hold a
// socket, e.g. the hostfs root of the user-mode Linux HIL guest); anything else is a path.
bool isAbstract(const std::string& path) noexcept {
  return !path.empty() && path[0] == '@';
}

sockaddr_un addressOf(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof a.sun_path) {
    throw std::invalid_argument("control socket path '" + path + "': empty or longer than " +
                                std::to_string(sizeof a.sun_path - 1) + " characters");
  }
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  if (isAbstract(path)) a.sun_path[0] = '\0';
  return a;
}

// The address length bind/sendto take: an abstract name counts exactly its bytes.
socklen_t addressLength(const std::string& path) noexcept {
  return isAbstract(path) ? static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path.size())
                          : static_cast<socklen_t>(sizeof(sockaddr_un));
}

const sockaddr* asSockaddr(const sockaddr_un& a) noexcept {
  return reinterpret_cast<const sockaddr*>(&a);
}

// Closes a descriptor on every path out of controlRequest.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

ControlSocket::ControlSocket(std::string path) : path_(std::move(path)) {
  const sockaddr_un address = addressOf(path_);
  const std::string context = "control socket '" + path_ + "'";
  struct stat st {};
  if (!isAbstract(path_) && ::lstat(path_.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      throw std::system_error(EEXIST, std::generic_category(),
                              context + ": the path exists and is not a socket");
    }
    ::unlink(path_.c_str());  // a stale socket of an earlier run
  }
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throwErrno(context + ": socket(AF_UNIX, SOCK_DGRAM)");
  if (::bind(fd_, asSockaddr(address), addressLength(path_)) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::system_error(err, std::generic_category(), context + ": bind");
  }
}

ControlSocket::~ControlSocket() {
  if (fd_ >= 0) {
    ::close(fd_);
    if (!isAbstract(path_)) ::unlink(path_.c_str());
  }
}

bool ControlSocket::receive(std::string& command) {
  std::array<char, kMaxDatagram> buffer{};
  peerLength_ = sizeof peer_;
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), 0,
                               reinterpret_cast<sockaddr*>(&peer_), &peerLength_);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return false;
    throwErrno("control socket '" + path_ + "': recvfrom");
  }
  command.assign(buffer.data(), static_cast<std::size_t>(n));
  return true;
}

bool ControlSocket::reply(std::string_view text) noexcept {
  if (peerLength_ <= sizeof(sa_family_t)) return false;  // an unbound sender: nowhere to reply
  return ::sendto(fd_, text.data(), text.size(), MSG_DONTWAIT, asSockaddr(peer_), peerLength_) ==
         static_cast<ssize_t>(text.size());
}

std::string controlRequest(const std::string& path, std::string_view command,
                           std::chrono::milliseconds timeout) {
  const sockaddr_un server = addressOf(path);
  const std::string context = "control socket '" + path + "'";
  Fd s{::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0)};
  if (s.fd < 0) throwErrno(context + ": socket(AF_UNIX, SOCK_DGRAM)");
  // Autobind (Linux): an abstract address of our own, so the plant can reply.
  sockaddr_un self{};
  self.sun_family = AF_UNIX;
  if (::bind(s.fd, asSockaddr(self), sizeof(sa_family_t)) != 0) throwErrno(context + ": autobind");
  if (::sendto(s.fd, command.data(), command.size(), 0, asSockaddr(server), addressLength(path)) <
      0) {
    throwErrno(context + ": sendto");
  }
  pollfd p{s.fd, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready < 0) throwErrno(context + ": poll");
  if (ready == 0) {
    throw std::runtime_error(context + ": no reply within " + std::to_string(timeout.count()) +
                             " ms");
  }
  std::string reply(kMaxDatagram, '\0');
  const ssize_t n = ::recv(s.fd, reply.data(), reply.size(), 0);
  if (n < 0) throwErrno(context + ": recv");
  reply.resize(static_cast<std::size_t>(n));
  return reply;
}

}  // namespace mimetic::plant
