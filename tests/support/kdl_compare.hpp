#pragma once
// Checks our forward kinematics and Jacobians against Orocos KDL on one robot. Our side of the
// oracle: Eigen and mimetic types here, KDL only through kdl_oracle.hpp's plain data.
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "kdl_oracle.hpp"
#include "mimetic/control/robot_model.hpp"

namespace mimetic::test {

struct KdlComparison {
  double maxPoseError = 0.0;       ///< over all links: |dp| + |dR|_F
  double maxMarkerJacError = 0.0;  ///< joint columns of all marker Jacobians
  double maxFrameJacError = 0.0;   ///< 6-D joint columns of every link frame Jacobian
  int configurations = 0;
};

/// Loads the robot YAML, builds KDL from its URDF and compares at `trials` random
/// configurations and base poses.
KdlComparison compareWithKdl(const std::string& robotYaml, int trials, unsigned seed);

/// KDL joint values for our coordinates q (mimic joints get multiplier * master + offset).
std::vector<double> toKdlJoints(const RobotModel& model, const KdlOracle& kdl,
                                const Eigen::VectorXd& q);

/// Sums KDL's per-joint Jacobian columns (6 x kdl.joints(), column-major, as KdlOracle returns
/// them) into our coordinates (6 x nq).
Eigen::MatrixXd kdlColumnsToCoordinates(const RobotModel& model, const KdlOracle& kdl,
                                        std::span<const double> kdlJac);

}  // namespace mimetic::test
