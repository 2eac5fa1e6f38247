#pragma once
// Where a standing robot's base is, from its legs: the soles stay where they stood, so the leg
// joints place the base (the legs' odometry). The balancer turns and lowers the base this way
// (sec. 3.2); a robot's base estimate, or a simulated plant's base, is this.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "mimetic/control/kinematics.hpp"

namespace mimetic {

class StandingBase {
 public:
  /// Standing in `stance` (robot coordinates) at standingBasePose(). Without both sole links
  /// (Leg::soleLink) the base stays there.
  StandingBase(const RobotModel& robot, const Eigen::VectorXd& stance);

  /// The base for joints q: the mean of what each sole alone says (they agree while both soles
  /// stay put). Real-time safe.
  void update(const Eigen::VectorXd& q) noexcept;

  const Pose& pose() const noexcept { return base_; }
  const Pose& inverse() const noexcept { return inverse_; }
  /// Where it stood at the stance.
  const Pose& stance() const noexcept { return stance_; }
  /// The last update's kinematics with the base at the origin (identity): a link's world pose
  /// is pose() * that link's pose here. Only the soles' and the hands' chains are updated.
  const KinematicsData& kinematics() const noexcept { return kin_; }

 private:
  const RobotModel& robot_;
  KinematicsData kin_;
  std::vector<int> chains_;  // the links update() moves: from the base to the soles and palms
  bool legged_ = false;
  std::array<Pose, 2> soles_;  // world, right and left, at the stance
  Pose stance_, base_, inverse_;
};

}  // namespace mimetic
