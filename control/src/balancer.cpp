#include "mimetic/control/balancer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <stdexcept>

namespace mimetic {

const char* toString(BalanceStatus s) noexcept {
  switch (s) {
    case BalanceStatus::Ok:
      return "ok";
    case BalanceStatus::RequestClamped:
      return "base height or rotation clamped to the legs' range";
    case BalanceStatus::LegSingular:
      return "leg Jacobian singular";
    case BalanceStatus::BaseMotionDropped:
      return "base rotation/height held at a leg joint limit; COG compensated";
    case BalanceStatus::LegLimit:
      return "step refused: a leg joint limit or a lifted sole";
  }
  return "unknown";
}

namespace {

using Matrix36 = Eigen::Matrix<double, 3, 6>;

// Columns of a leg's coordinates in a 6 x nv frame Jacobian.
Matrix6d legColumns(const Eigen::MatrixXd& J, const Leg& leg) {
  Matrix6d L;
  for (int k = 0; k < 6; ++k) L.col(k) = J.col(leg.coordinates[static_cast<std::size_t>(k)]);
  return L;
}

// Base columns re-expressed for the world-frame base twist (p_dot, w_world): our Jacobians take
// the body twist xi = (R^T p_dot, R^T w_world).
template <int Rows>
Eigen::Matrix<double, Rows, 6> baseColumnsWorld(const Eigen::Ref<const Eigen::MatrixXd>& J, int nq,
                                                const Eigen::Matrix3d& R) {
  Eigen::Matrix<double, Rows, 6> out;
  // Fixed-size blocks: a dynamic block times a 3x3 would evaluate into a heap temporary.
  out.template leftCols<3>().noalias() = J.template block<Rows, 3>(0, nq) * R.transpose();
  out.template rightCols<3>().noalias() = J.template block<Rows, 3>(0, nq + 3) * R.transpose();
  return out;
}

}  // namespace

Pose standingBasePose(const RobotModel& model, const Eigen::VectorXd& q) {
  if (model.legs[0].soleLink < 0 || model.legs[1].soleLink < 0) return Pose::identity();
  KinematicsData kin(model);
  forwardKinematics(model, kin, Pose::identity(), q);
  const Eigen::Vector3d mid =
      0.5 * (kin.linkPose[static_cast<std::size_t>(model.legs[0].soleLink)].p +
             kin.linkPose[static_cast<std::size_t>(model.legs[1].soleLink)].p);
  Pose base;
  base.p = -mid;
  return base;
}

BalanceRequest balanceRequestOf(const MarkerControlState& s) noexcept {
  BalanceRequest r;
  r.baseOrientation = s.base.R;
  r.baseAngularVelocity = s.base.R * s.xi.tail<3>();
  r.baseHeight = s.base.p.z();
  r.baseHeightRate = (s.base.R * s.xi.head<3>()).z();
  return r;
}

Balancer::Balancer(const RobotModel& model, const BalancerParams& params)
    : model_(model), params_(params), kin_(model), frameJ_(6, model.nv()) {
  for (const Leg& leg : model.legs) {
    if (leg.coordinates.size() != 6 || leg.soleLink < 0) {
      throw std::invalid_argument("balancing needs two legs of 6 joints with a sole frame ('" +
                                  model.name + "')");
    }
  }
  // The soles' ancestors: all a Newton step on the legs moves.
  const std::array<int, 2> soles = {model.legs[0].soleLink, model.legs[1].soleLink};
  legLinks_ = linksToTips(model, soles);
  std::vector<bool> moved(model.links.size(), false);
  for (std::size_t i = 1; i < model.links.size(); ++i) {
    const Link& link = model.links[i];
    bool legJoint = false;
    for (const Leg& leg : model.legs) {
      legJoint = legJoint || std::find(leg.coordinates.begin(), leg.coordinates.end(),
                                       link.coordinate) != leg.coordinates.end();
    }
    moved[i] = legJoint || moved[static_cast<std::size_t>(link.parent)];
    if (moved[i]) legMoved_.push_back(static_cast<int>(i));
    totalMass_ += link.mass;
  }
  totalMass_ += model.links[0].mass;
  legFrameLinks_ = linksToTips(model, legMoved_);
  for (const int i : legMoved_) legMass_ += model.links[static_cast<std::size_t>(i)].mass;
}

void Balancer::reset(const Eigen::VectorXd& q, const Pose& base) noexcept {
  base_ = base;
  forwardKinematics(model_, kin_, base_, q);
  computeCenterOfMass(model_, kin_, false);
  for (int s = 0; s < 2; ++s) {
    soles_[static_cast<std::size_t>(s)] =
        kin_.linkPose[static_cast<std::size_t>(model_.legs[static_cast<std::size_t>(s)].soleLink)];
  }
  const Eigen::Vector3d mid = 0.5 * (soles_[0].p + soles_[1].p);
  cogTarget_ = Eigen::Vector3d(mid.x() + params_.cogOffset.x(), mid.y() + params_.cogOffset.y(),
                               kin_.com.z());
  standingHeight_ = base_.p.z();
  stance_ = base_.R;
}

Eigen::Vector3d Balancer::legMoment() const noexcept {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const int i : legMoved_) {
    const Link& link = model_.links[static_cast<std::size_t>(i)];
    m += link.mass * (kin_.linkPose[static_cast<std::size_t>(i)] * link.com);
  }
  return m;
}

