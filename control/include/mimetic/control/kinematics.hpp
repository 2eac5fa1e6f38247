#pragma once
// Forward kinematics and Jacobians of a free-floating tree (paper eqs. 1-3).
//
// Generalized velocity ordering (eq. 2): nu = (qdot, xi), with xi = (v, w) the body twist
// of the base h_b. Every Jacobian has nv = nq + 6 columns in that order and maps nu to
// velocities expressed in the world frame. Mimic joints add their column, scaled by the
// multiplier, to their master coordinate.
//
// Real-time safe: after KinematicsData is constructed, no function here allocates.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "mimetic/control/robot_model.hpp"
#include "mimetic/control/se3.hpp"

namespace mimetic {

/// Workspace for one RobotModel; sized once in the constructor (not real-time safe),
/// then filled in place by the functions below.
struct KinematicsData {
  explicit KinematicsData(const RobotModel& model);

  std::vector<Pose> linkPose;                     ///< world pose of every link frame
  std::vector<Eigen::Vector3d> jointAxisWorld;    ///< world axis of each link's parent joint
  Eigen::Matrix3Xd markerPosition;                ///< r_i(q, h_b), one column per marker [m]
  Eigen::MatrixXd markerJacobian;                 ///< J_i stacked: rows 3i..3i+2, nv columns
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< centre of gravity, world [m]
  Eigen::Matrix3Xd comJacobian;                   ///< 3 x nv

  // Scratch of the centre-of-mass pass (subtree mass and first moment, world).
  std::vector<double> subtreeMass;
  std::vector<Eigen::Vector3d> subtreeMoment;

  // Scratch of the wrench pass (clearLinkWrenches .. linkWrenchesToGeneralized): the force and
  // its moment about the world origin applied to each link, then to each link's subtree.
  std::vector<Eigen::Vector3d> linkForce;
  std::vector<Eigen::Vector3d> linkMoment;
};

/// Poses of all links for base pose h_b and coordinates q (size nq). Must be called
/// before any other function below for the same configuration.
void forwardKinematics(const RobotModel& model, KinematicsData& data, const Pose& base,
                       const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

/// forwardKinematics for the links `links` only, given parent-first, each link's parent either
/// listed before it or already up to date in `data` (link 0 is set to `base`): e.g. the chain
/// from the base to a sole, for an inverse kinematics step that moves nothing else. The same
/// arithmetic per link as forwardKinematics, so the poses are bit-identical. Real-time safe.
void forwardKinematicsLinks(const RobotModel& model, KinematicsData& data, const Pose& base,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            std::span<const int> links) noexcept;

/// The links forwardKinematicsLinks updates for the poses and frame Jacobians of `tips`: each
/// tip and its ancestors, parent-first, once each (link 0, the base, left out). Built at
/// configure time, for a tick that needs a few frames (the wrist sensors, the palms, the soles)
/// and not the whole robot.
std::vector<int> linksToTips(const RobotModel& model, std::span<const int> tips);

/// World position of a point given in a link's frame (after forwardKinematics).
Eigen::Vector3d pointPosition(const KinematicsData& data, int link,
                              const Eigen::Vector3d& offset) noexcept;

/// Fills data.markerPosition (after forwardKinematics).
void computeMarkerPositions(const RobotModel& model, KinematicsData& data) noexcept;

/// Fills data.markerPosition and data.markerJacobian (after forwardKinematics).
void computeMarkerJacobians(const RobotModel& model, KinematicsData& data) noexcept;

/// 3 x nv Jacobian of a point rigidly attached to `link`, given in world coordinates.
void pointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   const Eigen::Vector3d& pointWorld, Eigen::Ref<Eigen::MatrixXd> J) noexcept;

/// 6 x nv Jacobian of a link frame: rows 0-2 the world velocity of the frame origin,
/// rows 3-5 the world angular velocity. Its transpose maps a wrench (f, n) applied at the
/// frame origin, in world coordinates, to generalized forces (tau, f_base) of eq. 3.
void frameJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   Eigen::Ref<Eigen::MatrixXd> J) noexcept;

/// sum_i J_i^T f_i for forces f_i (world) at world points r_i on links l_i, without forming any
/// J_i: clearLinkWrenches, addPointForce for each force, then linkWrenchesToGeneralized, which
/// passes the links' wrenches down the tree to the root once. Joint j gets a_j . (N - o_j x F)
/// of the wrench (F, N about the origin) of its subtree, the base (R^T F, R^T (N - p_b x F)).
/// For the marker springs of eq. 3 this reads and writes a few hundred bytes where the stacked
/// marker Jacobian is 3 x markers x nv doubles (29 KB for the default robot). Real-time safe.
void clearLinkWrenches(KinematicsData& data) noexcept;
inline void addPointForce(KinematicsData& data, int link, const Eigen::Vector3d& point,
                          const Eigen::Vector3d& force) noexcept {
  const auto l = static_cast<std::size_t>(link);
  data.linkForce[l] += force;
  data.linkMoment[l] += point.cross(force);
}
/// Writes all nv entries of `out` (after forwardKinematics); the link wrenches are consumed.
void linkWrenchesToGeneralized(const RobotModel& model, KinematicsData& data,
                               Eigen::Ref<Eigen::VectorXd> out) noexcept;

/// Centre of gravity (data.com) and, if asked, its Jacobian (data.comJacobian).
void computeCenterOfMass(const RobotModel& model, KinematicsData& data, bool withJacobian) noexcept;

}  // namespace mimetic
