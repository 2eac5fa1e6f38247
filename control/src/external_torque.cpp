#include "mimetic/control/external_torque.hpp"

#include <cmath>

namespace mimetic {

const char* toString(ExternalTorqueStatus s) noexcept {
  switch (s) {
    case ExternalTorqueStatus::Ok:
      return "ok";
    case ExternalTorqueStatus::RejectedRight:
      return "right wrist sensor reading not finite: last value decaying";
    case ExternalTorqueStatus::RejectedLeft:
      return "left wrist sensor reading not finite: last value decaying";
    case ExternalTorqueStatus::RejectedBoth:
      return "both wrist sensor readings not finite: last values decaying";
  }
  return "unknown";
}

ExternalTorqueEstimator::ExternalTorqueEstimator(const RobotModel& model,
                                                 const ExternalTorqueParams& params)
    : model_(model), params_(params), kin_(model), J_(6, model.nv()) {
  const std::array<int, 2> sensors = {model.hands[0].sensorLink, model.hands[1].sensorLink};
  sensorChains_ = linksToTips(model, sensors);
  reset();
}

void ExternalTorqueEstimator::reset() noexcept {
  for (auto& w : external_) w.setZero();
  for (auto& c : cogPrev_) c.setZero();
  for (auto& c : cogPrev2_) c.setZero();
  history_ = 0;
}

WristWrench ExternalTorqueEstimator::gravityLoad(Side side, const Eigen::VectorXd& q,
                                                 const Pose& base) {
  forwardKinematics(model_, kin_, base, q);
  const Hand& hand = model_.hands[static_cast<std::size_t>(side)];
  const Pose& sensor = kin_.linkPose[static_cast<std::size_t>(hand.sensorLink)];
  WristWrench w;
  w.force = hand.massBeyondSensor * (sensor.R.transpose() * params_.gravity);
  w.torque = hand.cogBeyondSensor.cross(w.force);
  return w;
}

void ExternalTorqueEstimator::setBias(Side side, const WristWrench& measured,
                                      const Eigen::VectorXd& q, const Pose& base) {
  const WristWrench g = gravityLoad(side, q, base);
  bias_[static_cast<std::size_t>(side)] = {measured.force - g.force, measured.torque - g.torque};
}

ExternalTorqueStatus ExternalTorqueEstimator::update(const std::array<WristWrench, 2>& measured,
                                                     const Eigen::VectorXd& qc, const Pose& base,
                                                     double dt,
                                                     Eigen::Ref<Eigen::VectorXd> tauExt) noexcept {
  // The sensor frames and their Jacobians need their chains alone.
  forwardKinematicsLinks(model_, kin_, base, qc, sensorChains_);
  tauExt.setZero();
  bool rejected[2] = {false, false};
  const double decay = std::exp(-dt / params_.rejectDecayTime);
  for (int s = 0; s < 2; ++s) {
    const auto si = static_cast<std::size_t>(s);
    const Hand& hand = model_.hands[si];
    const Pose& sensor = kin_.linkPose[static_cast<std::size_t>(hand.sensorLink)];
    const Eigen::Vector3d cog = sensor * hand.cogBeyondSensor;
    // Load of the hand on the sensor: m g, minus m a when the hand accelerates (point mass).
    Eigen::Vector3d load = hand.massBeyondSensor * params_.gravity;
    if (params_.compensateInertia && history_ >= 2 && dt > 0.0) {
      const Eigen::Vector3d accel = (cog - 2.0 * cogPrev_[si] + cogPrev2_[si]) / (dt * dt);
      load -= hand.massBeyondSensor * accel;
    }
    cogPrev2_[si] = cogPrev_[si];
    cogPrev_[si] = cog;
    const WristWrench& m = measured[si];
    if (!m.force.allFinite() || !m.torque.allFinite()) {
      rejected[s] = true;
      external_[si] *= decay;
    } else {
      const Eigen::Vector3d fs = m.force - bias_[si].force - sensor.R.transpose() * load;
      const Eigen::Vector3d ns =
          m.torque - bias_[si].torque - hand.cogBeyondSensor.cross(sensor.R.transpose() * load);
      external_[si].head<3>() = sensor.R * fs;  // world, at the sensor origin
      external_[si].tail<3>() = sensor.R * ns;
    }
    frameJacobian(model_, kin_, hand.sensorLink, J_);
    tauExt.noalias() += J_.leftCols(model_.nq()).transpose() * external_[si];
  }
  if (history_ < 2) ++history_;
  if (rejected[0] && rejected[1]) return ExternalTorqueStatus::RejectedBoth;
  if (rejected[0]) return ExternalTorqueStatus::RejectedRight;
  if (rejected[1]) return ExternalTorqueStatus::RejectedLeft;
  return ExternalTorqueStatus::Ok;
}

}  // namespace mimetic