bool Balancer::legsWithinLimits(const Eigen::VectorXd& q, double margin) const noexcept {
  for (const Leg& leg : model_.legs) {
    for (int c : leg.coordinates) {
      const Coordinate& co = model_.coordinates[static_cast<std::size_t>(c)];
      if (q[c] < co.lower + margin || q[c] > co.upper - margin) return false;
    }
  }
  return true;
}

double Balancer::solveLegsOnSoles(Eigen::VectorXd& q) noexcept {
  // Gauss-Newton on each sole pose; the base is given, so each leg is its own 6x6 problem.
  // After one tick's motion the error is ~1e-5 and two steps reach 1e-12; more are allowed
  // for the rare large step, the last pass only measures.
  constexpr int kMaxSteps = 6;
  double worst = 0.0;
  for (int step = 0; step <= kMaxSteps; ++step) {
    worst = 0.0;
    forwardKinematicsLinks(model_, kin_, base_, q, legLinks_);  // the rest waits for update()
    for (int s = 0; s < 2; ++s) {
      const Leg& leg = model_.legs[static_cast<std::size_t>(s)];
      const Pose& now = kin_.linkPose[static_cast<std::size_t>(leg.soleLink)];
      const Pose& goal = soles_[static_cast<std::size_t>(s)];
      Vector6d error;
      error.head<3>() = goal.p - now.p;
      error.tail<3>() = logSO3(goal.R * now.R.transpose());
      const double size = error.head<3>().norm() + error.tail<3>().norm();
      worst = std::max(worst, size);
      if (step == kMaxSteps || size < 1e-12) continue;
      frameJacobian(model_, kin_, leg.soleLink, frameJ_);
      const Eigen::PartialPivLU<Matrix6d> lu(legColumns(frameJ_, leg));
      const Vector6d dq = lu.solve(error);
      for (int k = 0; k < 6; ++k) q[leg.coordinates[static_cast<std::size_t>(k)]] += dq[k];
    }
    if (worst < 1e-12) break;
  }
  return worst;
}

