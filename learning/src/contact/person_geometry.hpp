#pragma once
// Where a synthetic person's hands are, for the contact experiments (internal to learning):
// palm centres from the wrist and hand markers, linear interpolation of a marker in time, rigid
// placement of a whole recording. Not real-time code.

#include <Eigen/Core>
#include <vector>

#include "mimetic/control/se3.hpp"
#include "mimetic/learning/mocap/marker_sequence.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::contact_detail {

/// The palm centre of a person's right or left hand at a frame: 60 % of the way from the wrist
/// markers' midpoint to the hand marker.
Eigen::Vector3d personPalm(const mocap::MarkerSequence& seq, const mocap::MarkerSet& set, int frame,
                           bool right);
/// A marker at time t [s], interpolated between frames (clamped to the clip).
Eigen::Vector3d interpolate(const mocap::MarkerSequence& seq, int marker, double t);
/// The palm at time t [s], interpolated.
Eigen::Vector3d palmAt(const mocap::MarkerSequence& seq, const mocap::MarkerSet& set, double t,
                       bool right);
/// Every position of `seq` moved by T.
mocap::MarkerSequence transformed(const mocap::MarkerSequence& seq, const Pose& T);
/// The frame from `from` on where the path is highest (z).
int highestFrame(const std::vector<Eigen::Vector3d>& path, int from);

}  // namespace mimetic::contact_detail
