#pragma once
// What the robot performs in mimetic communication (secs. 4.4 step 4, 4.6, 5.2): for each of
// the twelve motion primitives of sec. 6.4, the robot's marker targets (a synthetic
// demonstration retargeted to the robot, sec. 3.1) and the expected distance d_r,k(t) between
// each robot hand and the partner's hand it meets -- the output elements that learning by
// active involvement adds to the primitive, measured against a nominal partner who answers
// cooperatively (paper_interactions.hpp) standing where the interaction was learned.
//
// The nominal partner of each primitive faces the robot, placed so that its meeting palms touch
// the robot's when both reach farthest (the peaks aligned in time), as in the high-five session
// (high_five.hpp): a person steps to where the interaction works. Hands are paired by the
// interaction's correspondence: opposite hands (the robot's right with the partner's left, and
// the left with the right) for the two-handed high ten and low ten; for the one-handed
// interactions (high fives, low fives, fist hitting) the robot hand that reaches with the
// partner's same hand; none for Home Positioning.
//
// Building is not real-time code; the accessors of PrimitiveReference are (no allocation).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "mimetic/control/contact_motion.hpp"
#include "mimetic/control/robot_model.hpp"
#include "mimetic/learning/mocap/marker_sequence.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic {

struct PrimitiveReference {
  mocap::Motion motion = mocap::Motion::HomePositioning;
  /// Robot marker targets (robot markers' order, robot world) at `rateHz`.
  mocap::MarkerSequence targets;
  double rateHz = 100.0;
  /// d_r per robot hand (Side) and frame [m]; empty where that hand meets nothing.
  std::array<std::vector<double>, 2> expected;
  /// Per robot hand (Side), the partner's hand it meets: 0 right, 1 left, -1 none.
  std::array<int, 2> partnerHand{-1, -1};
  /// The nominal partner's place: the pose applied to a synthetic person's recording (which
  /// faces +x at the origin) to stand it facing the robot where this interaction was learned.
  Pose partnerPlace;
  /// Where the nominal partner's meeting palms (their middle, for two hands) are at the
  /// meeting (robot world): contactRadius in front of the robot's. NaN for Home Positioning.
  Eigen::Vector3d partnerMeetingPalm = Eigen::Vector3d::Constant(std::nan(""));
  /// The nominal partner's clip time at robot time t is t + partnerTimeShift [s].
  double partnerTimeShift = 0.0;
  double contactTime = 0.0;      ///< [s] robot time of the peak reach (the nominal contact)
  double closestExpected = 1e9;  ///< [m] the smallest d_r over both hands

  double duration() const noexcept { return targets.frameCount() / rateHz; }
  /// Targets at time t [s] (frame hold, clamped) into `out` (3 x markers) and `visible`.
  /// Real-time safe.
  void targetsAt(double t, Eigen::Ref<Eigen::Matrix3Xd> out,
                 std::span<std::uint8_t> visible) const noexcept;
  /// d_r of `side` at t [s], interpolated; 1e9 where the hand meets nothing. Real-time safe.
  double expectedDistance(Side side, double t) const noexcept;
};

/// The frame at which a palm path (one point per frame at rateHz) meets the partner's: the
/// middle of the last time it holds still away from home (a high five's top, where a slap or a
/// fist strike lands). Not the farthest reach: a slap raises the hand well above where it lands
/// on the partner's palm, and a high five swings forward before it rises. Falls back to the
/// farthest reach for a path that never holds still; 0 for fewer than 3 frames.
int meetingFrame(const std::vector<Eigen::Vector3d>& path, double rateHz);

struct PrimitiveReferenceOptions {
  unsigned robotSeed = 1;       ///< the synthetic person the robot's demonstrations come from
  unsigned partnerSeed = 2;     ///< the nominal partner
  ContactMotionParams contact;  ///< how the free runs (no partner) follow the targets
};

struct PrimitiveReferences {
  std::vector<PrimitiveReference> primitives;  ///< in mocap::interactionMotions() order
};

/// Builds all twelve. Throws std::invalid_argument when a robot marker is not in the set.
PrimitiveReferences buildPrimitiveReferences(const RobotModel& robot, const mocap::MarkerSet& set,
                                             const PrimitiveReferenceOptions& options = {});

}  // namespace mimetic
