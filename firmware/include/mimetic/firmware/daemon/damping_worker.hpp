#pragma once
// The lower-priority 50 ms thread (design card): the damping of the marker controller by double
// diagonalization (sec. 3.1) at the posture the loop last handed over, handed back through a
// lock-free mailbox. The loop keeps the last valid D and flags a stale one (monitors).

#include <atomic>
#include <cstdint>
#include <thread>

#include "mimetic/control/marker_damping.hpp"
#include "mimetic/firmware/daemon/messages.hpp"
#include "mimetic/firmware/rt/latest_value.hpp"

namespace mimetic::firmware::daemon {

class DampingWorker {
 public:
  /// `controller` gives the columns and inertia (fixed at its construction). Not RT.
  DampingWorker(const MarkerController& controller, rt::LatestValue<DampingRequest>& requests,
                rt::LatestValue<DampingResult>& results, double periodS = 0.05, double zeta = 0.7,
                double floorOmega = 3.0);
  ~DampingWorker();
  DampingWorker(const DampingWorker&) = delete;
  DampingWorker& operator=(const DampingWorker&) = delete;

  void start();
  void stop();
  /// One design from the newest request, if there is a new one (the thread's body). Returns
  /// whether a result was published.
  bool designOnce();
  std::uint64_t designs() const noexcept { return designs_.load(std::memory_order_relaxed); }
  /// The damping ratio of the newest design (the request's, else the constructor's).
  double lastZeta() const noexcept { return lastZeta_.load(std::memory_order_relaxed); }

 private:
  MarkerDampingDesign design_;
  rt::LatestValue<DampingRequest>& requests_;
  rt::LatestValue<DampingResult>& results_;
  double periodS_, zeta_, floorOmega_;
  std::uint64_t seen_ = 0;
  DampingRequest request_;
  DampingResult result_;
  DampingMatrix matrix_;
  Eigen::VectorXd q_;
  std::atomic<std::uint64_t> designs_{0};
  std::atomic<double> lastZeta_{0.0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace mimetic::firmware::daemon
