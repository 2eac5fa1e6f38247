#include "mimetic/hal/can/inprocess_bus.hpp"

#include <time.h>

#include <algorithm>
#include <stdexcept>

namespace mimetic::hal::can {
namespace {

std::uint64_t monotonicNs() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace

std::size_t InProcessBus::endpointCount() const {
  const std::lock_guard lock(mutex_);
  return endpoints_.size();
}

void InProcessBus::attach(InProcessChannel* endpoint) {
  const std::lock_guard lock(mutex_);
  endpoints_.push_back(endpoint);
}

void InProcessBus::detach(InProcessChannel* endpoint) noexcept {
  const std::lock_guard lock(mutex_);
  std::erase(endpoints_, endpoint);
}

std::size_t InProcessBus::inject(const CanFrame& frame) noexcept {
  return deliver(nullptr, frame, monotonicNs());
}

std::size_t InProcessBus::deliver(const InProcessChannel* from, const CanFrame& frame,
                                  std::uint64_t stampNs) noexcept {
  CanFrame stamped = frame;
  stamped.timestampNs = stampNs;
  std::size_t delivered = 0;
  for (InProcessChannel* e : endpoints_) {
    if (e->accept(stamped, e == from)) ++delivered;
  }
  return delivered;
}

namespace {

std::size_t checkedCapacity(const InProcessEndpointConfig& config) {
  if (config.queueCapacity == 0) {
    throw std::invalid_argument("in-process CAN endpoint '" + config.name +
                                "': queueCapacity must be at least 1");
  }
  return config.queueCapacity;
}

}  // namespace

InProcessChannel::InProcessChannel(InProcessBus& bus, InProcessEndpointConfig config)
    : bus_(bus), config_(std::move(config)), queue_(checkedCapacity(config_)) {
  bus_.attach(this);
}

InProcessChannel::~InProcessChannel() {
  bus_.detach(this);
}

std::uint64_t InProcessChannel::overflowCount() const noexcept {
  return overflow_.load(std::memory_order_relaxed);
}

std::size_t InProcessChannel::pending() const noexcept {
  return queue_.size();
}

bool InProcessChannel::accept(const CanFrame& frame, bool own) noexcept {
  if (own && !config_.receiveOwnMessages) return false;
  if (frame.error) {
    if (!config_.errorFrames) return false;
  } else {
    if (frame.fd && !config_.fd) return false;  // a classic controller sees an FD frame as noise
    if (!passesAny(config_.filters, frame)) return false;
  }
  if (!queue_.push(frame)) {
    overflow_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return true;
}

bool InProcessChannel::doSend(const CanFrame& frame, std::error_code& ec) noexcept {
  return doSendBatch(std::span<const CanFrame>(&frame, 1), ec) == 1;
}

std::size_t InProcessChannel::doSendBatch(std::span<const CanFrame> frames,
                                          std::error_code& ec) noexcept {
  // One time stamp for the batch (a master's cycle of frames), not one per frame.
  ec.clear();
  const std::uint64_t stampNs = monotonicNs();
  std::size_t n = 0;
  for (; n < frames.size(); ++n) {
    ec = validateForSend(frames[n], config_.fd);
    if (ec) break;
    bus_.deliver(this, frames[n], stampNs);
  }
  return n;
}

std::size_t InProcessChannel::doReceiveBatch(std::span<CanFrame> frames,
                                             std::error_code& ec) noexcept {
  ec.clear();
  std::size_t n = 0;
  while (n < frames.size() && queue_.pop(frames[n])) ++n;
  return n;
}

bool InProcessChannel::doReceive(CanFrame& frame, std::error_code& ec) noexcept {
  if (doReceiveBatch(std::span<CanFrame>(&frame, 1), ec) == 1) return true;
  ec = std::make_error_code(std::errc::operation_would_block);
  return false;
}

}  // namespace mimetic::hal::can
