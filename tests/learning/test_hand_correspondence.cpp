// Hand correspondence (eq. 4, chi_1 / chi_2 of sec. 4.4): on two synthetic people facing each
// other, a right-hand high five reads as same hands (chi_1 > chi_2) and a high ten as opposite
// hands (chi_2 > chi_1), as in the paper's Fig. 9; plus the arithmetic and the input checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "marker_sets.hpp"
#include "mimetic/learning/interaction/hand_correspondence.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::interaction {
namespace {

// The frame whose hand (r_hand, l_hand midpoint for two-hand motions) is farthest forward (+x).
int peakFrame(const mocap::MarkerSequence& s, int marker) {
  int best = 0;
  double bestX = -1e9;
  for (int f = 0; f < s.frameCount(); ++f) {
    if (s.isVisible(f, marker) && s.position(f, marker).x() > bestX) {
      bestX = s.position(f, marker).x();
      best = f;
    }
  }
  return best;
}

// `self` performs the motion at the origin facing +x; the partner, a different person, performs
// the same motion turned to face it, placed so that the two right hands meet at their peaks (the
// partner's clip shifted in time to match). Hands in the self's starting pelvis frame.
HandPaths facingPair(mocap::Motion motion, unsigned seed = 11) {
  const mocap::MarkerSet& set = test::defaultMarkerSet();
  mocap::SynthesisOptions a = mocap::randomSubject(motion, seed);
  mocap::SynthesisOptions b = mocap::randomSubject(motion, seed + 1000);
  for (auto* o : {&a, &b}) {
    o->variation.noise = 0.0;
    o->variation.occlusionRate = 0.0;
    o->variation.labelSwapProbability = 0.0;
    o->variation.placement = Pose();
  }
  const mocap::MarkerSequence self = mocap::synthesize(a, set);
  const mocap::MarkerSequence other = mocap::synthesize(b, set);
  const int rh = set.index("r_hand"), lh = set.index("l_hand"), pelvis = set.index("pelvis_rf");
  const int selfPeak = peakFrame(self, rh), otherPeak = peakFrame(other, rh);
  Pose turn;
  turn.R = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // A high five meets right hand to right hand; a high ten right hand to the partner's left.
  const int meetMarker = motion == mocap::Motion::HighTen ? lh : rh;
  turn.p = self.position(selfPeak, rh) + Eigen::Vector3d(0.04, 0, 0) -
           turn.R * other.position(peakFrame(other, meetMarker), meetMarker);
  const Eigen::Vector3d origin = self.position(0, pelvis);
  HandPaths p;
  const int shift = otherPeak - selfPeak;
  for (int f = 0; f < self.frameCount(); ++f) {
    const int g = std::clamp(f + shift, 0, other.frameCount() - 1);
    p.selfRight.push_back(self.position(f, rh) - origin);
    p.selfLeft.push_back(self.position(f, lh) - origin);
    p.partnerRight.push_back(turn * other.position(g, rh) - origin);
    p.partnerLeft.push_back(turn * other.position(g, lh) - origin);
  }
  return p;
}

TEST(HandCorrespondence, ARightHandHighFiveIsSameHands) {
  const CorrespondenceScores s =
      correspondenceScores(facingPair(mocap::Motion::RightHandHighFive), 0.01);
  std::printf("right hand high five: chi1 %.3f, chi2 %.3f (paper: 34.76, -66.11)\n", s.chi1,
              s.chi2);
  EXPECT_GT(s.chi1, s.chi2);
  EXPECT_EQ(classify(s), Correspondence::Same);
}

TEST(HandCorrespondence, AHighTenIsOppositeHands) {
  const CorrespondenceScores s = correspondenceScores(facingPair(mocap::Motion::HighTen), 0.01);
  std::printf("high ten: chi1 %.3f, chi2 %.3f (paper: 30.77, 323.26)\n", s.chi1, s.chi2);
  EXPECT_GT(s.chi2, s.chi1);
  EXPECT_EQ(classify(s), Correspondence::Opposite);
}

TEST(HandCorrespondence, TheClosestApproachDecidesForEveryPairOfPeople) {
  // 20 pairs of different people (height 1.55-1.90 m, speed and amplitude varied). The paper's
  // chi rule is reported; the closest-approach rule must hold for all.
  int chiSame = 0, chiOpposite = 0, same = 0, opposite = 0;
  double worstFive = 1e9, worstTen = 1e9;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const HandPaths fivePaths = facingPair(mocap::Motion::RightHandHighFive, seed);
    const HandPaths tenPaths = facingPair(mocap::Motion::HighTen, seed);
    const auto five = correspondenceScores(fivePaths, 0.01);
    const auto ten = correspondenceScores(tenPaths, 0.01);
    chiSame += classify(five) == Correspondence::Same;
    chiOpposite += classify(ten) == Correspondence::Opposite;
    worstFive = std::min(worstFive, five.chi1 - five.chi2);
    worstTen = std::min(worstTen, ten.chi2 - ten.chi1);
    same += correspondenceType(fivePaths) == Correspondence::Same;
    opposite += correspondenceType(tenPaths) == Correspondence::Opposite;
  }
  std::printf(
      "20 pairs, chi rule (eq. 4): high five same hands %d, high ten opposite %d "
      "(smallest margins %.3f, %.3f m^2 s); closest approach: %d and %d\n",
      chiSame, chiOpposite, worstFive, worstTen, same, opposite);
  EXPECT_EQ(chiSame, 20);
  EXPECT_GE(chiOpposite, 14);  // the weakness the closest-approach rule removes
  EXPECT_EQ(same, 20);
  EXPECT_EQ(opposite, 20);
}

