// Learning interaction primitives by active involvement (sec. 4.4, Fig. 7) in simulation, end to
// end at the symbolic level: the robot replays each of the 12 primitives, a cooperative
// synthetic partner answers, the answer is recognized online, the hands' correspondence is
// measured, the eight interaction HMMs are trained from those episodes; then fresh people start
// interactions and the online strategy (recognizer -> tracker) picks the robot's answer.
#include <gtest/gtest.h>

#include <cstdio>

#include "marker_sets.hpp"
#include "mimetic/learning/interaction/active_involvement.hpp"
#include "mimetic/learning/interaction/interaction_tracker.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"

namespace mimetic::interaction {
namespace {

using mocap::Motion;

const MotionPrimitiveLibrary& motionLibrary() {
  static const MotionPrimitiveLibrary lib = MotionPrimitiveLibrary::train({});
  return lib;
}

const ActiveInvolvementData& involvement() {
  static const ActiveInvolvementData data = [] {
    ActiveInvolvementOptions o;
    o.repetitions = 2;
    return learnByActiveInvolvement(motionLibrary(), test::defaultMarkerSet(), o);
  }();
  return data;
}

InteractionLibrary interactionsOf(const ActiveInvolvementData& d) {
  return InteractionLibrary::train(d.names, d.episodes,
                                   static_cast<int>(mocap::interactionMotions().size()),
                                   motionLabel(Motion::HomePositioning));
}

// The robot's answer to the partner's motion that begins at 100 Hz frame `from` of `labels`: the
// last decision taken from there on (an early one on the motion's onset, which every motion
// shares with leaving home, is revised once the label settles), -1 if none. The firmware's
// tracker excludes the requests: the partner starts every interaction.
int answerFrom(const InteractionLibrary& lib, const std::vector<int>& labels, int from,
               bool excludeRequests = true) {
  TrackerOptions o;
  if (excludeRequests) o.excludedRobotActions = requestLabelMask();
  InteractionTracker tracker(lib, o);
  int answered = -1, last = motionLabel(Motion::HomePositioning);
  for (std::size_t f = 0; f < labels.size(); f += 10) {
    const int l = labels[f] == -1 ? last : labels[f];  // Pending: as before
    last = l;
    const StrategyDecision& s = tracker.update(l);
    if (static_cast<int>(f) >= from && s.changed && s.kind == StrategyDecision::Kind::Act) {
      answered = s.robotLabel;
    }
  }
  return answered;
}

// Fresh people start each interaction straight from the hands they held out in each other one:
// how many of the 7 x 6 x 2 the robot answers cooperatively.
int chainedAnswersRight(const InteractionLibrary& lib) {
  int right = 0;
  for (const Motion next : startingMotions()) {
    for (const Motion held : startingMotions()) {
      if (held == next) continue;
      for (unsigned person = 0; person < 2; ++person) {
        const FacingPair pair =
            chainedPair(facingPair(Motion::HomePositioning, 900 + person, next, 700 + person,
                                   Correspondence::None, test::defaultMarkerSet()),
                        held, 700 + person, test::defaultMarkerSet());
        const std::vector<int> labels =
            recognizePartner(pair, motionLibrary(), test::defaultMarkerSet());
        right += answerFrom(lib, labels, pair.partnerStart) == motionLabel(cooperativeAnswer(next));
      }
    }
  }
  return right;
}

TEST(ActiveInvolvement, EpisodesForEveryInteractionWithTheMeasuredCorrespondence) {
  const ActiveInvolvementData& d = involvement();
  ASSERT_EQ(d.names.size(), 8U);
  // Two from home per pair and, but for Home Positioning, seven chained from held hands.
  const ActiveInvolvementOptions defaults;
  for (std::size_t i = 0; i < d.names.size(); ++i) {
    const std::size_t chained = i == 0 ? 0U : static_cast<std::size_t>(defaults.chainedRepetitions);
    EXPECT_EQ(d.episodes[i].size(), paperInteractions()[i].pairs.size() * (2 + chained))
        << d.names[i];
  }
  std::printf("partner's reactions recognized online: %d of %d symbolic frames right (%.1f %%)\n",
              d.partnerFramesRight, d.partnerFrames,
              100.0 * d.partnerFramesRight / std::max(1, d.partnerFrames));
  const auto corr = [&](Motion m) {
    return d.measuredCorrespondence[static_cast<std::size_t>(motionLabel(m))];
  };
  for (Motion m : mocap::interactionMotions()) {
    std::printf("  %-30s %s\n", mocap::motionTitle(m), toString(corr(m)));
  }
  EXPECT_EQ(corr(Motion::RightHandHighFive), Correspondence::Same);
  EXPECT_EQ(corr(Motion::LeftHandHighFive), Correspondence::Same);
  EXPECT_EQ(corr(Motion::HighTen), Correspondence::Opposite);
  EXPECT_GT(d.partnerFramesRight, d.partnerFrames / 2);
}

TEST(ActiveInvolvement, FreshPeopleStartInteractionsAndTheRobotAnswers) {
  const InteractionLibrary lib = interactionsOf(involvement());
  int right = 0, rightAnyAction = 0, total = 0;
  for (Motion m : startingMotions()) {
    std::printf("  %-28s answered:", mocap::motionName(m));
    for (unsigned person = 0; person < 3; ++person) {
      // A person who has not been seen starts the interaction; the robot is at rest.
      const FacingPair pair = facingPair(Motion::HomePositioning, 900 + person, m, 700 + person,
                                         Correspondence::None, test::defaultMarkerSet());
      const std::vector<int> labels =
          recognizePartner(pair, motionLibrary(), test::defaultMarkerSet());
      const int answered = answerFrom(lib, labels, 0);
      const int anyAction = answerFrom(lib, labels, 0, false);
      ++total;
      right += answered == motionLabel(cooperativeAnswer(m));
      rightAnyAction += anyAction == motionLabel(cooperativeAnswer(m));
      std::printf(" %d (%d)", answered, anyAction);
    }
    std::printf("  (want %d)\n", motionLabel(cooperativeAnswer(m)));
  }
  std::printf(
      "fresh people starting an interaction, robot's answer right: %d of %d (%d with the "
      "requests allowed)\n",
      right, total, rightAnyAction);
  // Measured 21 of 21 (the firmware's tracker, requests excluded). With the requests allowed
  // 16: a Fist Hitting Request reads as the fist or low-five answer (test_motion_layer's
  // confusion table) and decodes to the robot requesting, and two high tens to the robot
  // requesting a low ten (a Low Ten Answer started from held hands reads as a high ten in
  // the chained episodes). 18 before the chained episodes.
  EXPECT_GE(right, 20);
  EXPECT_GE(rightAnyAction, 15);
}

// A chained partner holds its hands still (held), then blends into the next motion: before
// partnerStart the held motion's reach peak, from there the unchained pair's frames.
TEST(ActiveInvolvement, AChainedPairHoldsTheHeldHandsThenBlendsIntoTheMotion) {
  const mocap::MarkerSet& set = test::defaultMarkerSet();
  const FacingPair alone = facingPair(Motion::HomePositioning, 900, Motion::FistHittingRequest, 700,
                                      Correspondence::None, set);
  ActiveInvolvementOptions o;
  const FacingPair chained = chainedPair(alone, Motion::RightHandHighFive, 700, set, o);
  const int shift = chained.partnerStart - alone.partnerStart;
  EXPECT_GE(shift, 0);
  EXPECT_EQ(chained.partner.frameCount(), alone.partner.frameCount() + shift);
  EXPECT_EQ(chained.selfStart - alone.selfStart, shift);
  const int hand = set.index("r_hand");
  // Held still in the last 0.2 s before the motion, raised well above the rest pose.
  const Eigen::Vector3d held = chained.partner.position(chained.partnerStart - 1, hand);
  EXPECT_LT((chained.partner.position(chained.partnerStart - 20, hand) - held).norm(), 1e-9);
  EXPECT_GT(held.z() - alone.partner.position(alone.partnerStart, hand).z(), 0.3);
  // After the blend the frames are the unchained pair's.
  const int after = chained.partnerStart + static_cast<int>(o.blendSeconds * 100.0) + 1;
  EXPECT_LT(
      (chained.partner.position(after, hand) - alone.partner.position(after - shift, hand)).norm(),
      1e-9);
}

// Sec. 6.4's short-cuts, taught: the motion layer reads a motion started from held hands
// differently (a Fist Hitting Request after a high ten reads as itself, from home as the fist or
// low-five answer). Learned from home alone the interaction primitives miss those readings; the
// chained episodes teach them.
TEST(ActiveInvolvement, ChainedEpisodesTeachTheAnswersToShortCuts) {
  ActiveInvolvementOptions fromHome;
  fromHome.repetitions = 2;
  fromHome.chainedRepetitions = 0;
  const int withChains = chainedAnswersRight(interactionsOf(involvement()));
  const int without = chainedAnswersRight(interactionsOf(
      learnByActiveInvolvement(motionLibrary(), test::defaultMarkerSet(), fromHome)));
  std::printf(
      "fresh people chaining interactions, robot's answer right: %d of 84 (learned "
      "from home alone: %d)\n",
      withChains, without);
  // Measured 84 of 84; learned from home alone 77, the seven misses all a Fist Hitting Request
  // after held hands: four never answered, three answered as the high five or ten held before.
  EXPECT_GE(withChains, 82);
  EXPECT_GE(withChains - without, 4);
}

}  // namespace
}  // namespace mimetic::interaction
