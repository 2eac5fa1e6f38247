#include "mimetic/control/impedance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mimetic {

BoundedSpring boundedSpring(double s0, double tauMax, double dq) noexcept {
  BoundedSpring b;
  const double x = s0 * dq / tauMax;
  const double t = std::tanh(x);
  b.torque = tauMax * t;         // (eq. 7)
  b.local = s0 * (1.0 - t * t);  // d/d dq of eq. 7
  // tanh(x)/x -> 1 at 0; its series keeps the quotient exact there.
  b.secant = std::abs(x) < 1e-6 ? s0 * (1.0 - x * x / 3.0) : b.torque / dq;
  return b;
}

const char* toString(ImpedanceStatus s) noexcept {
  switch (s) {
    case ImpedanceStatus::Ok:
      return "ok";
    case ImpedanceStatus::DeviationLimited:
      return "joint deviation at its bound";
    case ImpedanceStatus::VelocityLimited:
      return "commanded joint rate at its bound";
    case ImpedanceStatus::BadTorque:
      return "non-finite external torque ignored";
  }
  return "unknown";
}

JointImpedanceController::JointImpedanceController(const RobotModel& model, std::vector<int> joints)
    : model_(model), joints_(std::move(joints)), config_(model.impedance) {
  if (static_cast<int>(joints_.size()) > kMaxControlDofs) {
    throw std::invalid_argument("impedance: " + std::to_string(joints_.size()) +
                                " joints exceed kMaxControlDofs");
  }
  for (int j : joints_) {
    if (j < 0 || j >= model.nq()) {
      throw std::invalid_argument("impedance: coordinate index " + std::to_string(j) +
                                  " out of range");
    }
    const auto c = static_cast<std::size_t>(j);
    gains_.push_back(c < config_.joint.size() ? config_.joint[c] : JointImpedance{});
    const double v = model.coordinates[c].velocity;
    velocityLimit_.push_back(v > 0.0 ? config_.velocityLimitScale * v : 1e9);
  }
  const auto n = static_cast<Eigen::Index>(joints_.size());
  dq_.setZero(n);
  dqd_.setZero(n);
  tauK_.setZero(n);
  damping_.setZero(n);
}

void JointImpedanceController::reset() noexcept {
  dq_.setZero();
  dqd_.setZero();
  tauK_.setZero();
  damping_.setZero();
}

ImpedanceStatus JointImpedanceController::update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                 const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                                 const Eigen::Ref<const Eigen::VectorXd>& tauExt,
                                                 double dt, Eigen::Ref<Eigen::VectorXd> qc,
                                                 Eigen::Ref<Eigen::VectorXd> qcdot) noexcept {
  ImpedanceStatus status = ImpedanceStatus::Ok;
  qc = q;
  qcdot = qdot;
  bool finite = true;
  for (int j : joints_) finite = finite && std::isfinite(tauExt[j]);
  if (!finite) status = ImpedanceStatus::BadTorque;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const int j = joints_[i];
    const JointImpedance& g = gains_[i];
    const double tau = finite ? tauExt[j] : 0.0;
    const BoundedSpring spring = boundedSpring(g.stiffness, g.maxTorque, dq_(k));
    const double s = config_.damping == ImpedanceDamping::Local ? spring.local : spring.secant;
    const double d = 2.0 * config_.dampingRatio * std::sqrt(g.inertia * s);  // (eq. 8)
    // (eq. 6), semi-implicit Euler: the rate first, then the deviation with the new rate.
    const double acc = (tau - d * dqd_(k) - spring.torque) / g.inertia;
    double rate = dqd_(k) + dt * acc;
    double dev = dq_(k) + dt * rate;
    if (std::abs(dev) > config_.maxDeviation) {
      dev = std::copysign(config_.maxDeviation, dev);
      rate = 0.0;
      status = ImpedanceStatus::DeviationLimited;
    }
    // q_c = q + e: bound its rate (qdot + edot) to the joint's velocity limit.
    const double lim = velocityLimit_[i];
    const double commanded = qdot[j] + rate;
    if (std::abs(commanded) > lim) {
      const double bounded = std::copysign(lim, commanded);
      rate = bounded - qdot[j];
      dev = dq_(k) + dt * rate;
      if (status == ImpedanceStatus::Ok) status = ImpedanceStatus::VelocityLimited;
    }
    dq_(k) = dev;
    dqd_(k) = rate;
    tauK_(k) = spring.torque;
    damping_(k) = d;
    qc[j] = q[j] + dev;
    qcdot[j] = qdot[j] + rate;
  }
  return status;
}

}  // namespace mimetic