TEST(HandCorrespondence, HandsThatNeverMeetHaveNoCorrespondence) {
  HandPaths p;
  for (int t = 0; t < 10; ++t) {
    p.selfRight.emplace_back(0.0, -0.2, 0.0);
    p.selfLeft.emplace_back(0.0, 0.2, 0.0);
    p.partnerRight.emplace_back(1.5, 0.2, 0.0);
    p.partnerLeft.emplace_back(1.5, -0.2, 0.0);
  }
  EXPECT_EQ(correspondenceType(p), Correspondence::None);
  p.selfRight.back() = {1.45, -0.2, 0.0};  // reaches the partner's left hand
  EXPECT_EQ(correspondenceType(p), Correspondence::Opposite);
  EXPECT_NEAR(closestApproach(p).rl, 0.05, 1e-12);
}

TEST(HandCorrespondence, Equation4AndTheIntegrals) {
  // Constant partner hands, the robot's right hand moving along +x at 1 m/s for 1 s.
  HandPaths p;
  for (int t = 0; t <= 10; ++t) {
    p.selfRight.emplace_back(0.1 * t, 0.0, 0.0);
    p.selfLeft.emplace_back(0.0, 1.0, 0.0);
    p.partnerRight.emplace_back(2.0, 0.0, 0.0);
    p.partnerLeft.emplace_back(0.0, 0.0, 3.0);
  }
  const CorrespondenceScores s = correspondenceScores(p, 0.1);
  EXPECT_DOUBLE_EQ(s.rr[0], 0.0);
  EXPECT_NEAR(s.rr[10], 2.0, 1e-12);  // (1, 0, 0) . (2, 0, 0) - 0
  EXPECT_NEAR(s.chi1, 1.0, 1e-12);    // int_0^1 2 t dt
  EXPECT_NEAR(s.chi2, 0.0, 1e-12);    // right . left = 0, left . right = 0
  EXPECT_EQ(classify(s), Correspondence::Same);
  // An occluded sample holds the last visible one.
  p.selfRight[5] = Eigen::Vector3d::Constant(std::nan(""));
  const CorrespondenceScores g = correspondenceScores(p, 0.1);
  EXPECT_NEAR(g.rr[5], 2.0 * 0.4, 1e-12);
}

TEST(HandCorrespondence, BadInputIsRefusedByName) {
  HandPaths p;
  EXPECT_THROW(correspondenceScores(p, 0.01), std::invalid_argument);
  p.selfRight = {Eigen::Vector3d::Zero()};
  p.selfLeft = {Eigen::Vector3d::Zero()};
  p.partnerRight = {Eigen::Vector3d::Zero()};
  p.partnerLeft = {Eigen::Vector3d::Constant(std::nan(""))};
  try {
    correspondenceScores(p, 0.01);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("partner's left hand is never visible"),
              std::string::npos);
  }
  p.partnerLeft = {Eigen::Vector3d::Zero()};
  EXPECT_THROW(correspondenceScores(p, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace mimetic::interaction
