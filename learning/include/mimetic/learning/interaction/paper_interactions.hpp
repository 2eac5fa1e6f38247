#pragma once
// The eight interaction primitives of sec. 6.4 and how a cooperative partner answers each of
// the twelve motion primitives (PAPER-NOTES: the repeated "Right Hand Low Five" read as the
// Left Hand Low Five). An interaction is the set of (robot motion, partner motion) pairs that
// make it: a request may come from either side, so Low Ten holds (Low Ten Request, Low Ten
// Answer) and (Low Ten Answer, Low Ten Request). The hand correspondence is not listed: it is
// measured (eq. 4, hand_correspondence.hpp) during learning by active involvement.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::interaction {

struct InteractionSpec {
  std::string name;  ///< the paper's name, e.g. "Right Hand High Five"
  std::vector<std::pair<mocap::Motion, mocap::Motion>> pairs;  ///< (robot, partner)
};

/// The eight of sec. 6.4, Home Positioning first.
const std::vector<InteractionSpec>& paperInteractions();

/// What a cooperative partner does when the other side performs `m`: the answer to a request,
/// the request an answer presupposes, the same motion for the symmetric ones (High Ten, the
/// high fives, Home Positioning).
mocap::Motion cooperativeAnswer(mocap::Motion m) noexcept;

/// Whether `m` asks the other side for an answer (Low Ten, the Low Fives, Fist Hitting): the
/// motions only the initiator of an interaction performs.
bool isRequest(mocap::Motion m) noexcept;

/// The motions a person starts an interaction with, for the other side to answer: the high
/// fives and the high ten, and the four requests (the simulated partner's repertoire, and the
/// held poses active involvement chains from).
const std::vector<mocap::Motion>& startingMotions();

/// One byte per label of mocap::interactionMotions(), 1 for the requests: what a robot that
/// answers (the partner initiates) never performs (TrackerOptions::excludedRobotActions).
std::vector<std::uint8_t> requestLabelMask();

/// The label of a motion primitive: its index in mocap::interactionMotions() (-1 if absent).
int motionLabel(mocap::Motion m) noexcept;

/// The index in paperInteractions() of the interaction containing (robot, partner), or -1.
int interactionOf(mocap::Motion robot, mocap::Motion partner) noexcept;

}  // namespace mimetic::interaction
