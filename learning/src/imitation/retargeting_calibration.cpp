#include "mimetic/learning/imitation/retargeting_calibration.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "mimetic/control/kinematics.hpp"
#include "mimetic/learning/mocap/features.hpp"

namespace mimetic {

namespace {

constexpr const char* kHeadMarkers[] = {"head_lf", "head_rf", "head_lb", "head_rb"};

// The head's centre over the base origin; NaN without a visible head marker.
double headHeight(const std::vector<int>& head, const std::vector<Eigen::Vector3d>& p,
                  const Pose& base) noexcept {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k : head) {
    if (p[static_cast<std::size_t>(k)].allFinite()) {
      sum += p[static_cast<std::size_t>(k)];
      ++n;
    }
  }
  return n == 0 ? std::nan("") : (sum / n - base.p).norm();
}

}  // namespace

bool personBaseFrame(const mocap::MarkerSet& set, const std::vector<Eigen::Vector3d>& p,
                     Pose& out) noexcept {
  for (const mocap::BaseFrameSpec* spec : {&set.baseFrame, &set.fallbackBaseFrame}) {
    bool complete = !spec->markers.empty();
    for (int k : spec->markers) {
      complete = complete && k >= 0 && static_cast<std::size_t>(k) < p.size() &&
                 p[static_cast<std::size_t>(k)].allFinite();
    }
    if (!complete) continue;
    const Pose frame = mocap::anatomicalFrame(*spec, p);
    if (frame.R.allFinite()) {
      out = frame;
      return true;
    }
  }
  return false;
}

RetargetingCalibrator::RetargetingCalibrator(const mocap::MarkerSet& set, const RobotModel& robot,
                                             const Pose& robotBase, const Eigen::VectorXd& q)
    : set_(set) {
  for (const MarkerPoint& m : robot.markers) {
    const int k = set.index(m.name);
    if (k < 0)
      throw std::invalid_argument("robot marker '" + m.name + "' is not in marker set '" +
                                  set.name + "'");
    setIndex_.push_back(k);
    const bool trunk = m.name.rfind("head_", 0) == 0 || m.name == "chest" || m.name == "back" ||
                       m.name == "r_shoulder" || m.name == "l_shoulder" ||
                       set.markers[static_cast<std::size_t>(k)].role == mocap::MarkerRole::Base;
    trunk_.push_back(trunk);
  }
  for (const char* id : kHeadMarkers) {
    const int k = set.index(id);
    if (k >= 0) headIndex_.push_back(k);
  }
  // The robot's marker points at its posture, arranged in set order.
  KinematicsData kin(robot);
  forwardKinematics(robot, kin, robotBase, q);
  computeMarkerPositions(robot, kin);
  std::vector<Eigen::Vector3d> points(set.markers.size(), Eigen::Vector3d::Constant(std::nan("")));
  for (std::size_t i = 0; i < robot.markers.size(); ++i) {
    robotAtHome_.push_back(kin.markerPosition.col(static_cast<Eigen::Index>(i)));
    points[static_cast<std::size_t>(setIndex_[i])] = robotAtHome_.back();
  }
  if (!personBaseFrame(set, points, robotBase0_)) robotBase0_ = robotBase;
  robotHead_ = headHeight(headIndex_, points, robotBase0_);
}

void RetargetingCalibrator::prepare(MarkerRetargeting& out) const {
  out.offset.assign(setIndex_.size(), Eigen::Vector3d::Zero());
}

bool RetargetingCalibrator::calibrate(const std::vector<Eigen::Vector3d>& human,
                                      MarkerRetargeting& out) const noexcept {
  Pose humanBase;
  if (human.size() < set_.markers.size() || !personBaseFrame(set_, human, humanBase)) return false;
  out.humanBase0 = humanBase;
  out.robotBase0 = robotBase0_;
  const double hh = headHeight(headIndex_, human, humanBase);
  out.scale = std::isfinite(robotHead_) && std::isfinite(hh) && hh > 0.1 ? robotHead_ / hh : 1.0;
  // Trunk, head and pelvis markers: the remaining static mismatch becomes a constant offset.
  for (std::size_t i = 0; i < setIndex_.size() && i < out.offset.size(); ++i) {
    out.offset[i].setZero();
    const Eigen::Vector3d& p = human[static_cast<std::size_t>(setIndex_[i])];
    if (!trunk_[i] || !p.allFinite()) continue;
    out.offset[i] = robotAtHome_[i] - out.map(p);
  }
  return true;
}

}  // namespace mimetic
