#include "mimetic/control/marker_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mimetic {

const char* toString(ControlStatus s) noexcept {
  switch (s) {
    case ControlStatus::Ok:
      return "ok";
    case ControlStatus::NoMarkers:
      return "no visible marker (holding)";
    case ControlStatus::VelocityLimited:
      return "velocity limited";
    case ControlStatus::BadTarget:
      return "non-finite marker target ignored";
  }
  return "unknown";
}

void markerStiffness(const RobotModel& model, const KinematicsData& kin,
                     std::span<const int> columns, std::span<const std::uint8_t> visible,
                     ControlMatrix& K) noexcept {
  const auto n = static_cast<Eigen::Index>(columns.size());
  K.setZero(n, n);
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxControlDofs> J(3, n);
  for (std::size_t i = 0; i < model.markers.size(); ++i) {
    if (i >= visible.size() || visible[i] == 0) continue;
    const auto row = 3 * static_cast<Eigen::Index>(i);
    for (Eigen::Index c = 0; c < n; ++c)
      J.col(c) = kin.markerJacobian.block<3, 1>(row, columns[static_cast<std::size_t>(c)]);
    K.noalias() += model.markers[i].stiffness * J.transpose() * J;
  }
}

MarkerController::MarkerController(const RobotModel& model, const MarkerControllerParams& params)
    : model_(model), params_(params), kin_(model) {
  columns_ = model.upperBody;
  upper_ = static_cast<int>(columns_.size());
  for (int j = 0; j < 6; ++j) columns_.push_back(model.nq() + j);
  if (dofs() > kMaxControlDofs) {
    throw std::invalid_argument("marker control of '" + model.name + "' needs " +
                                std::to_string(dofs()) + " coordinates; at most " +
                                std::to_string(kMaxControlDofs));
  }
  const Eigen::Index n = dofs();
  mass_.resize(n);
  for (int c = 0; c < upper_; ++c)
    mass_(c) = model.inertia.joint[columns_[static_cast<std::size_t>(c)]];
  mass_.segment(upper_, 3).setConstant(model.inertia.baseLinear);
  mass_.segment(upper_ + 3, 3).setConstant(model.inertia.baseAngular);
  nu_.setZero(n);
  force_.setZero(n);

  // Home: the robot's home posture moved inside the free range, where the repulsion is silent.
  Eigen::VectorXd home = model.homePosture();
  for (int c : model.upperBody) {
    const Coordinate& co = model.coordinates[static_cast<std::size_t>(c)];
    const double d = model.jointLimitSafetyDistance;
    if (std::isfinite(co.lower)) home[c] = std::clamp(home[c], co.lower + d, co.upper - d);
  }
  reset(home, Pose::identity());

  // Stiffness of the springs at home with every marker visible sets the limit stiffness
  // ("considerably higher than the joint's diagonal element of K") and the first D.
  forwardKinematics(model, kin_, state_.base, state_.q);
  computeMarkerJacobians(model, kin_);
  ControlMatrix K;
  const std::vector<std::uint8_t> all(model.markers.size(), 1);
  markerStiffness(model, kin_, columns_, all, K);
  // A bandwidth makes the inertia follow the stiffness (M_ii = K_ii / w^2), so that no
  // coordinate lags: a wrist moved by one marker is as quick as the waist moved by twenty.
  // K_ii changes with the posture (a shoulder's twist stiffness grows tenfold when the elbow
  // bends), so the largest K_ii over sampled postures is used: then no coordinate is ever
  // faster than the bandwidth, and the 2 ms step stays stable.
  if (model.inertia.bandwidth > 0.0) {
    const double w2 = model.inertia.bandwidth * model.inertia.bandwidth;
    ControlVector kMax = K.diagonal();
    std::uint32_t seed = 12345u;  // a fixed sequence: the same robot gets the same M every run
    auto uniform = [&seed]() {
      seed = seed * 1664525u + 1013904223u;
      return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24);
    };
    Eigen::VectorXd sample = home;
    ControlMatrix Ks;
    for (int trial = 0; trial < 64; ++trial) {
      for (int j : model.upperBody) {
        const Coordinate& co = model.coordinates[static_cast<std::size_t>(j)];
        if (!std::isfinite(co.lower)) continue;
        const double d = model.jointLimitSafetyDistance;
        sample[j] = co.lower + d + (co.upper - co.lower - 2 * d) * uniform();
      }
      forwardKinematics(model, kin_, state_.base, sample);
      computeMarkerJacobians(model, kin_);
      markerStiffness(model, kin_, columns_, all, Ks);
      kMax = kMax.cwiseMax(Ks.diagonal());
    }
    for (Eigen::Index c = 0; c < n; ++c) mass_(c) = std::max(mass_(c), kMax(c) / w2);
  }
  for (int c = 0; c < upper_; ++c) {
    const Coordinate& co =
        model.coordinates[static_cast<std::size_t>(columns_[static_cast<std::size_t>(c)])];
    JointLimitRepulsion lim;
    lim.lower = std::isfinite(co.lower) ? co.lower : -1e9;
    lim.upper = std::isfinite(co.upper) ? co.upper : 1e9;
    lim.delta = model.jointLimitSafetyDistance;
    lim.stiffness = std::max(params.minLimitStiffness, params.limitStiffnessFactor * K(c, c));
    lim.zeta = params.limitZeta;
    limits_.push_back(lim);
    velocityLimit_.push_back(co.velocity > 0.0 ? params.velocityLimitScale * co.velocity : 1e9);
  }
  handOf_.assign(model.markers.size(), -1);
  for (int side = 0; side < 2; ++side) {
    for (int m : model.hands[static_cast<std::size_t>(side)].handMarkers)
      handOf_[static_cast<std::size_t>(m)] = side;
  }
  setHandSpringStiffness(params.handSpringStiffness);
  handJ_.setZero(6, model.nv());
  generalized_.setZero(model.nv());
  DampingDesigner designer;
  if (!designer.design(K, mass_, params.dampingRatio, params.floorOmega, damping_)) {
    throw std::invalid_argument("damping design failed at the home posture of '" + model.name +
                                "'");
  }
}

