#include "mimetic/control/contact_motion.hpp"

namespace mimetic {

namespace {

/// The partner's wrist marker `wrist` turned half a turn about the axis through `contact` along
/// the unit finger direction `fingers`: R v = 2 (f.v) f - v for v = wrist - contact. Two right
/// hands meet palm to palm when one is the other so turned (palms opposite, fingers alike).
Eigen::Vector3d palmToPalmWrist(const Eigen::Vector3d& wrist, const Eigen::Vector3d& fingers,
                                const Eigen::Vector3d& contact) {
  const Eigen::Vector3d v = wrist - contact;
  return contact + 2.0 * fingers.dot(v) * fingers - v;
}

}  // namespace

ContactMotionController::ContactMotionController(const RobotModel& robot,
                                                 const ContactMotionParams& params)
    : robot_(robot),
      params_(params),
      markers_(robot, params.control),
      impedance_(robot, robot.upperBody),
      estimator_(robot, params.externalTorque),
      kin_(robot),
      approach_{HandApproach(params.approach), HandApproach(params.approach)},
      approachSide_{-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()},
      qc_(Eigen::VectorXd::Zero(robot.nq())),
      qcdot_(Eigen::VectorXd::Zero(robot.nq())),
      tau_(Eigen::VectorXd::Zero(robot.nq())) {
  const std::array<int, 2> palms = {robot.hands[0].link, robot.hands[1].link};
  handChains_ = linksToTips(robot, palms);
}

void ContactMotionController::reset(const Eigen::VectorXd& q, const Pose& base) noexcept {
  markers_.reset(q, base);
  impedance_.reset();
  estimator_.reset();
  for (HandApproach& a : approach_) a.deactivate();
  hands_ = {};
  delta_ = {0.0, 0.0};
  qc_ = q;
  qcdot_.setZero();
  tau_.setZero();
}

PartnerHand ContactMotionController::partnerSeenByTheVirtualRobot(
    const PartnerHand& p, const ContactInputs& in) const noexcept {
  if (!in.haveRealBase || !p.valid) return p;
  const Pose toVirtual = markers_.state().base * in.realBase.inverse();
  PartnerHand seen = p;
  seen.palm = toVirtual * p.palm;
  seen.velocity = toVirtual.R * p.velocity;
  seen.wristA = toVirtual * p.wristA;
  seen.wristB = toVirtual * p.wristB;
  return seen;
}

void ContactMotionController::reshapeHand(Side side, const ContactInputs& in, double dt) noexcept {
  const auto k = static_cast<std::size_t>(side);
  const PartnerHand p = partnerSeenByTheVirtualRobot(in.partner[k], in);
  HandSpringCommand& h = hands_[k];
  h = {};
  const double delta = in.reshape && p.valid
                           ? handSpringWeight(in.expectedDistance[k], params_.dMin, params_.dFree)
                           : 0.0;
  delta_[k] = delta;
  h.delta = delta;
  h.valid = p.valid;
  if (!p.valid) {
    approach_[k].deactivate();
    return;
  }
  if (in.reshape && params_.approachGuard) {
    // The hand closes on the partner's palm no faster than the guard allows down to the stop
    // distance: the goal's (preload into the palm) at delta = 1, `releaseClearance` outside the
    // palm at delta = 0, so it also backs away from a hand that sweeps into it afterwards.
    h.guard = true;
    h.partner = p.palm;
    h.partnerVelocity = p.velocity;
    h.stopDistance =
        params_.contactRadius - delta * params_.preload + (1.0 - delta) * params_.releaseClearance;
  }
  if (delta <= 0.0) {
    approach_[k].deactivate();
    return;
  }
  // The goal: the palm pressed `preload` into the partner's, from the side the robot's hand
  // (q_c) was on when the spring engaged; fixed for the approach so the spring never pulls the
  // hand around or through the partner's palm.
  const Hand& hand = robot_.hands[k];
  const Eigen::Vector3d palm = kin_.linkPose[static_cast<std::size_t>(hand.link)].p;
  if (!approach_[k].active()) {
    approach_[k].reset(palm);
    const Eigen::Vector3d from = palm - p.palm;
    approachSide_[k] = from.norm() > 1e-6 ? Eigen::Vector3d(from.normalized())
                                          : Eigen::Vector3d(-Eigen::Vector3d::UnitX());
  }
  const Eigen::Vector3d goal =
      p.palm + (params_.contactRadius - params_.preload) * approachSide_[k];
  // How hard the palms press, from the wrist sensor (the last tick's estimate).
  const double pressing =
      std::max(0.0, estimator_.externalWrench(side).head<3>().dot(approachSide_[k]));
  h.target = approach_[k].update(goal, p.velocity, pressing, dt);
  h.targetVelocity = approach_[k].velocity();
  if (params_.wristSpring) {
    const Eigen::Vector3d fingers = p.palm - 0.5 * (p.wristA + p.wristB);
    if (fingers.norm() > 1e-6) {
      h.wristValid = true;
      h.wristTarget = palmToPalmWrist(p.wristA, fingers.normalized(),
                                      p.palm + 0.5 * params_.contactRadius * approachSide_[k]);
    }
  }
}

ControlStatus ContactMotionController::step(const Eigen::Ref<const Eigen::Matrix3Xd>& targets,
                                            std::span<const std::uint8_t> visible,
                                            const ContactInputs& in, double dt) noexcept {
  // Where the real base is known, the simulated one stays near it (keepBaseNear).
  if (in.haveRealBase) {
    markers_.keepBaseNear(in.realBase.p,
                          Eigen::Vector3d(params_.baseReachHorizontal, params_.baseReachHorizontal,
                                          params_.baseReachVertical));
  }
  // The touching robot is q_c at the marker controller's base.
  forwardKinematicsLinks(robot_, kin_, markers_.state().base, qc_, handChains_);
  reshapeHand(Side::Right, in, dt);
  reshapeHand(Side::Left, in, dt);
  const ControlStatus status = markers_.update(targets, visible, dt, hands_);
  const MarkerControlState& s = markers_.state();
  estimator_.update(in.measured, qc_, s.base, dt, tau_);  // (sec. 5.1)
  if (in.compliant) {
    impedance_.update(s.q, s.qdot, tau_, dt, qc_, qcdot_);  // (eqs. 6-8)
  } else {
    impedance_.reset();  // no deviation kept: a later compliant tick starts from q_c = q
    qc_ = s.q;
    qcdot_ = s.qdot;
  }
  return status;
}

}  // namespace mimetic
