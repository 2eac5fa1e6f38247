#include "mimetic/firmware/daemon/damping_worker.hpp"

#include <chrono>
#include <span>

namespace mimetic::firmware::daemon {

DampingWorker::DampingWorker(const MarkerController& controller,
                             rt::LatestValue<DampingRequest>& requests,
                             rt::LatestValue<DampingResult>& results, double periodS, double zeta,
                             double floorOmega)
    : design_(controller),
      requests_(requests),
      results_(results),
      periodS_(periodS),
      zeta_(zeta),
      floorOmega_(floorOmega),
      q_(Eigen::VectorXd::Zero(controller.model().nq())) {}

DampingWorker::~DampingWorker() {
  stop();
}

bool DampingWorker::designOnce() {
  std::uint64_t seq = seen_;
  if (!requests_.readLatest(request_, seq) || seq == seen_) return false;
  seen_ = seq;
  for (int j = 0; j < request_.nq && j < q_.size(); ++j)
    q_[j] = request_.q[static_cast<std::size_t>(j)];
  Pose base;
  base.p = Eigen::Map<const Eigen::Vector3d>(request_.baseP.data());
  base.R = Eigen::Map<const Eigen::Matrix3d>(request_.baseR.data());
  const std::span<const std::uint8_t> visible(request_.visible.data(),
                                              static_cast<std::size_t>(request_.markers));
  // The loop's damping ratio (the operator's gain) when it sends one, else the configured one.
  const double zeta = request_.zeta > 0.0 ? request_.zeta : zeta_;
  lastZeta_.store(zeta, std::memory_order_relaxed);
  if (!design_.design(q_, base, visible, zeta, floorOmega_, request_.stamp, matrix_)) return false;
  result_.stamp = request_.stamp;
  result_.n = static_cast<int>(matrix_.D.rows());
  Eigen::Map<Eigen::MatrixXd>(result_.D.data(), result_.n, result_.n) = matrix_.D;
  results_.publish(result_);
  designs_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void DampingWorker::start() {
  running_ = true;
  thread_ = std::thread([this] {
    auto next = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(periodS_));
    while (running_.load(std::memory_order_relaxed)) {
      designOnce();
      next += period;
      std::this_thread::sleep_until(next);
    }
  });
}

void DampingWorker::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

}  // namespace mimetic::firmware::daemon
