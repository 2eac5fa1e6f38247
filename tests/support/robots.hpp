#pragma once
// Robots used across tests: the mini robot (written to scratch) and the default robot.
#include <random>
#include <string>

#include <Eigen/Core>

#include "mimetic/control/robot_model.hpp"
#include "mimetic/control/se3.hpp"

namespace mimetic::test {

/// The control period the controllers are tested at: the firmware loop's 2 ms [s].
inline constexpr double kDt = 0.002;

/// Path of the mini robot's YAML (written once per process).
std::string miniRobotYaml();

/// Path of config/robots/default.yaml in the source tree.
std::string defaultRobotYaml();

/// The default robot, loaded once per process.
const RobotModel& defaultRobot();

/// A configuration inside the joint limits (continuous joints in [-pi, pi]).
Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng);

/// A random base pose: position within 1 m, any orientation.
Pose randomBasePose(std::mt19937& rng);

}  // namespace mimetic::test
