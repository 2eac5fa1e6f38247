#include "mimetic/hal/can/socketcan_channel.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#include <array>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace mimetic::hal::can {
namespace {

std::error_code errnoCode() noexcept {
  return {errno, std::system_category()};
}

std::uint64_t clockNs(clockid_t clock) noexcept {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

can_filter toKernel(const CanFilter& f) noexcept {
  can_filter k{};
  // Compare the frame format bit always, so an 11-bit filter never passes a 29-bit frame.
  k.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  k.can_mask = (f.extended ? (f.mask & CAN_EFF_MASK) : (f.mask & CAN_SFF_MASK)) | CAN_EFF_FLAG;
  if (f.invert) k.can_id |= CAN_INV_FILTER;
  return k;
}

constexpr std::uint64_t kOffsetRefreshNs = 1'000'000'000ULL;

template <typename T>
std::error_code setOption(int fd, int level, int name, const T& value) noexcept {
  if (::setsockopt(fd, level, name, &value, sizeof value) != 0) return errnoCode();
  return {};
}

}  // namespace

SocketCanChannel::SocketCanChannel(const SocketCanConfig& config) {
  open(config);
}

SocketCanChannel::~SocketCanChannel() {
  close();
}

void SocketCanChannel::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ifindex_ = 0;
  drops_ = 0;
}

void SocketCanChannel::refreshClockOffset(std::uint64_t monoNowNs) noexcept {
  // Bracket a CLOCK_REALTIME read between two CLOCK_MONOTONIC reads and keep the tightest of a
  // few tries, so a preemption between the reads does not skew the offset.
  std::uint64_t bestSpan = ~0ULL;
  for (int i = 0; i < 5; ++i) {
    const std::uint64_t m0 = clockNs(CLOCK_MONOTONIC);
    const std::uint64_t r = clockNs(CLOCK_REALTIME);
    const std::uint64_t m1 = clockNs(CLOCK_MONOTONIC);
    if (m1 - m0 < bestSpan) {
      bestSpan = m1 - m0;
      realMinusMonoNs_ =
          static_cast<std::int64_t>(r) - static_cast<std::int64_t>(m0 + bestSpan / 2);
    }
  }
  offsetMeasuredNs_ = monoNowNs;
}

void SocketCanChannel::open(const SocketCanConfig& config) {
  const char* step = "open";
  const std::error_code ec = openSocket(config, step);
  if (ec) throw std::system_error(ec, openErrorContext(config.interface, step, ec));
}

void SocketCanChannel::open(const SocketCanConfig& config, std::error_code& ec) {
  const char* step = "open";
  ec = openSocket(config, step);
}

std::error_code SocketCanChannel::openSocket(const SocketCanConfig& config, const char*& step) {
  close();
  name_ = config.interface;
  step = "interface name";
  if (config.interface.empty() || config.interface.size() >= IFNAMSIZ) {
    return CanErrc::invalid_interface_name;
  }
  if (config.filters.size() > CAN_RAW_FILTER_MAX) return CanErrc::too_many_filters;

  // The kernel's CAN support first: without it no interface can be opened, whatever its name.
  step = "socket(PF_CAN, SOCK_RAW, CAN_RAW)";
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    if (errno == EAFNOSUPPORT) return CanErrc::no_kernel_can_support;
    if (errno == EPROTONOSUPPORT) return CanErrc::no_can_raw_support;
    return errnoCode();
  }
  auto fail = [fd](std::error_code ec) {
    ::close(fd);
    return ec;
  };

  step = "look up the interface";
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, config.interface.c_str(), config.interface.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    return fail(errno == ENODEV ? std::error_code(CanErrc::interface_not_found) : errnoCode());
  }
  const int index = ifr.ifr_ifindex;
  if (::ioctl(fd, SIOCGIFHWADDR, &ifr) != 0) return fail(errnoCode());
  if (ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) return fail(CanErrc::not_a_can_interface);
  if (config.fd) {
    step = "check the MTU for CAN FD";
    if (::ioctl(fd, SIOCGIFMTU, &ifr) != 0) return fail(errnoCode());
    if (ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) return fail(CanErrc::interface_not_fd_capable);
  }

  if (config.fd) {
    step = "setsockopt(CAN_RAW_FD_FRAMES)";
    if (auto ec = setOption(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1)) return fail(ec);
  }

  step = "setsockopt(CAN_RAW_FILTER)";
  if (!config.filters.empty()) {
    std::vector<can_filter> kernel;
    kernel.reserve(config.filters.size());
    for (const CanFilter& f : config.filters) kernel.push_back(toKernel(f));
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel.data(),
                     static_cast<socklen_t>(kernel.size() * sizeof(can_filter))) != 0) {
      return fail(errnoCode());
    }
  }
  step = "setsockopt(CAN_RAW_ERR_FILTER)";
  const can_err_mask_t errMask = config.errorFrames ? (config.errorClassMask & CAN_ERR_MASK) : 0U;
  if (auto ec = setOption(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, errMask)) return fail(ec);
  step = "setsockopt(CAN_RAW_LOOPBACK)";
  if (auto ec = setOption(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, config.localLoopback ? 1 : 0)) {
    return fail(ec);
  }
  step = "setsockopt(CAN_RAW_RECV_OWN_MSGS)";
  if (auto ec =
          setOption(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, config.receiveOwnMessages ? 1 : 0)) {
    return fail(ec);
  }
  if (config.kernelTimestamps) {
    step = "setsockopt(SO_TIMESTAMPNS)";
    if (auto ec = setOption(fd, SOL_SOCKET, SO_TIMESTAMPNS, 1)) return fail(ec);
  }
  step = "setsockopt(SO_RXQ_OVFL)";
  if (auto ec = setOption(fd, SOL_SOCKET, SO_RXQ_OVFL, 1)) return fail(ec);
  if (config.receiveBufferBytes > 0) {
    step = "setsockopt(SO_RCVBUF)";
    if (auto ec = setOption(fd, SOL_SOCKET, SO_RCVBUF, config.receiveBufferBytes)) {
      return fail(ec);
    }
  }

  step = "bind";
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = index;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    return fail(errno == ENODEV ? std::error_code(CanErrc::interface_not_found) : errnoCode());
  }
  fd_ = fd;
  ifindex_ = index;
  fd_enabled_ = config.fd;
  refreshClockOffset(clockNs(CLOCK_MONOTONIC));
  return {};
}

