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

TEST(ActiveInvolvement, EpisodesForEveryInteractionWithTheMeasuredCorrespondence) {
  const ActiveInvolvementData& d = involvement();
  ASSERT_EQ(d.names.size(), 8U);
  for (std::size_t i = 0; i < d.names.size(); ++i) {
    EXPECT_EQ(d.episodes[i].size(), paperInteractions()[i].pairs.size() * 2) << d.names[i];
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
  const ActiveInvolvementData& d = involvement();
  const InteractionLibrary lib = InteractionLibrary::train(
      d.names, d.episodes, static_cast<int>(mocap::interactionMotions().size()),
      motionLabel(Motion::HomePositioning));
  const std::vector<Motion> starts{
      Motion::HighTen,           Motion::RightHandHighFive,       Motion::LeftHandHighFive,
      Motion::LowTenRequest,     Motion::RightHandLowFiveRequest, Motion::LeftHandLowFiveRequest,
      Motion::FistHittingRequest};
  int right = 0, total = 0;
  for (Motion m : starts) {
    int rightHere = 0;
    std::printf("  %-28s answered:", mocap::motionName(m));
    for (unsigned person = 0; person < 3; ++person) {
      // A person who has not been seen starts the interaction; the robot is at rest.
      const FacingPair pair = facingPair(Motion::HomePositioning, 900 + person, m, 700 + person,
                                         Correspondence::None, test::defaultMarkerSet());
      const std::vector<int> labels =
          recognizePartner(pair, motionLibrary(), test::defaultMarkerSet());
      InteractionTracker tracker(lib);
      int answered = -1, last = motionLabel(Motion::HomePositioning);
      for (std::size_t f = 0; f < labels.size(); f += 10) {
        const int l = labels[f] == -1 ? last : labels[f];  // Pending: as before
        last = l;
        const StrategyDecision& s = tracker.update(l);
        // The robot follows the latest decision: an early one on the motion's onset (which
        // every motion shares with leaving home) is revised once the label settles.
        if (s.changed && s.kind == StrategyDecision::Kind::Act) answered = s.robotLabel;
      }
      ++total;
      right += answered == motionLabel(cooperativeAnswer(m));
      rightHere += answered == motionLabel(cooperativeAnswer(m));
      std::printf(" %d", answered);
    }
    std::printf("  (want %d; %d of 3)\n", motionLabel(cooperativeAnswer(m)), rightHere);
  }
  std::printf("fresh people starting an interaction, robot's answer right: %d of %d\n", right,
              total);
  // Measured 18 of 21: all but fist hitting, whose request the motion layer reads as the fist
  // or low-five answer (test_motion_layer's confusion table), so the answer decoded is wrong.
  EXPECT_GE(right, 17);
}

}  // namespace
}  // namespace mimetic::interaction
