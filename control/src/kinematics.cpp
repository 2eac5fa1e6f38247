#include "mimetic/control/kinematics.hpp"

#include <cmath>

namespace mimetic {

KinematicsData::KinematicsData(const RobotModel& model)
    : linkPose(model.links.size()),
      jointAxisWorld(model.links.size(), Eigen::Vector3d::Zero()),
      markerPosition(3, static_cast<Eigen::Index>(model.markers.size())),
      markerJacobian(3 * static_cast<Eigen::Index>(model.markers.size()), model.nv()),
      comJacobian(3, model.nv()),
      subtreeMass(model.links.size(), 0.0),
      subtreeMoment(model.links.size(), Eigen::Vector3d::Zero()),
      linkForce(model.links.size(), Eigen::Vector3d::Zero()),
      linkMoment(model.links.size(), Eigen::Vector3d::Zero()) {
  markerPosition.setZero();
  markerJacobian.setZero();
  comJacobian.setZero();
}

namespace {

// The coordinate axis `axis` is along (0, 1, 2), or -1 when it is not a unit coordinate axis;
// `sign` is its direction. The URDF joints of a humanoid nearly all turn about x, y or z.
inline int unitCoordinateAxis(const Eigen::Vector3d& axis, double& sign) noexcept {
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    if ((axis[k] == 1.0 || axis[k] == -1.0) && axis[i] == 0.0 && axis[j] == 0.0) {
      sign = axis[k];
      return k;
    }
  }
  return -1;
}

// R * Rot(e_k, angle): Rot maps e_i to c e_i + s e_j and e_j to -s e_i + c e_j (i, j the
// axes after k), so two columns of R mix and one stays: 12 multiplications, no 3x3 product.
inline void rotateAboutCoordinateAxis(const Eigen::Matrix3d& R, int k, double angle,
                                      Eigen::Matrix3d& out) noexcept {
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double c = std::cos(angle), s = std::sin(angle);
  out.col(i) = c * R.col(i) + s * R.col(j);
  out.col(j) = c * R.col(j) - s * R.col(i);
  out.col(k) = R.col(k);
}

// Link i's pose and world joint axis from its parent's pose (forwardKinematics' step).
inline void updateLink(const RobotModel& model, KinematicsData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q, std::size_t i) noexcept {
  const Link& link = model.links[i];
  const Pose& parent = data.linkPose[static_cast<std::size_t>(link.parent)];
  // Most joint frames are only translated from their parent's (URDF rpy 0 0 0).
  const bool turned = link.origin.R != Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d jointFrame = turned ? Eigen::Matrix3d(parent.R * link.origin.R) : parent.R;
  Pose& pose = data.linkPose[i];
  pose.p = parent.p + parent.R * link.origin.p;
  double sign = 1.0;
  const int k = unitCoordinateAxis(link.axis, sign);
  data.jointAxisWorld[i] =
      k >= 0 ? Eigen::Vector3d(sign * jointFrame.col(k)) : jointFrame * link.axis;
  const double value =
      link.coordinate >= 0 ? link.multiplier * q[link.coordinate] + link.offset : 0.0;
  switch (link.jointType) {
    case JointType::Revolute:
    case JointType::Continuous:
      if (k >= 0) {
        rotateAboutCoordinateAxis(jointFrame, k, sign * value, pose.R);
      } else {
        pose.R = jointFrame * Eigen::AngleAxisd(value, link.axis).toRotationMatrix();
      }
      break;
    case JointType::Prismatic:
      pose.R = jointFrame;
      pose.p += data.jointAxisWorld[i] * value;
      break;
    case JointType::Fixed:
      pose.R = jointFrame;
      break;
  }
}

}  // namespace

void forwardKinematics(const RobotModel& model, KinematicsData& data, const Pose& base,
                       const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  data.linkPose[0] = base;
  const auto n = model.links.size();
  for (std::size_t i = 1; i < n; ++i) updateLink(model, data, q, i);
}

void forwardKinematicsLinks(const RobotModel& model, KinematicsData& data, const Pose& base,
                            const Eigen::Ref<const Eigen::VectorXd>& q,
                            std::span<const int> links) noexcept {
  data.linkPose[0] = base;
  for (const int i : links) {
    if (i > 0) updateLink(model, data, q, static_cast<std::size_t>(i));
  }
}

