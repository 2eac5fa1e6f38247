#include "mimetic/control/standing_base.hpp"

#include "mimetic/control/balancer.hpp"

namespace mimetic {

StandingBase::StandingBase(const RobotModel& robot, const Eigen::VectorXd& stance)
    : robot_(robot), kin_(robot) {
  stance_ = standingBasePose(robot, stance);
  base_ = stance_;
  inverse_ = stance_.inverse();
  legged_ = robot.legs[0].soleLink >= 0 && robot.legs[1].soleLink >= 0;
  const std::array<int, 4> tips = {robot.legs[0].soleLink, robot.legs[1].soleLink,
                                   robot.hands[0].link, robot.hands[1].link};
  chains_ = linksToTips(robot, tips);
  if (!legged_) return;
  forwardKinematics(robot, kin_, stance_, stance);
  for (std::size_t side = 0; side < 2; ++side) {
    soles_[side] = kin_.linkPose[static_cast<std::size_t>(robot.legs[side].soleLink)];
  }
}

void StandingBase::update(const Eigen::VectorXd& q) noexcept {
  forwardKinematicsLinks(robot_, kin_, Pose::identity(), q, chains_);
  if (!legged_) return;
  std::array<Pose, 2> from;
  for (std::size_t side = 0; side < 2; ++side) {
    from[side] = soles_[side] *
                 kin_.linkPose[static_cast<std::size_t>(robot_.legs[side].soleLink)].inverse();
  }
  base_.p = 0.5 * (from[0].p + from[1].p);
  base_.R = from[0].R * expSO3(0.5 * logSO3(from[0].R.transpose() * from[1].R));
  inverse_ = base_.inverse();
}

}  // namespace mimetic
