#include "mimetic/learning/interaction/paper_interactions.hpp"

#include <algorithm>

namespace mimetic::interaction {

using mocap::Motion;

const std::vector<InteractionSpec>& paperInteractions() {
  static const std::vector<InteractionSpec> specs = [] {
    auto both = [](Motion a, Motion b) {
      return std::vector<std::pair<Motion, Motion>>{{a, b}, {b, a}};
    };
    return std::vector<InteractionSpec>{
        {"Home Positioning", {{Motion::HomePositioning, Motion::HomePositioning}}},
        {"High Ten", {{Motion::HighTen, Motion::HighTen}}},
        {"Right Hand High Five", {{Motion::RightHandHighFive, Motion::RightHandHighFive}}},
        {"Left Hand High Five", {{Motion::LeftHandHighFive, Motion::LeftHandHighFive}}},
        {"Low Ten", both(Motion::LowTenRequest, Motion::LowTenAnswer)},
        {"Right Hand Low Five",
         both(Motion::RightHandLowFiveRequest, Motion::RightHandLowFiveAnswer)},
        {"Left Hand Low Five", both(Motion::LeftHandLowFiveRequest, Motion::LeftHandLowFiveAnswer)},
        {"Fist Hitting", both(Motion::FistHittingRequest, Motion::FistHittingAnswer)},
    };
  }();
  return specs;
}

Motion cooperativeAnswer(Motion m) noexcept {
  for (const InteractionSpec& spec : paperInteractions()) {
    for (const auto& [robot, partner] : spec.pairs) {
      if (robot == m) return partner;
    }
  }
  return Motion::HomePositioning;  // not an interaction motion: the partner stays at rest
}

bool isRequest(Motion m) noexcept {
  switch (m) {
    case Motion::LowTenRequest:
    case Motion::RightHandLowFiveRequest:
    case Motion::LeftHandLowFiveRequest:
    case Motion::FistHittingRequest:
      return true;
    default:
      return false;
  }
}

const std::vector<Motion>& startingMotions() {
  static const std::vector<Motion> v{
      Motion::HighTen,           Motion::RightHandHighFive,       Motion::LeftHandHighFive,
      Motion::LowTenRequest,     Motion::RightHandLowFiveRequest, Motion::LeftHandLowFiveRequest,
      Motion::FistHittingRequest};
  return v;
}

std::vector<std::uint8_t> requestLabelMask() {
  const std::vector<Motion>& all = mocap::interactionMotions();
  std::vector<std::uint8_t> mask(all.size(), 0);
  for (std::size_t l = 0; l < all.size(); ++l) mask[l] = isRequest(all[l]) ? 1 : 0;
  return mask;
}

int motionLabel(Motion m) noexcept {
  const std::vector<Motion>& all = mocap::interactionMotions();
  const auto it = std::find(all.begin(), all.end(), m);
  return it == all.end() ? -1 : static_cast<int>(it - all.begin());
}

int interactionOf(Motion robot, Motion partner) noexcept {
  const std::vector<InteractionSpec>& specs = paperInteractions();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    for (const auto& p : specs[i].pairs) {
      if (p.first == robot && p.second == partner) return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace mimetic::interaction
