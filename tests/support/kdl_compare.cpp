#include "kdl_compare.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>

#include "mimetic/control/kinematics.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "robots.hpp"

namespace mimetic::test {

namespace {
Pose toPose(const KdlFrame& f) {
  Pose out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.R(i, j) = f.R[static_cast<std::size_t>(3 * i + j)];
    out.p[i] = f.p[static_cast<std::size_t>(i)];
  }
  return out;
}
}  // namespace

std::vector<double> toKdlJoints(const RobotModel& model, const KdlOracle& kdl,
                                const Eigen::VectorXd& q) {
  std::vector<double> out(kdl.joints(), 0.0);
  for (const Link& link : model.links) {
    if (link.coordinate < 0) continue;
    out[kdl.jointIndex(link.jointName)] = link.multiplier * q[link.coordinate] + link.offset;
  }
  return out;
}

Eigen::MatrixXd kdlColumnsToCoordinates(const RobotModel& model, const KdlOracle& kdl,
                                        std::span<const double> kdlJac) {
  const auto cols = static_cast<Eigen::Index>(kdl.joints());
  if (kdlJac.size() != static_cast<std::size_t>(6 * cols)) {
    throw std::invalid_argument("kdlColumnsToCoordinates: not a 6 x joints() Jacobian");
  }
  // Unaligned map (Eigen::Map's default): the storage is KDL's, 16-byte aligned only.
  const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> J(kdlJac.data(), 6, cols);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(6, model.nq());
  for (const Link& link : model.links) {
    if (link.coordinate < 0) continue;
    out.col(link.coordinate) +=
        link.multiplier * J.col(static_cast<Eigen::Index>(kdl.jointIndex(link.jointName)));
  }
  return out;
}

KdlComparison compareWithKdl(const std::string& robotYaml, int trials, unsigned seed) {
  const RobotModel m = loadRobot(robotYaml);
  KdlOracle kdl(m.urdfFile);
  KinematicsData data(m);
  Eigen::MatrixXd frameJ(6, m.nv());
  std::mt19937 rng(seed);
  KdlComparison out;

  for (int trial = 0; trial < trials; ++trial) {
    const Pose base = randomBasePose(rng);
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    kdl.setJoints(toKdlJoints(m, kdl, q));
    forwardKinematics(m, data, base, q);
    computeMarkerJacobians(m, data);

    for (std::size_t i = 1; i < m.links.size(); ++i) {
      const Pose expected = base * toPose(kdl.pose(m.links[i].name));
      out.maxPoseError = std::max(out.maxPoseError, (expected.p - data.linkPose[i].p).norm() +
                                                        (expected.R - data.linkPose[i].R).norm());
      // Frame Jacobian: KDL's reference point is the segment origin, expressed in the root.
      Eigen::MatrixXd kj = kdlColumnsToCoordinates(m, kdl, kdl.jacobian(m.links[i].name));
      kj.topRows<3>() = base.R * kj.topRows<3>();
      kj.bottomRows<3>() = base.R * kj.bottomRows<3>();
      frameJacobian(m, data, static_cast<int>(i), frameJ);
      out.maxFrameJacError =
          std::max(out.maxFrameJacError, (kj - frameJ.leftCols(m.nq())).cwiseAbs().maxCoeff());
    }

    for (std::size_t k = 0; k < m.markers.size(); ++k) {
      const MarkerPoint& mk = m.markers[k];
      const std::string& link = m.links[static_cast<std::size_t>(mk.link)].name;
      if (mk.link == 0) continue;  // a marker on the base has no joint columns
      const Eigen::MatrixXd kj = kdlColumnsToCoordinates(
          m, kdl, kdl.pointJacobian(link, {mk.offset.x(), mk.offset.y(), mk.offset.z()}));
      const Eigen::MatrixXd expected = base.R * kj.topRows<3>();
      const auto rows = data.markerJacobian.block(3 * static_cast<Eigen::Index>(k), 0, 3, m.nq());
      out.maxMarkerJacError =
          std::max(out.maxMarkerJacError, (expected - rows).cwiseAbs().maxCoeff());
    }
    ++out.configurations;
  }
  return out;
}

}  // namespace mimetic::test