BalanceStatus Balancer::update(Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                               const BalanceRequest& request, double dt) noexcept {
  BalanceStatus status = BalanceStatus::Ok;
  const int nq = model_.nq();
  forwardKinematics(model_, kin_, base_, q);
  computeCenterOfMass(model_, kin_, true);
  // Within this update only the legs and the base move: the rest's mass moment rides along.
  restMomentInBase_ = base_.R.transpose() *
                      (kin_.subtreeMoment[0] - legMoment() - (totalMass_ - legMass_) * base_.p);

  // Leg rates as functions of the base twist: qdot_leg = -L^-1 B V  (feet fixed).
  std::array<Matrix6d, 2> legFromBase;
  std::array<Eigen::PartialPivLU<Matrix6d>, 2> lus;
  for (int s = 0; s < 2; ++s) {
    const Leg& leg = model_.legs[static_cast<std::size_t>(s)];
    frameJacobian(model_, kin_, leg.soleLink, frameJ_);
    lus[static_cast<std::size_t>(s)].compute(legColumns(frameJ_, leg));
    // Singular when the smallest pivot is a millionth of the largest: a cheaper test than
    // rcond(), whose norm estimate solves the system again.
    const auto pivots = lus[static_cast<std::size_t>(s)].matrixLU().diagonal().cwiseAbs();
    if (pivots.minCoeff() < 1e-6 * pivots.maxCoeff()) return BalanceStatus::LegSingular;
    legFromBase[static_cast<std::size_t>(s)] =
        -lus[static_cast<std::size_t>(s)].solve(baseColumnsWorld<6>(frameJ_, nq, base_.R));
  }
  // COG velocity: c_dot = A V + (upper-body part).
  Matrix36 A = baseColumnsWorld<3>(kin_.comJacobian, nq, base_.R);
  for (int s = 0; s < 2; ++s) {
    const Leg& leg = model_.legs[static_cast<std::size_t>(s)];
    Matrix36 Cleg;
    for (int k = 0; k < 6; ++k) {
      Cleg.col(k) = kin_.comJacobian.col(leg.coordinates[static_cast<std::size_t>(k)]);
    }
    // Cleg is 3x6 in leg coordinates; legFromBase maps V to those coordinates.
    A.noalias() += Cleg.leftCols<6>() * legFromBase[static_cast<std::size_t>(s)];
  }
  Eigen::Vector3d upperRate = Eigen::Vector3d::Zero();
  for (int j : model_.upperBody) upperRate += kin_.comJacobian.col(j) * qdot[j];

  // Base orientation and height from the request, within what the legs can do without
  // stepping; horizontal velocity from the COG.
  Eigen::Vector3d rotation = logSO3(stance_.transpose() * request.baseOrientation);
  const Eigen::Vector3d clamped =
      rotation.cwiseMax(-params_.maxBaseRotation).cwiseMin(params_.maxBaseRotation);
  bool requestClamped = clamped != rotation;
  const Eigen::Matrix3d goalR = stance_ * expSO3(clamped);
  Vector6d V;
  V.tail<3>() = (requestClamped ? Eigen::Vector3d::Zero() : request.baseAngularVelocity) +
                params_.orientationGain * logSO3(goalR * base_.R.transpose());
  double zGoal = request.baseHeight;
  const double zMin = standingHeight_ - params_.maxHeightDrop;
  const double zMax = standingHeight_ + params_.maxHeightRise;
  const bool heightClamped = zGoal < zMin || zGoal > zMax;
  if (heightClamped) zGoal = std::clamp(zGoal, zMin, zMax);
  requestClamped = requestClamped || heightClamped;
  if (requestClamped) status = BalanceStatus::RequestClamped;
  const double zRate = heightClamped ? 0.0 : request.baseHeightRate;
  V[2] = std::clamp(zRate + params_.heightGain * (zGoal - base_.p.z()), -params_.maxBaseSpeed,
                    params_.maxBaseSpeed);
  // Bounded base speeds keep each tick's step small enough for the sole correction. The
  // rotation and the vertical rate are bounded before the COG solve, so that the horizontal
  // velocity compensates the motion the base will really make.
  auto angular = V.segment<3>(3);
  if (angular.norm() > params_.maxBaseAngularSpeed)
    angular *= params_.maxBaseAngularSpeed / angular.norm();
  const Eigen::Vector2d cogRate =
      params_.cogGain * (cogTarget_.head<2>() - kin_.com.head<2>()) - upperRate.head<2>();
  const Eigen::PartialPivLU<Eigen::Matrix2d> horizontalLu(A.topLeftCorner<2, 2>());
  auto solveHorizontal = [&](Vector6d& twist) {
    twist.head<2>() = horizontalLu.solve(cogRate - A.topRightCorner<2, 4>() * twist.tail<4>());
    auto horizontal = twist.head<2>();
    if (horizontal.norm() > params_.maxBaseSpeed)
      horizontal *= params_.maxBaseSpeed / horizontal.norm();
  };

  // Integrate the base and the legs, then pin the soles exactly. A step that cannot keep the
  // soles or leaves a leg joint's range is retried with the COG alone (base orientation and
  // height held): balance comes before realizing the upper body's base motion. If that fails
  // too the step is refused and the robot keeps its last stance.
  const Pose previousBase = base_;
  for (int s = 0; s < 2; ++s) {
    const Leg& leg = model_.legs[static_cast<std::size_t>(s)];
    for (int k = 0; k < 6; ++k)
      previousLegs_[static_cast<std::size_t>(s)][k] =
          q[leg.coordinates[static_cast<std::size_t>(k)]];
  }
  auto restore = [&] {
    base_ = previousBase;
    for (int s = 0; s < 2; ++s) {
      const Leg& leg = model_.legs[static_cast<std::size_t>(s)];
      for (int k = 0; k < 6; ++k)
        q[leg.coordinates[static_cast<std::size_t>(k)]] =
            previousLegs_[static_cast<std::size_t>(s)][k];
    }
  };
  auto tryStep = [&](const Vector6d& twist, double margin) {
    for (int s = 0; s < 2; ++s) {
      const Leg& leg = model_.legs[static_cast<std::size_t>(s)];
      const Vector6d legRate = legFromBase[static_cast<std::size_t>(s)] * twist;
      for (int k = 0; k < 6; ++k)
        q[leg.coordinates[static_cast<std::size_t>(k)]] += dt * legRate[k];
    }
    base_.p += dt * twist.head<3>();
    base_.R = orthonormalize(expSO3(dt * twist.tail<3>()) * base_.R);
    if (solveLegsOnSoles(q) <= 1e-9 && legsWithinLimits(q, margin)) return true;
    restore();
    return false;
  };
  solveHorizontal(V);
  // The full step keeps a margin from the leg limits so that balance always has range left.
  if (!tryStep(V, params_.legLimitMargin)) {
    // Fallbacks, in order: the COG alone with the base orientation and height held; then the
    // COG while the base turns back towards its stance, which frees the leg joint (typically a
    // hip yaw or roll) that the base rotation drove to its limit.
    Vector6d cogOnly = Vector6d::Zero();
    solveHorizontal(cogOnly);
    Vector6d unwind = Vector6d::Zero();
    unwind.tail<3>() = params_.orientationGain * logSO3(stance_ * base_.R.transpose());
    if (unwind.tail<3>().norm() > params_.maxBaseAngularSpeed)
      unwind.tail<3>() *= params_.maxBaseAngularSpeed / unwind.tail<3>().norm();
    solveHorizontal(unwind);
    status = tryStep(cogOnly, 0.0) || tryStep(unwind, 0.0) ? BalanceStatus::BaseMotionDropped
                                                           : BalanceStatus::LegLimit;
  }
  // The COG of the result without the whole robot's kinematics: the legs' links anew, the
  // rest turned and moved with the base.
  forwardKinematicsLinks(model_, kin_, base_, q, legFrameLinks_);
  kin_.com =
      (base_.R * restMomentInBase_ + (totalMass_ - legMass_) * base_.p + legMoment()) / totalMass_;
  return status;
}

}  // namespace mimetic
