#pragma once
// The damping design of the marker controller (sec. 3.1), as the 50 ms thread runs it: K from
// the visible markers' springs at a posture, then D by double diagonalization. Its own
// kinematics workspace, so it can run on another thread than the controller it feeds (hand the
// result over with MarkerController::setDamping). Real-time safe after construction.

#include <cstdint>
#include <span>

#include "mimetic/control/damping_design.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/marker_controller.hpp"

namespace mimetic {

class MarkerDampingDesign {
 public:
  /// Sizes the workspace for `controller`'s robot and columns (keeps a reference to it: the
  /// columns and inertia are fixed at its configuration).
  explicit MarkerDampingDesign(const MarkerController& controller);

  /// D for posture (q, base) with the markers `visible` (one entry per robot marker), damping
  /// ratio `zeta` and floor frequency `floorOmega` [rad/s], stamped `stamp`. Returns false (out
  /// untouched) on non-finite input.
  bool design(const Eigen::VectorXd& q, const Pose& base, std::span<const std::uint8_t> visible,
              double zeta, double floorOmega, std::uint64_t stamp, DampingMatrix& out) noexcept;

 private:
  const MarkerController& controller_;
  KinematicsData kin_;
  ControlMatrix K_;
  DampingDesigner designer_;
};

}  // namespace mimetic
