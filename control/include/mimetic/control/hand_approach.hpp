#pragma once
// Where the hand spring of sec. 5.2 pulls, tick by tick. Attaching the spring straight to the
// partner's hand would yank the robot's hand across the remaining gap at whatever speed the
// simulated dynamics allow and make the palms collide. Beyond the paper, the attachment point
// starts at the robot's hand when delta first rises and moves with the partner's hand plus a
// bounded closing speed that falls with the remaining gap (first order, gain lambda), so the
// palms meet at a relative speed of about lambda * preload. Once the palms touch, the wrist
// sensor's pressing force regulates it: the closing slows to a stop at `desiredForce` and
// reverses above it, so the robot presses as hard as asked whatever the partner does.
// Real-time safe.

#include <Eigen/Core>
#include <algorithm>

namespace mimetic {

struct HandApproachParams {
  double gain = 10.0;            ///< lambda [1/s]: closing speed = lambda * remaining gap
  double maxClosingSpeed = 1.5;  ///< [m/s] relative to the partner's hand
  double desiredForce = 15.0;    ///< [N] pressing force at which the closing stops
};

class HandApproach {
 public:
  explicit HandApproach(const HandApproachParams& params = {}) : params_(params) {}

  /// Starts at the robot's hand position `hand` [m].
  void reset(const Eigen::Vector3d& hand) noexcept {
    point_ = hand;
    velocity_.setZero();
    active_ = true;
  }
  void deactivate() noexcept { active_ = false; }
  bool active() const noexcept { return active_; }

  /// Advances towards `goal` (moving at `goalVelocity`) over dt [s], given the measured force
  /// [N] with which the palms press together (0 without contact); returns the attachment point.
  const Eigen::Vector3d& update(const Eigen::Vector3d& goal, const Eigen::Vector3d& goalVelocity,
                                double pressingForce, double dt) noexcept {
    Eigen::Vector3d closing = params_.gain * (goal - point_);
    const double speed = closing.norm();
    if (speed > params_.maxClosingSpeed) closing *= params_.maxClosingSpeed / speed;
    const double press = params_.desiredForce > 0.0
                             ? std::clamp(pressingForce / params_.desiredForce, 0.0, 2.0)
                             : 0.0;
    velocity_ = goalVelocity + (1.0 - press) * closing;
    point_ += dt * velocity_;
    return point_;
  }
  const Eigen::Vector3d& point() const noexcept { return point_; }
  const Eigen::Vector3d& velocity() const noexcept { return velocity_; }

 private:
  HandApproachParams params_;
  Eigen::Vector3d point_ = Eigen::Vector3d::Zero(), velocity_ = Eigen::Vector3d::Zero();
  bool active_ = false;
};

}  // namespace mimetic
