#include "mimetic/firmware/daemon/world_thread.hpp"

#include <algorithm>

namespace mimetic::firmware::daemon {

WorldThread::WorldThread(WorldStep& world, const rt::RtSetup& setup)
    : world_(world), thread_(std::make_unique<rt::PeriodicThread>(*this, setup)) {}

WorldThread::~WorldThread() {
  stop();
}

rt::SetupReport WorldThread::start(std::int64_t phaseAnchorNs) {
  return thread_->start(phaseAnchorNs);
}

void WorldThread::stop() {
  thread_->requestStop();
  thread_->join();
}

rt::TickVerdict WorldThread::tick(const rt::TickTiming& timing) noexcept {
  world_.step(timing.wakeNs);
  return rt::TickVerdict::kContinue;
}

rt::RtSetup worldSetupFor(const rt::RtSetup& loop) noexcept {
  rt::RtSetup world;
  world.periodNs = loop.periodNs;
  world.fifoPriority = loop.fifoPriority > 0 ? std::max(1, loop.fifoPriority - 10) : 0;
  world.cpu = loop.cpu;      // see the header: pauses of that CPU then delay loop and world alike
  world.lockMemory = false;  // process-wide: setupProcess did it for the loop
  world.prefaultStackBytes = loop.prefaultStackBytes;
  world.threadStackBytes = loop.threadStackBytes;
  // The world never faults: a late step only delays the drives' answers, which the loop's
  // stale-feedback monitor sees.
  world.overrunFaultAfter = 1'000'000;
  world.onFailure = rt::SetupFailurePolicy::kWarning;
  return world;
}

}  // namespace mimetic::firmware::daemon