void MarkerController::setHandSpringStiffness(double k) noexcept {
  params_.handSpringStiffness = k;
  for (int side = 0; side < 2; ++side) {
    double sum = 0.0;
    for (int m : model_.hands[static_cast<std::size_t>(side)].handMarkers)
      sum += model_.markers[static_cast<std::size_t>(m)].stiffness;
    handStiffness_[static_cast<std::size_t>(side)] = k > 0.0 ? k : sum;
  }
}

void MarkerController::reset(const Eigen::VectorXd& q, const Pose& base) noexcept {
  state_.q = q;
  state_.qdot = Eigen::VectorXd::Zero(q.size());
  state_.base = base;
  state_.xi.setZero();
  nu_.setZero(dofs());
}

bool MarkerController::setDamping(const DampingMatrix& d) noexcept {
  if (!d.valid || d.D.rows() != dofs() || d.D.cols() != dofs() || !d.D.allFinite()) return false;
  damping_ = d;
  return true;
}

double handSpringWeight(double expectedDistance, double dMin, double dFree) noexcept {
  if (!(expectedDistance >= dMin)) return expectedDistance < dMin ? 1.0 : 0.0;  // NaN: off
  if (expectedDistance > dFree) return 0.0;
  return 1.0 - (expectedDistance - dMin) / (dFree - dMin);
}

ControlStatus MarkerController::update(const Eigen::Ref<const Eigen::Matrix3Xd>& targets,
                                       std::span<const std::uint8_t> visible, double dt) noexcept {
  return update(targets, visible, dt, {});
}