namespace {

// A frame in the kernel's layout; returns the size to write (CAN_MTU or CANFD_MTU).
std::size_t toKernel(const CanFrame& frame, canfd_frame& k) noexcept {
  k.can_id = frame.extended ? (frame.id | CAN_EFF_FLAG) : frame.id;
  if (frame.remote) k.can_id |= CAN_RTR_FLAG;
  k.len = frame.length;
  if (frame.fd && frame.bitrateSwitch) k.flags = CANFD_BRS;
  // A remote frame carries its requested length as DLC but no data.
  if (!frame.remote) std::memcpy(k.data, frame.data.data(), frame.length);
  return frame.fd ? CANFD_MTU : CAN_MTU;
}

constexpr std::size_t kBatch = 32;  // frames per recvmmsg / sendmmsg call
// Room for SO_TIMESTAMPNS (timespec) and SO_RXQ_OVFL (uint32).
constexpr std::size_t kControlBytes =
    CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));

}  // namespace

bool SocketCanChannel::doSend(const CanFrame& frame, std::error_code& ec) noexcept {
  if (fd_ < 0) {
    ec = CanErrc::not_open;
    return false;
  }
  ec = validateForSend(frame, fd_enabled_);
  if (ec) return false;
  canfd_frame k{};
  const std::size_t size = toKernel(frame, k);
  const ssize_t n = ::send(fd_, &k, size, MSG_DONTWAIT);
  if (n < 0) {
    ec = errnoCode();
    return false;
  }
  if (static_cast<std::size_t>(n) != size) {
    ec = std::make_error_code(std::errc::message_size);
    return false;
  }
  return true;
}

bool SocketCanChannel::doReceive(CanFrame& frame, std::error_code& ec) noexcept {
  return doReceiveBatch(std::span<CanFrame>(&frame, 1), ec) == 1;
}

