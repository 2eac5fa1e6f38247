// The only translation unit that includes KDL (see kdl_oracle.hpp). Built into
// mimetic_kdl_oracle with EIGEN_MAX_ALIGN_BYTES=16 and EIGEN_MAX_STATIC_ALIGN_BYTES=16, libkdl's
// own Eigen alignment, and hidden visibility.
#include "kdl_oracle.hpp"

#include <urdf_parser/urdf_parser.h>

#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#if EIGEN_MAX_ALIGN_BYTES != 16 || EIGEN_MAX_STATIC_ALIGN_BYTES != 16
#error "kdl_oracle.cpp must see Eigen configured like Debian's libkdl (16-byte alignment)"
#endif

namespace mimetic::test {

namespace {

KDL::Frame toKdl(const urdf::Pose& p) {
  return {KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
          KDL::Vector(p.position.x, p.position.y, p.position.z)};
}

KDL::Joint toKdl(const urdf::Joint& j) {
  const KDL::Frame f = toKdl(j.parent_to_joint_origin_transform);
  const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(j.name, f.p, f.M * axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j.name, f.p, f.M * axis, KDL::Joint::TransAxis);
    default:
      return KDL::Joint(j.name, KDL::Joint::None);
  }
}

void addChildren(const urdf::LinkConstSharedPtr& link, KDL::Tree& tree) {
  for (const auto& child : link->child_links) {
    const urdf::Joint& j = *child->parent_joint;
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
    if (child->inertial) {
      const auto& in = *child->inertial;
      const KDL::Frame com = toKdl(in.origin);
      inertia = com.M * KDL::RigidBodyInertia(
                            in.mass, com.p,
                            KDL::RotationalInertia(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz));
    }
    tree.addSegment(
        KDL::Segment(child->name, toKdl(j), toKdl(j.parent_to_joint_origin_transform), inertia),
        link->name);
    addChildren(child, tree);
  }
}

KDL::Tree buildTree(const std::string& urdfPath) {
  std::ifstream in(urdfPath);
  std::stringstream text;
  text << in.rdbuf();
  const auto um = urdf::parseURDF(text.str());
  if (!um) throw std::runtime_error("urdfdom failed on " + urdfPath);
  KDL::Tree tree(um->getRoot()->name);
  addChildren(um->getRoot(), tree);
  return tree;
}

}  // namespace

struct KdlOracle::Impl {
  explicit Impl(const std::string& urdfPath)
      : tree(buildTree(urdfPath)),
        fk(tree),
        jacSolver(tree),
        q(tree.getNrOfJoints()),
        jac(tree.getNrOfJoints()) {
    for (const auto& entry : tree.getSegments()) {
      const KDL::Joint& joint = GetTreeElementSegment(entry.second).getJoint();
      if (joint.getType() != KDL::Joint::None) {
        jointIndex[joint.getName()] = GetTreeElementQNr(entry.second);
      }
    }
  }

  KDL::Frame frame(const std::string& segment) {
    KDL::Frame f;
    if (fk.JntToCart(q, f, segment) < 0) throw std::runtime_error("KDL FK failed on " + segment);
    return f;
  }

  void computeJacobian(const std::string& segment) {
    if (jacSolver.JntToJac(q, jac, segment) < 0) {
      throw std::runtime_error("KDL Jacobian failed on " + segment);
    }
  }

  std::span<const double> jacobianData() const {
    return {jac.data.data(), static_cast<std::size_t>(jac.data.size())};
  }

  KDL::Tree tree;
  KDL::TreeFkSolverPos_recursive fk;
  KDL::TreeJntToJacSolver jacSolver;
  KDL::JntArray q;
  KDL::Jacobian jac;
  std::map<std::string, unsigned> jointIndex;  ///< joint name -> KDL q_nr
};

KdlOracle::KdlOracle(const std::string& urdfPath) : impl_(std::make_unique<Impl>(urdfPath)) {}

KdlOracle::~KdlOracle() = default;

unsigned KdlOracle::joints() const {
  return impl_->tree.getNrOfJoints();
}

unsigned KdlOracle::jointIndex(const std::string& jointName) const {
  return impl_->jointIndex.at(jointName);
}

void KdlOracle::setJoints(const std::vector<double>& q) {
  if (q.size() != impl_->q.rows()) throw std::invalid_argument("KdlOracle: wrong joint count");
  for (unsigned i = 0; i < q.size(); ++i) impl_->q(i) = q[i];
}

KdlFrame KdlOracle::pose(const std::string& segment) {
  const KDL::Frame f = impl_->frame(segment);
  KdlFrame out;
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j)
      out.R[3 * i + j] = f.M(static_cast<int>(i), static_cast<int>(j));
    out.p[i] = f.p(static_cast<int>(i));
  }
  return out;
}

std::span<const double> KdlOracle::jacobian(const std::string& segment) {
  impl_->computeJacobian(segment);
  return impl_->jacobianData();
}

std::span<const double> KdlOracle::pointJacobian(const std::string& segment,
                                                 const std::array<double, 3>& offset) {
  const KDL::Frame f = impl_->frame(segment);
  impl_->computeJacobian(segment);
  impl_->jac.changeRefPoint(f.M * KDL::Vector(offset[0], offset[1], offset[2]));
  return impl_->jacobianData();
}

}  // namespace mimetic::test