ControlStatus MarkerController::update(const Eigen::Ref<const Eigen::Matrix3Xd>& targets,
                                       std::span<const std::uint8_t> visible, double dt,
                                       std::span<const HandSpringCommand> hands) noexcept {
  ControlStatus status = ControlStatus::Ok;
  forwardKinematics(model_, kin_, state_.base, state_.q);
  // The springs' sum J_i^T f_i goes through the link wrenches: no marker Jacobian is formed.
  computeMarkerPositions(model_, kin_);
  clearLinkWrenches(kin_);

  // Which hands are reshaped this tick (sec. 5.2); their markers' springs become one wrench.
  std::array<bool, 2> reshaped{};
  std::array<Eigen::Vector3d, 2> handTorque{}, hinge{};
  for (std::size_t side = 0; side < 2; ++side) {
    reshaped[side] = side < hands.size() && hands[side].valid && hands[side].delta > 0.0 &&
                     hands[side].target.allFinite();
    handTorque[side].setZero();
    hinge[side] =
        kin_.linkPose[static_cast<std::size_t>(model_.hands[side].link)].p;  // hinge point
  }

  // (eq. 3) spring forces of the visible markers.
  const Eigen::Index n = dofs();
  int springs = 0;
  for (std::size_t i = 0; i < model_.markers.size(); ++i) {
    if (i >= visible.size() || visible[i] == 0 || static_cast<Eigen::Index>(i) >= targets.cols())
      continue;
    const Eigen::Vector3d target = targets.col(static_cast<Eigen::Index>(i));
    if (!target.allFinite()) {
      status = ControlStatus::BadTarget;
      continue;
    }
    const Eigen::Vector3d point = kin_.markerPosition.col(static_cast<Eigen::Index>(i));
    Eigen::Vector3d extension = target - point;
    const double length = extension.norm();
    if (length > params_.maxSpringExtension) extension *= params_.maxSpringExtension / length;
    const Eigen::Vector3d f = model_.markers[i].stiffness * extension;
    ++springs;
    Eigen::Vector3d applied = f;  // what acts through this marker's own J_i
    const int side = handOf_[i];
    if (side >= 0 && reshaped[static_cast<std::size_t>(side)]) {
      // A marker of H_k: its force gives way to the hand spring, its torque about the hinge
      // point stays (see the blend below).
      const auto k = static_cast<std::size_t>(side);
      const double delta = std::min(hands[k].delta, 1.0);
      applied = (1.0 - delta) * f;
      handTorque[k] += (point - hinge[k]).cross(f);
      if (static_cast<int>(i) == model_.hands[k].wristMarker && hands[k].wristValid &&
          hands[k].wristTarget.allFinite() && params_.wristSpringStiffness > 0.0) {
        // The wrist spring: the wrist marker pulled, with weight delta, to where palm-to-palm
        // contact puts it (HandSpringCommand::wristTarget).
        Eigen::Vector3d reach = hands[k].wristTarget - point;
        const double r = reach.norm();
        if (r > params_.maxSpringExtension) reach *= params_.maxSpringExtension / r;
        applied += delta * params_.wristSpringStiffness * reach;
      }
    }
    addPointForce(kin_, model_.markers[i].link, point, applied);
  }
  linkWrenchesToGeneralized(model_, kin_, generalized_);
  for (Eigen::Index c = 0; c < n; ++c)
    force_(c) = generalized_[columns_[static_cast<std::size_t>(c)]];
  if (springs == 0 && status == ControlStatus::Ok) status = ControlStatus::NoMarkers;
  // Hardware-limit repulsion (Hunt-Crossley) on the joints.
  for (int c = 0; c < upper_; ++c) {
    const int j = columns_[static_cast<std::size_t>(c)];
    force_(c) += limits_[static_cast<std::size_t>(c)].torque(state_.q[j], nu_(c));
  }
  // Damping, and the body-frame velocity coupling of the base: m (v_dot + w x v) = f.
  force_.noalias() -= damping_.D * nu_;
  const Eigen::Vector3d v = nu_.segment<3>(upper_);
  const Eigen::Vector3d w = nu_.segment<3>(upper_ + 3);
  force_.segment<3>(upper_) -= mass_(upper_) * w.cross(v);

  // Semi-implicit Euler of eq. 2 for everything above, linearly implicit in the limit
  // repulsions (diagonal: (m + dt d + dt^2 s) dnu = dt (f - dt s nu), with s and d the local
  // stiffness and damping of JointLimitRepulsion::local), so a joint pressed into its limit
  // zone settles instead of ringing. `effective` is that diagonal.
  ControlVector effective = mass_;
  ControlVector rate = force_;
  for (int c = 0; c < upper_; ++c) {
    const JointLimitRepulsion::Local l = limits_[static_cast<std::size_t>(c)].local(
        state_.q[columns_[static_cast<std::size_t>(c)]], nu_(c));
    effective(c) += dt * l.damping + dt * dt * l.stiffness;
    rate(c) -= dt * l.stiffness * nu_(c);
  }
  nu_ += dt * rate.cwiseQuotient(effective);

  // The hand springs (sec. 5.2): J_h^T (delta F_h + (1 - delta) F_w, T_w). For markers rigidly
  // on the hand sum J_i^T f_i = J_h^T (F_w, T_w), so this is (1 - delta) sum J_i^T f_i (above)
  // plus J_h^T (delta F_h, delta T_w) (here): the paper's law, and continuous at delta = 0 even
  // for markers of H on the forearm. The torque is marker-spring force like the rest, explicit.
  // The force F_h is integrated implicitly (backward Euler, the hand's velocity u and its
  // displacement dt u at the end of the tick): with the hand spring several times the hand
  // markers' stiffness, the explicit step is unstable along the hand's lightest direction (the
  // eigenvalues of J M^-1 J^T spread widely), and the arm flipped between its velocity bounds
  // every tick, holding the palm 1-3 cm short of the partner's. Implicitly it is stable for any
  // stiffness: with A = J M^-1 J^T (3 x 3, linear rows of the hand Jacobian),
  //   u = (I + dt c A)^-1 (J nu* + dt A b),  F = b - c u,  nu = nu* + dt M^-1 J^T F,
  // b = delta (k pull + d v_target), c = delta (d + dt k), nu* the velocity after the rest and
  // M the effective diagonal above.
  for (std::size_t side = 0; side < 2; ++side) {
    if (!reshaped[side]) continue;
    const double delta = std::min(hands[side].delta, 1.0);
    Eigen::Vector3d pull = hands[side].target - hinge[side];
    const double length = pull.norm();
    if (length > params_.handSpringMaxExtension) pull *= params_.handSpringMaxExtension / length;
    frameJacobian(model_, kin_, model_.hands[side].link, handJ_);
    const Eigen::Vector3d torque = delta * handTorque[side];
    for (Eigen::Index c = 0; c < n; ++c) {
      const double g = handJ_.col(columns_[static_cast<std::size_t>(c)]).tail<3>().dot(torque);
      force_(c) += g;
      nu_(c) += dt * g / effective(c);
    }
    // Relative-velocity damping, critical for the hand's effective mass m = 3 / tr(J M^-1 J^T)
    // along the spring (the linear rows of the hand Jacobian on the controlled columns).
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    for (Eigen::Index c = 0; c < n; ++c) {
      const Eigen::Vector3d col = handJ_.col(columns_[static_cast<std::size_t>(c)]).head<3>();
      velocity += col * nu_(c);
      A.noalias() += (col / effective(c)) * col.transpose();
    }
    const double mobility = A.trace();
    const double k = handStiffness_[side];
    const double d =
        mobility > 0.0 ? 2.0 * params_.handSpringDampingRatio * std::sqrt(k * 3.0 / mobility) : 0.0;
    const Eigen::Vector3d b = delta * (k * pull + d * hands[side].targetVelocity);
    const double c = delta * (d + dt * k);
    const Eigen::Vector3d u =
        (Eigen::Matrix3d::Identity() + dt * c * A).partialPivLu().solve(velocity + dt * A * b);
    const Eigen::Vector3d F = b - c * u;
    for (Eigen::Index col = 0; col < n; ++col) {
      const double g = handJ_.col(columns_[static_cast<std::size_t>(col)]).head<3>().dot(F);
      force_(col) += g;
      nu_(col) += dt * g / effective(col);
    }
  }

  // The velocity bounds.
  bool limited = false;
  for (int c = 0; c < upper_; ++c) {
    const double lim = velocityLimit_[static_cast<std::size_t>(c)];
    if (std::abs(nu_(c)) > lim) {
      nu_(c) = std::copysign(lim, nu_(c));
      limited = true;
    }
  }
  for (int part = 0; part < 2; ++part) {
    auto seg = nu_.segment<3>(upper_ + 3 * part);
    const double lim = part == 0 ? params_.maxBaseLinearVelocity : params_.maxBaseAngularVelocity;
    const double norm = seg.norm();
    if (norm > lim) {
      seg *= lim / norm;
      limited = true;
    }
  }
  // The approach guard: a one-sided bound on the hand's closing speed on the partner's hand,
  // n^T (J nu - v_partner) <= guardGain (d - stopDistance), n towards the partner's hand,
  // enforced by the least change of the joint rates in the metric of the effective M (an
  // impulse along J^T n on the upper-body joints; the base is the balancer's and does not
  // dodge). Joints at their velocity bound take no part, and the projection is repeated
  // (kGuardPasses) so the others make up for them. Beyond the paper, for contact safety: the
  // hand spring alone brings the hand in at whatever speed its gap asks, and during release
  // the partner's hand may sweep into the robot's (measured: up to 108 N against the 2000 N/m
  // palm without the guard).
  for (std::size_t side = 0; side < std::min<std::size_t>(2, hands.size()); ++side) {
    const HandSpringCommand& h = hands[side];
    if (!h.guard || !h.partner.allFinite() || !h.partnerVelocity.allFinite()) continue;
    const Eigen::Vector3d hand = kin_.linkPose[static_cast<std::size_t>(model_.hands[side].link)].p;
    const Eigen::Vector3d gap = h.partner - hand;
    const double d = gap.norm();
    if (d > params_.guardRange || d < 1e-9) continue;
    const Eigen::Vector3d towards = gap / d;
    frameJacobian(model_, kin_, model_.hands[side].link, handJ_);
    const double allowed = params_.guardGain * (d - h.stopDistance);
    // Measured over 2 x 200 trials: one pass lets 31.5 N through where two hold it to 12.5 N;
    // more than two change nothing. Three for the margin.
    constexpr int kGuardPasses = 3;
    for (int pass = 0; pass < kGuardPasses; ++pass) {
      double closing = -towards.dot(h.partnerVelocity), metric = 0.0;
      for (Eigen::Index c = 0; c < n; ++c) {
        const double jn = towards.dot(handJ_.col(columns_[static_cast<std::size_t>(c)]).head<3>());
        closing += jn * nu_(c);
        // A joint at its bound can only help by slowing down: it takes part if the
        // correction (-jn) turns it back from the bound.
        const bool free =
            c < upper_ &&
            (std::abs(nu_(c)) < velocityLimit_[static_cast<std::size_t>(c)] || nu_(c) * jn > 0.0);
        if (free) metric += jn * jn / effective(c);
      }
      if (closing <= allowed + 1e-9 || metric <= 0.0) break;
      const double impulse = (allowed - closing) / metric;  // [N s] along the normal
      for (Eigen::Index c = 0; c < upper_; ++c) {
        const double jn = towards.dot(handJ_.col(columns_[static_cast<std::size_t>(c)]).head<3>());
        const bool free =
            std::abs(nu_(c)) < velocityLimit_[static_cast<std::size_t>(c)] || nu_(c) * jn > 0.0;
        if (!free) continue;
        const double before = nu_(c);
        const double lim = velocityLimit_[static_cast<std::size_t>(c)];
        nu_(c) = std::clamp(nu_(c) + impulse * jn / effective(c), -lim, lim);
        force_(c) += effective(c) * (nu_(c) - before) / dt;
      }
    }
  }

  for (int c = 0; c < upper_; ++c) {
    const int j = columns_[static_cast<std::size_t>(c)];
    double q = state_.q[j] + dt * nu_(c);
    const JointLimitRepulsion& lim = limits_[static_cast<std::size_t>(c)];
    if (q > lim.upper || q < lim.lower) {  // the hard stop: what the repulsion could not hold
      q = std::clamp(q, lim.lower, lim.upper);
      nu_(c) = 0.0;
      limited = true;
    }
    state_.q[j] = q;
    state_.qdot[j] = nu_(c);
  }
  state_.xi = nu_.segment<6>(upper_);
  state_.base = integrateBodyTwist(state_.base, state_.xi, dt);  // (eq. 1)
  if (limited && status == ControlStatus::Ok) status = ControlStatus::VelocityLimited;
  return status;
}

void MarkerController::keepBaseNear(const Eigen::Vector3d& real,
                                    const Eigen::Vector3d& reach) noexcept {
  Eigen::Vector3d v = state_.base.R * state_.xi.head<3>();  // world linear velocity
  for (int a = 0; a < 3; ++a) {
    const double off = state_.base.p[a] - real[a];
    if (std::abs(off) <= reach[a]) continue;
    state_.base.p[a] = real[a] + std::copysign(reach[a], off);
    if (v[a] * off > 0.0) v[a] = 0.0;
  }
  state_.xi.head<3>() = state_.base.R.transpose() * v;
}

}  // namespace mimetic
