#include "mimetic/firmware/daemon/mocap_thread.hpp"

#include <poll.h>

namespace mimetic::firmware::daemon {

namespace {
constexpr int kWaitMs = 50;  // how long stop() may wait for the thread to notice
}

MocapThread::MocapThread(hal::MocapReceiver& receiver, rt::LatestValue<hal::MocapFrame>& frames)
    : receiver_(receiver), frames_(frames) {}

MocapThread::~MocapThread() {
  stop();
}

void MocapThread::start() {
  if (thread_.joinable()) return;
  running_.store(true, std::memory_order_relaxed);
  thread_ = std::thread([this] { run(); });
}

void MocapThread::stop() {
  running_.store(false, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
}

void MocapThread::run() noexcept {
  pollfd waiting{receiver_.pollHandle(), POLLIN, 0};
  while (running_.load(std::memory_order_relaxed)) {
    waiting.revents = 0;
    if (::poll(&waiting, 1, kWaitMs) <= 0) continue;  // timeout (look at running_) or EINTR
    // Drains the socket; with several frames waiting only the newest goes to the loop, as the
    // tick's own poll did.
    if (receiver_.poll() > 0) {
      frames_.publish(receiver_.latest());
      published_.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

}  // namespace mimetic::firmware::daemon
