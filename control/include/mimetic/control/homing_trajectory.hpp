#pragma once
// Homing: a smooth move of every joint from wherever it is to the home posture (issue 9's Homing
// state). One quintic (minimum-jerk) blend shared by all joints, so they start and arrive
// together with zero velocity and acceleration at both ends; its duration is the longest any
// joint needs to stay within `speedFraction` of its velocity limit (the quintic's peak rate is
// 15/8 of the mean rate), and at least `minSeconds`. Plain data, sized at plan(); sample() is
// real-time safe (no allocation once planned).

#include <Eigen/Core>

namespace mimetic {

struct HomingOptions {
  double speedFraction = 0.25;  ///< peak joint rate as a fraction of its velocity limit
  double minSeconds = 1.0;      ///< [s] the shortest homing move
};

class HomingTrajectory {
 public:
  /// Plans from `from` to `to` [rad], with `velocityLimit` [rad/s] per joint (entries <= 0 or
  /// non-finite are ignored). Throws std::invalid_argument for vectors of different sizes, a
  /// non-finite position or options out of range (speedFraction in (0, 1], minSeconds >= 0).
  void plan(const Eigen::VectorXd& from, const Eigen::VectorXd& to,
            const Eigen::VectorXd& velocityLimit, const HomingOptions& options = {});

  /// Positions [rad] at `t` seconds after the start into `q` (sized like the plan); holds the
  /// goal after the end. Real-time safe.
  void sample(double t, Eigen::VectorXd& q) const noexcept;
  /// Peak |rate| of joint j over the move [rad/s].
  double peakRate(int j) const noexcept;
  double duration() const noexcept { return duration_; }  ///< [s]
  bool planned() const noexcept { return from_.size() > 0; }

 private:
  Eigen::VectorXd from_, to_;
  double duration_ = 0.0;
};

}  // namespace mimetic
