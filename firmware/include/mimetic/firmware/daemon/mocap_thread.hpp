#pragma once
// The motion-capture receive thread of the real-time daemon: it waits on the mocap socket,
// lets the receiver validate what arrives (hal/mocap_receiver.hpp: sources, format, order), and
// hands each newly accepted frame to the loop through a LatestValue. The loop's tick then reads
// the newest frame without a system call: on the development VM a `recv` costs 1.0-1.6 us, and
// at 100 Hz four ticks in five found nothing. Virtual-time sessions poll the receiver in the
// tick instead (LoopParts::mocap), so frames arrive in lock-step.

#include <atomic>
#include <cstdint>
#include <thread>

#include "mimetic/firmware/rt/latest_value.hpp"
#include "mimetic/hal/mocap_receiver.hpp"

namespace mimetic::firmware::daemon {

class MocapThread {
 public:
  /// Keeps references to both (they must outlive this).
  MocapThread(hal::MocapReceiver& receiver, rt::LatestValue<hal::MocapFrame>& frames);
  ~MocapThread();  ///< stops a running thread
  MocapThread(const MocapThread&) = delete;
  MocapThread& operator=(const MocapThread&) = delete;

  void start();
  /// Ends the thread within one wait (50 ms) and joins it. The receiver's statistics may be
  /// read afterwards.
  void stop();
  /// Frames handed to the loop so far. Any thread.
  std::uint64_t framesPublished() const noexcept {
    return published_.load(std::memory_order_relaxed);
  }

 private:
  void run() noexcept;

  hal::MocapReceiver& receiver_;
  rt::LatestValue<hal::MocapFrame>& frames_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> published_{0};
  std::thread thread_;
};

}  // namespace mimetic::firmware::daemon
