#pragma once
// An in-process CAN bus for tests and the simulated robot (mimeticd --sim): endpoints (channels)
// attach to a bus, and every frame one sends is delivered to the others (and, if asked, to
// itself), through the same filters the kernel applies. Each endpoint has a fixed-capacity
// receive queue; a frame that does not fit is dropped and counted, as a full socket buffer
// drops frames. Sending and receiving are lock-free and allocation-free (FrameQueue), from any
// threads; attaching and detaching (constructing and destroying channels) take a mutex and must
// not overlap I/O on the bus.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mimetic/hal/can/can_channel.hpp"
#include "mimetic/hal/can/frame_queue.hpp"

namespace mimetic::hal::can {

class InProcessChannel;

struct InProcessEndpointConfig {
  std::string name = "inproc";
  std::size_t queueCapacity = 256;  ///< receive queue [frames], allocated at construction
  bool fd = true;                   ///< accepts and receives FD frames
  bool receiveOwnMessages = false;
  bool errorFrames = true;         ///< receives error frames injected on the bus
  std::vector<CanFilter> filters;  ///< empty: every frame
};

class InProcessBus {
 public:
  explicit InProcessBus(std::string name = "inproc-bus") : name_(std::move(name)) {}
  InProcessBus(const InProcessBus&) = delete;
  InProcessBus& operator=(const InProcessBus&) = delete;
  ~InProcessBus() = default;  ///< every channel on the bus must be destroyed before it

  /// Delivers a frame to every endpoint as if a device outside the process had sent it (also
  /// error frames: frame.error set, id = CAN_ERR_* class bits). Returns to how many endpoints.
  std::size_t inject(const CanFrame& frame) noexcept;
  std::size_t endpointCount() const;
  const std::string& name() const noexcept { return name_; }

 private:
  friend class InProcessChannel;
  void attach(InProcessChannel* endpoint);
  void detach(InProcessChannel* endpoint) noexcept;
  std::size_t deliver(const InProcessChannel* from, const CanFrame& frame,
                      std::uint64_t stampNs) noexcept;

  std::string name_;
  mutable std::mutex mutex_;  // attach / detach only
  std::vector<InProcessChannel*> endpoints_;
};

class InProcessChannel final : public CanChannel {
 public:
  /// Attaches to `bus` (which must outlive the channel).
  InProcessChannel(InProcessBus& bus, InProcessEndpointConfig config);
  ~InProcessChannel() override;

  std::string_view name() const noexcept override { return config_.name; }
  bool fdEnabled() const noexcept override { return config_.fd; }
  /// Frames dropped because the receive queue was full.
  std::uint64_t overflowCount() const noexcept;
  /// Frames waiting in the receive queue.
  std::size_t pending() const noexcept;

 private:
  friend class InProcessBus;
  bool doSend(const CanFrame& frame, std::error_code& ec) noexcept override;
  bool doReceive(CanFrame& frame, std::error_code& ec) noexcept override;
  std::size_t doSendBatch(std::span<const CanFrame> frames, std::error_code& ec) noexcept override;
  std::size_t doReceiveBatch(std::span<CanFrame> frames, std::error_code& ec) noexcept override;
  /// Queues `frame` if this endpoint's filters pass it (any sender's thread).
  bool accept(const CanFrame& frame, bool own) noexcept;

  InProcessBus& bus_;
  InProcessEndpointConfig config_;
  FrameQueue queue_;
  std::atomic<std::uint64_t> overflow_{0};
};

}  // namespace mimetic::hal::can