std::vector<int> linksToTips(const RobotModel& model, std::span<const int> tips) {
  std::vector<bool> needed(model.links.size(), false);
  for (const int tip : tips) {
    for (int l = tip; l > 0; l = model.links[static_cast<std::size_t>(l)].parent) {
      needed[static_cast<std::size_t>(l)] = true;
    }
  }
  // Links are stored parent-first (robot_model.hpp), so index order is an update order.
  std::vector<int> links;
  for (std::size_t l = 1; l < needed.size(); ++l) {
    if (needed[l]) links.push_back(static_cast<int>(l));
  }
  return links;
}

Eigen::Vector3d pointPosition(const KinematicsData& data, int link,
                              const Eigen::Vector3d& offset) noexcept {
  return data.linkPose[static_cast<std::size_t>(link)] * offset;
}

void computeMarkerPositions(const RobotModel& model, KinematicsData& data) noexcept {
  for (std::size_t i = 0; i < model.markers.size(); ++i) {
    const MarkerPoint& m = model.markers[i];
    data.markerPosition.col(static_cast<Eigen::Index>(i)) = pointPosition(data, m.link, m.offset);
  }
}

namespace {
// Base columns of a point Jacobian: r_dot = R_b v - [r - p_b]x R_b w  (eq. 1, body twist).
template <typename Block>
void basePointColumns(const Pose& base, const Eigen::Vector3d& r, Block&& cols) noexcept {
  cols.template leftCols<3>() = base.R;
  cols.template rightCols<3>() = -skew(r - base.p) * base.R;
}

// Joint columns of a point on `link`: a x (r - p_j) per revolute joint on the path to the root,
// a for prismatic ones. Only the path's columns are touched (zeroed, then accumulated, since
// mimic joints share a column); the caller owns the zeros everywhere else.
template <typename Matrix3N>
void chainPointColumns(const RobotModel& model, const KinematicsData& data, int link,
                       const Eigen::Vector3d& r, Matrix3N& J) noexcept {
  for (int l = link; l > 0; l = model.links[static_cast<std::size_t>(l)].parent) {
    const Link& L = model.links[static_cast<std::size_t>(l)];
    if (L.coordinate >= 0) J.col(L.coordinate).setZero();
  }
  for (int l = link; l > 0; l = model.links[static_cast<std::size_t>(l)].parent) {
    const Link& L = model.links[static_cast<std::size_t>(l)];
    if (L.coordinate < 0) continue;
    const auto idx = static_cast<std::size_t>(l);
    const Eigen::Vector3d& a = data.jointAxisWorld[idx];
    if (L.jointType == JointType::Prismatic) {
      J.col(L.coordinate) += L.multiplier * a;
    } else {
      J.col(L.coordinate) += L.multiplier * a.cross(r - data.linkPose[idx].p);
    }
  }
}
}  // namespace

void computeMarkerJacobians(const RobotModel& model, KinematicsData& data) noexcept {
  computeMarkerPositions(model, data);
  for (std::size_t i = 0; i < model.markers.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    // A marker's rows are non-zero only in the columns of its chain, which is fixed, so the
    // zeros set at construction stay valid and only the chain is rewritten each tick.
    auto rows = data.markerJacobian.middleRows<3>(3 * c);
    const Eigen::Vector3d r = data.markerPosition.col(c);
    chainPointColumns(model, data, model.markers[i].link, r, rows);
    basePointColumns(data.linkPose[0], r, rows.rightCols<6>());
  }
}

void pointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   const Eigen::Vector3d& pointWorld, Eigen::Ref<Eigen::MatrixXd> J) noexcept {
  J.setZero();
  chainPointColumns(model, data, link, pointWorld, J);
  basePointColumns(data.linkPose[0], pointWorld, J.rightCols<6>());
}

