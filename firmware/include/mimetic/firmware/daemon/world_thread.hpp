#pragma once
// The simulated world's own periodic thread in real-time --sim sessions: the plant emulator's
// drives and wrist sensors step every loop period, half a period out of phase with the loop, on
// the loop's CPU below the loop's priority. The tick's compute is then the firmware's alone, as
// on the robot, where the drives are hardware of their own: stepped inside the tick, the world
// took about two thirds of the tick's time. It shares the loop's CPU on purpose: a pause of that
// CPU (this VM has multi-millisecond ones) delays loop and world alike, so at most one feedback
// window goes without answers. On the other CPU, one of three 30 s test sessions ended in Fault:
// the drives' answers then hang on another CPU's scheduling, and three late steps in a row are
// the StaleFeedback fault (staleFeedbackCycles). Feedback is as fresh as
// inside the tick: the targets sent at t reach the world at t + period/2, its answers are on the
// buses for the loop's tick at t + period. Virtual-time sessions keep stepping the world inside
// the tick (lock-step, FirmwareLoop::setWorld).

#include <cstdint>
#include <memory>

#include "mimetic/firmware/daemon/firmware_loop.hpp"
#include "mimetic/firmware/rt/periodic_thread.hpp"

namespace mimetic::firmware::daemon {

class WorldThread final : public rt::TickHandler {
 public:
  /// Keeps a reference to `world` (must outlive this). `setup`: the world thread's own
  /// (worldSetupFor the loop's).
  WorldThread(WorldStep& world, const rt::RtSetup& setup);
  ~WorldThread() override;
  WorldThread(const WorldThread&) = delete;
  WorldThread& operator=(const WorldThread&) = delete;

  /// Starts stepping, on the grid phaseAnchorNs + k period when > 0 (PeriodicThread::start);
  /// a refused real-time attribute only warns (returned in the report).
  rt::SetupReport start(std::int64_t phaseAnchorNs = 0);
  /// Stops after the current step and joins.
  void stop();
  /// The world's step times (read after stop()).
  const rt::LoopStats& stats() const noexcept { return thread_->stats(); }
  /// Its periodic thread (for the CPU keeper, which shares the CPU with it).
  const rt::PeriodicThread& periodic() const noexcept { return *thread_; }
  rt::PeriodicThread& periodic() noexcept { return *thread_; }

  rt::TickVerdict tick(const rt::TickTiming& timing) noexcept override;

 private:
  WorldStep& world_;
  std::unique_ptr<rt::PeriodicThread> thread_;
};

/// The world thread's setup for a loop set up as `loop`: the same period and CPU, SCHED_FIFO
/// ten below the loop's priority (none if the loop has none), failures only warn. Process-wide
/// steps are the loop's business.
rt::RtSetup worldSetupFor(const rt::RtSetup& loop) noexcept;

}  // namespace mimetic::firmware::daemon
