#include "mimetic/hal/can/can_channel.hpp"

#include <cstdio>
#include <string>

namespace mimetic::hal::can {
namespace {

constexpr std::uint32_t kStandardMax = 0x7FF;
constexpr std::uint32_t kExtendedMax = 0x1FFFFFFF;

}  // namespace

bool passes(const CanFilter& filter, const CanFrame& frame) noexcept {
  const bool match =
      frame.extended == filter.extended && (frame.id & filter.mask) == (filter.id & filter.mask);
  return match != filter.invert;
}

bool passesAny(std::span<const CanFilter> filters, const CanFrame& frame) noexcept {
  if (filters.empty()) return true;
  for (const CanFilter& f : filters) {
    if (passes(f, frame)) return true;
  }
  return false;
}

std::error_code validateForSend(const CanFrame& frame, bool fdEnabled) noexcept {
  if (frame.error) return CanErrc::invalid_flags;
  if (frame.id > (frame.extended ? kExtendedMax : kStandardMax)) return CanErrc::invalid_id;
  if (frame.fd) {
    if (!fdEnabled) return CanErrc::fd_not_enabled;
    if (frame.remote) return CanErrc::invalid_flags;
    if (!isValidFdLength(frame.length)) return CanErrc::invalid_length;
  } else {
    if (frame.bitrateSwitch) return CanErrc::invalid_flags;
    if (frame.length > 8) return CanErrc::invalid_length;
  }
  return {};
}

std::size_t CanChannel::doSendBatch(std::span<const CanFrame> frames,
                                    std::error_code& ec) noexcept {
  ec.clear();
  std::size_t n = 0;
  while (n < frames.size() && doSend(frames[n], ec)) ++n;
  return n;
}

std::size_t CanChannel::doReceiveBatch(std::span<CanFrame> frames, std::error_code& ec) noexcept {
  std::size_t n = 0;
  ec.clear();
  while (n < frames.size()) {
    if (!doReceive(frames[n], ec)) {
      if (ec == std::errc::operation_would_block) ec.clear();
      break;
    }
    ++n;
  }
  return n;
}

void CanChannel::send(const CanFrame& frame) {
  std::error_code ec;
  if (!doSend(frame, ec)) {
    throw std::system_error(
        ec, "CAN channel '" + std::string(name()) + "': send id 0x" + [&] {
          char buf[16];
          std::snprintf(buf, sizeof buf, "%X", frame.id);
          return std::string(buf);
        }());
  }
}

bool CanChannel::receive(CanFrame& frame) {
  std::error_code ec;
  if (doReceive(frame, ec)) return true;
  if (ec == std::errc::operation_would_block) return false;
  throw std::system_error(ec, "CAN channel '" + std::string(name()) + "': receive");
}

}  // namespace mimetic::hal::can
