#pragma once
// What the emulated wrist F/T sensors feel when the plant knows the robot (mimetic-plant
// --robot): the static weight of the hand beyond the sensor (mass and COG from the robot YAML),
// plus the force of a contact body the hand presses into. The contact body is a sphere fixed in
// the robot's base frame, a spring on the penetration of the palm point (the hand frame's
// origin, where the hand spring of sec. 5.2 attaches): F = k * depth along the outward normal,
// applied at the palm. Both are expressed in the sensor frame, as the sensor measures them:
// force R_s^T F, torque R_s^T ((p - o_s) x F). The robot's base is the world (fixed, upright).
//
// Construction allocates (the kinematics workspace); update() is allocation-free.

#include <Eigen/Core>
#include <array>
#include <optional>

#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/robot_model.hpp"
#include "mimetic/hal/ft/netcanoem.hpp"

namespace mimetic::plant {

/// A sphere the hand can press into, in the robot base frame.
struct ContactBody {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m]
  double radius = 0.05;                              ///< [m], > 0
  double stiffness = 2000.0;                         ///< [N/m], > 0
};

class HandContact {
 public:
  /// `robot` must outlive this. Throws std::invalid_argument when the robot has no hand or
  /// sensor frame on a side.
  explicit HandContact(const RobotModel& robot);

  /// The sensor-frame wrench (Fx Fy Fz [N], Tx Ty Tz [Nm]) of `side` at coordinates `q`, with an
  /// optional contact body. Also returns the palm's penetration depth [m] (0: no contact).
  hal::ft::Wrench sensorWrench(Side side, const Eigen::VectorXd& q,
                               const std::optional<ContactBody>& body, double* depth = nullptr);

  /// The palm point of `side` in the base frame, after the last sensorWrench() for it.
  const Eigen::Vector3d& palm(Side side) const noexcept {
    return palm_[static_cast<std::size_t>(side)];
  }

 private:
  const RobotModel& robot_;
  KinematicsData data_;
  std::array<Eigen::Vector3d, 2> palm_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

}  // namespace mimetic::plant