std::size_t SocketCanChannel::doReceiveBatch(std::span<CanFrame> frames,
                                             std::error_code& ec) noexcept {
  ec.clear();
  if (fd_ < 0) {
    ec = CanErrc::not_open;
    return 0;
  }
  std::array<canfd_frame, kBatch> k{};
  std::array<iovec, kBatch> iov{};
  alignas(cmsghdr) std::array<std::array<unsigned char, kControlBytes>, kBatch> control{};
  std::array<mmsghdr, kBatch> msgs{};
  std::size_t done = 0;
  while (done < frames.size()) {
    const std::size_t want = std::min(kBatch, frames.size() - done);
    for (std::size_t i = 0; i < want; ++i) {
      iov[i] = {&k[i], sizeof(canfd_frame)};
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
      msgs[i].msg_hdr.msg_control = control[i].data();
      msgs[i].msg_hdr.msg_controllen = kControlBytes;
    }
    const int n = ::recvmmsg(fd_, msgs.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
    if (n < 0) {
      const std::error_code e = errnoCode();
      // Nothing pending: not an error for a batch, "would block" for a single receive.
      if (e != std::errc::resource_unavailable_try_again) {
        ec = e;
      } else if (done == 0 && frames.size() == 1) {
        ec = std::make_error_code(std::errc::operation_would_block);
      }
      return done;
    }
    const std::uint64_t monoNow = clockNs(CLOCK_MONOTONIC);  // one clock read per batch
    for (int i = 0; i < n; ++i) {
      if (!fromKernel(k[static_cast<std::size_t>(i)], msgs[static_cast<std::size_t>(i)], monoNow,
                      frames[done])) {
        ec = CanErrc::malformed_frame;
        return done;
      }
      ++done;
    }
    if (static_cast<std::size_t>(n) < want) return done;  // the queue ran empty
  }
  return done;
}

bool SocketCanChannel::fromKernel(const canfd_frame& k, const mmsghdr& m, std::uint64_t monoNow,
                                  CanFrame& frame) noexcept {
  const auto size = static_cast<std::size_t>(m.msg_len);
  if ((size != CAN_MTU && size != CANFD_MTU) || (m.msg_hdr.msg_flags & MSG_TRUNC) != 0) {
    return false;
  }
  std::uint64_t stampNs = 0;
  auto* msg = const_cast<msghdr*>(&m.msg_hdr);  // the CMSG macros take a non-const header
  for (cmsghdr* c = CMSG_FIRSTHDR(msg); c != nullptr; c = CMSG_NXTHDR(msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      stampNs = static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL +
                static_cast<std::uint64_t>(ts.tv_nsec);
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&drops_, CMSG_DATA(c), sizeof drops_);
    }
  }
  if (stampNs != 0) {
    // The kernel stamps with CLOCK_REALTIME; convert with the measured offset between the clocks
    // (one offset for many frames keeps their order exact).
    if (monoNow - offsetMeasuredNs_ > kOffsetRefreshNs) refreshClockOffset(monoNow);
    const auto mono = static_cast<std::int64_t>(stampNs) - realMinusMonoNs_;
    frame.timestampNs = mono <= 0 ? 0 : std::min(static_cast<std::uint64_t>(mono), monoNow);
  } else {
    frame.timestampNs = monoNow;
  }

  frame.fd = size == CANFD_MTU;
  frame.error = (k.can_id & CAN_ERR_FLAG) != 0;
  frame.extended = !frame.error && (k.can_id & CAN_EFF_FLAG) != 0;
  frame.remote = !frame.error && (k.can_id & CAN_RTR_FLAG) != 0;
  if (frame.error) {
    frame.id = k.can_id & CAN_ERR_MASK;
  } else {
    frame.id = k.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  }
  frame.bitrateSwitch = frame.fd && (k.flags & CANFD_BRS) != 0;
  const std::uint8_t maxLen = frame.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  frame.length = k.len > maxLen ? maxLen : k.len;
  frame.data.fill(0);
  if (!frame.remote) std::memcpy(frame.data.data(), k.data, frame.length);
  return true;
}

std::size_t SocketCanChannel::doSendBatch(std::span<const CanFrame> frames,
                                          std::error_code& ec) noexcept {
  ec.clear();
  if (fd_ < 0) {
    ec = CanErrc::not_open;
    return 0;
  }
  std::array<canfd_frame, kBatch> k{};
  std::array<iovec, kBatch> iov{};
  std::array<mmsghdr, kBatch> msgs{};
  std::size_t done = 0;
  while (done < frames.size()) {
    std::size_t want = 0;
    while (want < kBatch && done + want < frames.size()) {
      const CanFrame& f = frames[done + want];
      ec = validateForSend(f, fd_enabled_);
      if (ec) break;  // send the valid ones before it, then report
      k[want] = {};
      iov[want] = {&k[want], toKernel(f, k[want])};
      msgs[want] = {};
      msgs[want].msg_hdr.msg_iov = &iov[want];
      msgs[want].msg_hdr.msg_iovlen = 1;
      ++want;
    }
    if (want > 0) {
      const int n = ::sendmmsg(fd_, msgs.data(), static_cast<unsigned>(want), MSG_DONTWAIT);
      if (n < 0) {
        ec = errnoCode();
        return done;
      }
      done += static_cast<std::size_t>(n);
      if (static_cast<std::size_t>(n) < want) {
        ec = std::make_error_code(std::errc::no_buffer_space);  // the queue filled up
        return done;
      }
    }
    if (ec) return done;
  }
  return done;
}

std::string openErrorContext(std::string_view interface, const char* step, std::error_code ec) {
  std::string context = "CAN interface '" + std::string(interface) + "'";
  const bool aboutTheName =
      ec == CanErrc::interface_not_found || ec == CanErrc::not_a_can_interface ||
      ec == CanErrc::invalid_interface_name || ec == CanErrc::too_many_filters;
  if (!aboutTheName) context += std::string(": ") + step;
  return context;
}

}  // namespace mimetic::hal::can
