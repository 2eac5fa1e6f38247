// Rest between interactions (rest_detector.hpp): still with the hands down is rest; moving, or
// holding a hand up (a high five) or forward (a low five), is not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "marker_sets.hpp"
#include "mimetic/learning/interaction/rest_detector.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::interaction {
namespace {

// A feature frame of a person standing with the hands at `rightHand` / `leftHand` (base frame),
// every other upper-body marker at a fixed place, plus noise.
std::vector<double> frame(const Eigen::Vector3d& rightHand, const Eigen::Vector3d& leftHand,
                          std::mt19937& rng, double noise = 0.002) {
  const mocap::MarkerSet& set = test::defaultMarkerSet();
  std::normal_distribution<double> n(0.0, noise);
  std::vector<double> f(
      static_cast<std::size_t>(mocap::kBaseFeatureDims + 3 * set.upperBody.size()), 0.0);
  f[3] = 1.0;  // identity quaternion
  for (std::size_t k = 0; k < set.upperBody.size(); ++k) {
    const std::string& id = set.markers[static_cast<std::size_t>(set.upperBody[k])].id;
    Eigen::Vector3d p(0.0, 0.0, 0.35);  // the trunk and head
    if (id == "r_shoulder") p = {0.0, -0.19, 0.45};
    if (id == "l_shoulder") p = {0.0, 0.19, 0.45};
    if (id == "r_hand") p = rightHand;
    if (id == "l_hand") p = leftHand;
    for (int a = 0; a < 3; ++a) f[mocap::kBaseFeatureDims + 3 * k + a] = p[a] + n(rng);
  }
  return f;
}

TEST(RestDetector, StillWithTheHandsDownIsRest) {
  RestDetector rest(test::defaultMarkerSet());
  std::mt19937 rng(1);
  const Eigen::Vector3d r(0.02, -0.22, -0.1), l(0.02, 0.22, -0.1);
  bool atRest = false;
  for (int t = 0; t < 29; ++t) atRest = rest.update(frame(r, l, rng).data(), nullptr);
  EXPECT_FALSE(atRest);  // not a full window yet
  atRest = rest.update(frame(r, l, rng).data(), nullptr);
  EXPECT_TRUE(atRest);
}

TEST(RestDetector, MovingHandsAreNotRest) {
  RestDetector rest(test::defaultMarkerSet());
  std::mt19937 rng(2);
  bool any = false;
  for (int t = 0; t < 100; ++t) {
    const double z = -0.1 + 0.002 * t;  // the hand rises at 0.2 m/s
    any = rest.update(frame({0.02, -0.22, z}, {0.02, 0.22, -0.1}, rng).data(), nullptr) || any;
  }
  EXPECT_FALSE(any);
}

TEST(RestDetector, AHeldHighFiveOrLowFiveIsNotRest) {
  std::mt19937 rng(3);
  for (const Eigen::Vector3d& hand : {Eigen::Vector3d(0.3, -0.2, 0.8),       // up: high five
                                      Eigen::Vector3d(0.45, -0.15, 0.0)}) {  // forward: low five
    RestDetector rest(test::defaultMarkerSet());
    bool any = false;
    for (int t = 0; t < 60; ++t) {
      any = rest.update(frame(hand, {0.02, 0.22, -0.1}, rng).data(), nullptr) || any;
    }
    EXPECT_FALSE(any) << hand.transpose();
  }
}

// The simulated partner's people (1.55-1.90 m, proportions +-5 %) back home after Home
// Positioning, held still for 0.5 s: every one is at rest. A tall, broad person's hands hang
// 0.28 m to the side and 0.1 m forward of the pelvis; at the first bound of 0.3 m
// (hand-to-base distance) the session's partner never rested and the interaction layer never
// saw the next interaction start.
TEST(RestDetector, EverySyntheticPersonBackHomeIsAtRest) {
  const mocap::MarkerSet& set = test::defaultMarkerSet();
  int resting = 0;
  double widest = 0.0;
  constexpr int kPeople = 40;
  for (unsigned seed = 1; seed <= kPeople; ++seed) {
    mocap::SynthesisOptions o = mocap::randomSubject(mocap::Motion::HomePositioning, seed);
    o.variation.occlusionRate = 0.0;
    o.variation.labelSwapProbability = 0.0;
    const mocap::MarkerSequence seq = mocap::synthesize(o, set);
    mocap::OnlineFeatureExtractor features(set);
    RestDetector rest(set);
    std::vector<Eigen::Vector3d> pos(static_cast<std::size_t>(seq.markerCount()));
    std::vector<std::uint8_t> vis(pos.size(), 1);
    std::vector<double> values(static_cast<std::size_t>(features.dims()));
    std::vector<std::uint8_t> mask(values.size());
    const int last = seq.frameCount() - 1;
    bool atRest = false;
    for (int f = 0; f <= last + 50; ++f) {
      for (int m = 0; m < seq.markerCount(); ++m) {
        pos[static_cast<std::size_t>(m)] = seq.position(std::min(f, last), m);
      }
      if (!features.update(pos.data(), vis.data(), values.data(), mask.data())) continue;
      atRest = rest.update(values.data(), mask.data());
    }
    const int rh = mocap::kBaseFeatureDims + 3 * [&] {
      for (std::size_t k = 0; k < set.upperBody.size(); ++k) {
        if (set.markers[static_cast<std::size_t>(set.upperBody[k])].id == "r_hand") {
          return static_cast<int>(k);
        }
      }
      return 0;
    }();
    widest = std::max(widest, std::hypot(values[static_cast<std::size_t>(rh)],
                                         values[static_cast<std::size_t>(rh + 1)]));
    resting += atRest ? 1 : 0;
    EXPECT_TRUE(atRest) << "person " << seed;
  }
  std::printf("%d of %d people back home at rest; widest hand %.3f m from the base\n", resting,
              kPeople, widest);
}

TEST(RestDetector, HiddenHandsAreNotRestAndBadOptionsAreRefused) {
  RestDetector rest(test::defaultMarkerSet());
  std::mt19937 rng(4);
  std::vector<std::uint8_t> mask(67, 1);
  const mocap::MarkerSet& set = test::defaultMarkerSet();
  for (std::size_t k = 0; k < set.upperBody.size(); ++k) {
    if (set.markers[static_cast<std::size_t>(set.upperBody[k])].id == "r_hand") {
      for (int a = 0; a < 3; ++a) mask[static_cast<std::size_t>(7 + 3 * k + a)] = 0;
    }
  }
  bool any = false;
  for (int t = 0; t < 40; ++t) {
    any =
        rest.update(frame({0.02, -0.22, -0.1}, {0.02, 0.22, -0.1}, rng).data(), mask.data()) || any;
  }
  EXPECT_FALSE(any);  // the right hand is not seen: no claim of rest
  RestOptions o;
  o.window = 1;
  EXPECT_THROW(RestDetector(test::defaultMarkerSet(), o), std::invalid_argument);
}

}  // namespace
}  // namespace mimetic::interaction