void frameJacobian(const RobotModel& model, const KinematicsData& data, int link,
                   Eigen::Ref<Eigen::MatrixXd> J) noexcept {
  J.setZero();
  const Pose& base = data.linkPose[0];
  const Eigen::Vector3d& origin = data.linkPose[static_cast<std::size_t>(link)].p;
  auto linear = J.topRows<3>();
  chainPointColumns(model, data, link, origin, linear);
  basePointColumns(base, origin, linear.rightCols<6>());
  // Angular rows: each revolute joint on the path adds its world axis.
  for (int l = link; l > 0; l = model.links[static_cast<std::size_t>(l)].parent) {
    const Link& L = model.links[static_cast<std::size_t>(l)];
    if (L.coordinate < 0 || L.jointType == JointType::Prismatic) continue;
    J.block<3, 1>(3, L.coordinate) +=
        L.multiplier * data.jointAxisWorld[static_cast<std::size_t>(l)];
  }
  J.bottomRightCorner<3, 3>() = base.R;
}

void clearLinkWrenches(KinematicsData& data) noexcept {
  for (auto& f : data.linkForce) f.setZero();
  for (auto& n : data.linkMoment) n.setZero();
}

void linkWrenchesToGeneralized(const RobotModel& model, KinematicsData& data,
                               Eigen::Ref<Eigen::VectorXd> out) noexcept {
  out.setZero();
  // Children before parents (links are stored parent-first): each joint sees its subtree.
  for (std::size_t i = model.links.size() - 1; i > 0; --i) {
    const Link& L = model.links[i];
    const Eigen::Vector3d& F = data.linkForce[i];
    const Eigen::Vector3d& N = data.linkMoment[i];
    if (L.coordinate >= 0) {
      const Eigen::Vector3d& a = data.jointAxisWorld[i];
      // The column a x (r - o) of every point r of the subtree, dotted with its force.
      const double g =
          L.jointType == JointType::Prismatic ? a.dot(F) : a.dot(N - data.linkPose[i].p.cross(F));
      out[L.coordinate] += L.multiplier * g;
    }
    const auto parent = static_cast<std::size_t>(L.parent);
    data.linkForce[parent] += F;
    data.linkMoment[parent] += N;
  }
  // The base columns (R, -[r - p]x R) transposed (basePointColumns).
  const Pose& base = data.linkPose[0];
  const Eigen::Vector3d& F = data.linkForce[0];
  const Eigen::Vector3d& N = data.linkMoment[0];
  const Eigen::Index nq = model.nq();
  out.segment<3>(nq) = base.R.transpose() * F;
  out.segment<3>(nq + 3) = base.R.transpose() * (N - base.p.cross(F));
}

void computeCenterOfMass(const RobotModel& model, KinematicsData& data,
                         bool withJacobian) noexcept {
  const auto n = model.links.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Link& L = model.links[i];
    data.subtreeMass[i] = L.mass;
    data.subtreeMoment[i] = L.mass * (data.linkPose[i] * L.com);
  }
  // Accumulate children into parents (reverse topological order).
  for (std::size_t i = n - 1; i > 0; --i) {
    const auto parent = static_cast<std::size_t>(model.links[i].parent);
    data.subtreeMass[parent] += data.subtreeMass[i];
    data.subtreeMoment[parent] += data.subtreeMoment[i];
  }
  const double totalMass = data.subtreeMass[0];
  data.com = data.subtreeMoment[0] / totalMass;
  if (!withJacobian) return;

  data.comJacobian.setZero();
  for (std::size_t i = 1; i < n; ++i) {
    const Link& L = model.links[i];
    if (L.coordinate < 0) continue;
    const Eigen::Vector3d& a = data.jointAxisWorld[i];
    // A joint moves its whole subtree: d(com)/dq = a x (c_sub - p_j) m_sub / M.
    if (L.jointType == JointType::Prismatic) {
      data.comJacobian.col(L.coordinate) += (L.multiplier * data.subtreeMass[i] / totalMass) * a;
    } else {
      data.comJacobian.col(L.coordinate) +=
          (L.multiplier / totalMass) *
          a.cross(data.subtreeMoment[i] - data.subtreeMass[i] * data.linkPose[i].p);
    }
  }
  basePointColumns(data.linkPose[0], data.com, data.comJacobian.rightCols<6>());
}

}  // namespace mimetic
