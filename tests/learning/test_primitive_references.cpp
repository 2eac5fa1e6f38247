// The robot's primitives with their expected hand distances (primitive_references.hpp): every
// contact primitive brings the paired hands within the reshaping's reach (d_r below d_min at
// the nominal interaction), Home expects no contact, the correspondence pairs the hands, and a
// slap meets the partner's palm where it lands.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mimetic/learning/contact/primitive_references.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "paths.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

using mocap::Motion;

const PrimitiveReferences& references() {
  static const mocap::MarkerSet set =
      mocap::loadMarkerSet(test::source("config/markers/upper_body_20.yaml"));
  static const PrimitiveReferences refs = buildPrimitiveReferences(test::defaultRobot(), set);
  return refs;
}

TEST(PrimitiveReferences, EveryContactPrimitiveBringsThePairedHandsTogether) {
  const PrimitiveReferences& r = references();
  ASSERT_EQ(r.primitives.size(), mocap::interactionMotions().size());
  for (const PrimitiveReference& p : r.primitives) {
    std::printf(
        "  %-28s %.2f s, hands meet partner's %2d/%2d, closest d_r %.3f m, peak %.2f s, partner "
        "at %.2f %.2f %.2f\n",
        mocap::motionTitle(p.motion), p.duration(), p.partnerHand[0], p.partnerHand[1],
        p.closestExpected, p.contactTime, p.partnerPlace.p.x(), p.partnerPlace.p.y(),
        p.partnerPlace.p.z());
    EXPECT_GT(p.duration(), 1.0);
    if (p.motion == Motion::HomePositioning) {
      EXPECT_EQ(p.partnerHand[0], -1);
      EXPECT_GE(p.expectedDistance(Side::Right, 1.0), 1e8);
    } else {
      EXPECT_LT(p.closestExpected, 0.20) << mocap::motionTitle(p.motion);  // below d_min
    }
  }
  const auto& hf =
      r.primitives[static_cast<std::size_t>(interaction::motionLabel(Motion::RightHandHighFive))];
  EXPECT_EQ(hf.partnerHand[0], 0);  // right with right, the left hand meets nothing
  EXPECT_EQ(hf.partnerHand[1], -1);
  EXPECT_LT(hf.closestExpected, 0.08);
  const auto& ten =
      r.primitives[static_cast<std::size_t>(interaction::motionLabel(Motion::HighTen))];
  EXPECT_EQ(ten.partnerHand[0], 1);  // right with the partner's left
  EXPECT_EQ(ten.partnerHand[1], 0);
}

// A slap raises the hand well above the partner's palm, then lands on it: the meeting is the
// landing, so the partner, placed to be met there, stands on the floor (within 15 cm), not on
// a box under the top of the swing.
TEST(PrimitiveReferences, TheSlapsMeetThePartnersPalmWhereTheyLand) {
  const PrimitiveReferences& r = references();
  for (const Motion m :
       {Motion::LowTenAnswer, Motion::RightHandLowFiveAnswer, Motion::LeftHandLowFiveAnswer}) {
    const PrimitiveReference& p =
        r.primitives[static_cast<std::size_t>(interaction::motionLabel(m))];
    const int side = p.partnerHand[0] >= 0 ? 0 : 1;
    const int hand = p.targets.labelIndex(side == 0 ? "r_hand" : "l_hand");
    ASSERT_GE(hand, 0);
    int top = 0;
    for (int f = 0; f < p.targets.frameCount(); ++f) {
      if (p.targets.position(f, hand).z() > p.targets.position(top, hand).z()) top = f;
    }
    const int meet = static_cast<int>(p.contactTime * p.rateHz);
    std::printf("  %-26s hand's top %.2f s, meets at %.2f s, %.2f m lower; partner at z %.2f m\n",
                mocap::motionTitle(m), top / p.rateHz, p.contactTime,
                p.targets.position(top, hand).z() - p.targets.position(meet, hand).z(),
                p.partnerPlace.p.z());
    EXPECT_GT(meet, top) << mocap::motionTitle(m);
    EXPECT_GT(p.targets.position(top, hand).z() - p.targets.position(meet, hand).z(), 0.2);
    EXPECT_LT(std::abs(p.partnerPlace.p.z()), 0.15) << mocap::motionTitle(m);
  }
}

// A high five as the synthetic people do it: the palm swings forward at chest height (its
// farthest reach towards the robot), then rises to the top, holds, and returns. The meeting is
// the middle of the hold at the top: the simulated partner holds its hand there, and held at
// the forward swing it looked like a low request for 3 s.
TEST(MeetingFrame, IsTheMiddleOfTheLastHoldNotTheFarthestReach) {
  std::vector<Eigen::Vector3d> path;
  const Eigen::Vector3d home(0.0, 0.0, 0.8), forward(0.6, 0.0, 1.2), top(0.35, 0.0, 1.9);
  const auto move = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, int frames) {
    for (int f = 0; f < frames; ++f) {
      const double s = (f + 0.5) / frames;
      path.push_back(a + (s * s * (3.0 - 2.0 * s)) * (b - a));
    }
  };
  move(home, home, 20);
  move(home, forward, 40);
  move(forward, top, 40);
  move(top, top, 60);  // frames 100..159 hold still at the top
  move(top, home, 60);
  const int m = meetingFrame(path, 100.0);
  EXPECT_NEAR(m, 130, 8);
  EXPECT_GT(path[static_cast<std::size_t>(m)].z(), 1.85);
  // A path that never holds still meets at its farthest point from the start.
  std::vector<Eigen::Vector3d> sweep;
  for (int f = 0; f < 100; ++f) sweep.emplace_back(0.01 * f * (100 - f) / 50.0, 0.0, 0.0);
  EXPECT_NEAR(meetingFrame(sweep, 100.0), 50, 1);
  EXPECT_EQ(meetingFrame({home, top}, 100.0), 0);
}

}  // namespace
}  // namespace mimetic
