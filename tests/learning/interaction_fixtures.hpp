#pragma once
// Label-level fixtures of the interaction tests: episodes as learning by active involvement
// yields them (random timing, a few misrecognized partner frames) and a library trained on them.
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mimetic/learning/interaction/active_involvement.hpp"
#include "mimetic/learning/interaction/interaction_primitives.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"

namespace mimetic::interaction::test {

using mocap::Motion;

inline constexpr double kRate = 10.0;  // symbolic frames per second

// How a cooperative partner meets the robot's hands in each motion (active_involvement.hpp).
inline Correspondence correspondenceOf(Motion m) {
  return simulatedMeeting(m);
}

// One episode as learning by active involvement yields it: Home, the robot's motion, the
// partner's reaction starting a little later, Home again; a few partner frames misrecognized.
inline Episode episode(Motion robot, Motion partner, std::mt19937& rng, double errorRate = 0.05) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int pre = static_cast<int>(kRate * (0.5 + u(rng)));
  const int action = static_cast<int>(kRate * (2.0 + u(rng)));
  const int delay = static_cast<int>(kRate * (0.3 + 0.5 * u(rng)));
  const int post = static_cast<int>(kRate * (0.5 + u(rng)));
  const int T = pre + action + delay + post;
  const int home = motionLabel(Motion::HomePositioning);
  Episode e;
  for (int t = 0; t < T; ++t) {
    const bool robotActs = t >= pre && t < pre + action;
    const bool partnerActs = t >= pre + delay && t < pre + delay + action;
    e.robot.push_back(robotActs ? motionLabel(robot) : home);
    int p = partnerActs ? motionLabel(partner) : home;
    if (u(rng) < errorRate) p = static_cast<int>(u(rng) * 12.0) % 12;
    e.partner.push_back(p);
    e.correspondence.push_back(static_cast<int>(robotActs && partnerActs ? correspondenceOf(robot)
                                                                         : Correspondence::None));
  }
  return e;
}

// `alter` may change each episode before training (a recognizer's confusion, say).
inline InteractionLibrary trainedLibrary(
    unsigned seed = 1, const std::function<void(Episode&, std::mt19937&)>& alter = {}) {
  std::mt19937 rng(seed);
  std::vector<std::string> names;
  std::vector<std::vector<Episode>> episodes;
  for (const InteractionSpec& spec : paperInteractions()) {
    names.push_back(spec.name);
    episodes.emplace_back();
    for (int k = 0; k < 6; ++k) {
      for (const auto& [r, p] : spec.pairs) {
        Episode e = episode(r, p, rng);
        if (alter) alter(e, rng);
        episodes.back().push_back(std::move(e));
      }
    }
  }
  return InteractionLibrary::train(names, episodes, 12, motionLabel(Motion::HomePositioning));
}

}  // namespace mimetic::interaction::test
