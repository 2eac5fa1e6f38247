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

}  // namespace
}  // namespace mimetic
