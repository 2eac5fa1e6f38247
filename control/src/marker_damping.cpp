#include "mimetic/control/marker_damping.hpp"

namespace mimetic {

MarkerDampingDesign::MarkerDampingDesign(const MarkerController& controller)
    : controller_(controller), kin_(controller.model()) {}

bool MarkerDampingDesign::design(const Eigen::VectorXd& q, const Pose& base,
                                 std::span<const std::uint8_t> visible, double zeta,
                                 double floorOmega, std::uint64_t stamp,
                                 DampingMatrix& out) noexcept {
  const RobotModel& robot = controller_.model();
  forwardKinematics(robot, kin_, base, q);
  computeMarkerJacobians(robot, kin_);
  markerStiffness(robot, kin_, controller_.columns(), visible, K_);
  if (!designer_.design(K_, controller_.inertia(), zeta, floorOmega, out)) return false;
  out.stamp = stamp;
  return true;
}

}  // namespace mimetic
