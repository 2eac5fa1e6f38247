#pragma once
// External joint torques from the wrist force/torque sensors (sec. 5.1): the measured wrenches
// minus the sensor bias and the static gravity of what hangs beyond each sensor (hand mass and
// COG from the robot YAML), mapped through the transposed sensor-frame Jacobians at the
// commanded posture q_c: tau_ext = J_r(q_c)^T F_r + J_l(q_c)^T F_l. The paper neglects the
// hand's inertial forces; here they can be compensated as well (switchable): the hand is taken as
// a point mass at its COG whose acceleration follows from the commanded motion.
//
// A non-finite measurement is rejected: the previous valid external wrench decays to zero with a
// time constant, and the status says so. Real-time safe after construction.

#include <array>
#include <cstdint>
#include <vector>

#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/robot_model.hpp"
#include "mimetic/control/se3.hpp"

namespace mimetic {

/// One sensor reading in the sensor frame: force [N] and torque about its origin [Nm], the
/// wrench the hand side exerts on the sensor.
struct WristWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

struct ExternalTorqueParams {
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  ///< world [m/s^2]
  bool compensateInertia = false;  ///< remove m * a of the hand (beyond the paper)
  double rejectDecayTime = 0.05;   ///< [s] decay of the last valid wrench after a bad reading
};

enum class ExternalTorqueStatus : std::uint8_t {
  Ok,
  RejectedRight,  ///< the right sensor's reading was not finite; its last value decays
  RejectedLeft,
  RejectedBoth,
};
const char* toString(ExternalTorqueStatus s) noexcept;

class ExternalTorqueEstimator {
 public:
  ExternalTorqueEstimator(const RobotModel& model, const ExternalTorqueParams& params);

  /// The static load of the hand at configuration (q, base), in the sensor frame: what an
  /// unloaded sensor with zero bias reads. Not real-time safe (runs kinematics on its own data).
  WristWrench gravityLoad(Side side, const Eigen::VectorXd& q, const Pose& base);

  /// Tare: with nothing touching the hand, `measured` minus the gravity load is the bias.
  void setBias(Side side, const WristWrench& measured, const Eigen::VectorXd& q, const Pose& base);
  const WristWrench& bias(Side side) const noexcept {
    return bias_[static_cast<std::size_t>(side)];
  }

  /// Resets the history (inertial compensation, rejected-value decay). Real-time safe.
  void reset() noexcept;

  /// One tick at the commanded posture (qc, base): writes tau_ext (nq entries; joints outside
  /// the sensors' chains get 0) [Nm]. Real-time safe.
  ExternalTorqueStatus update(const std::array<WristWrench, 2>& measured, const Eigen::VectorXd& qc,
                              const Pose& base, double dt,
                              Eigen::Ref<Eigen::VectorXd> tauExt) noexcept;

  /// The external wrench of the last update at each sensor origin, world frame: (f, n).
  const Vector6d& externalWrench(Side side) const noexcept {
    return external_[static_cast<std::size_t>(side)];
  }

 private:
  const RobotModel& model_;
  ExternalTorqueParams params_;
  KinematicsData kin_;             // the sensors' chains only (sensorChains_)
  std::vector<int> sensorChains_;  // the links from the base to both wrist sensors
  Eigen::MatrixXd J_;              // 6 x nv
  std::array<WristWrench, 2> bias_{};
  std::array<Vector6d, 2> external_{};
  std::array<Eigen::Vector3d, 2> cogPrev_{}, cogPrev2_{};
  int history_ = 0;
};

}  // namespace mimetic
