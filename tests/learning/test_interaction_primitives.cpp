// Interaction primitives (sec. 4.4 step 3, 4.5, 4.6) at the symbol level: the eight of sec. 6.4
// trained from episodes with random timing and recognition errors, recognized from the
// partner's labels alone (robot stream and correspondence missing), and decoded to the robot's
// motion primitive and the hand correspondence.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "interaction_fixtures.hpp"
#include "mimetic/learning/interaction/interaction_primitives.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"

namespace mimetic::interaction {
namespace {

using mocap::Motion;

using test::correspondenceOf;
using test::episode;
using test::trainedLibrary;

TEST(InteractionPrimitives, EveryInteractionIsRecognizedFromThePartnersLabelsAlone) {
  const InteractionLibrary lib = trainedLibrary();
  // 8 interactions; the four request/answer interactions have a variant per role order.
  ASSERT_EQ(lib.names().size(), 8U);
  ASSERT_EQ(lib.models().size(), 12U);
  ASSERT_EQ(lib.variantInteraction().size(), 12U);
  std::mt19937 rng(99);
  int right = 0, total = 0;
  for (std::size_t i = 1; i < paperInteractions().size(); ++i) {  // Home is tested below
    for (const auto& [robot, partner] : paperInteractions()[i].pairs) {
      for (int k = 0; k < 10; ++k) {
        const Episode e = episode(robot, partner, rng);
        // Decide while the partner acts: up to the middle of its action.
        std::vector<int> seen;
        for (int t = 0; t < e.frames(); ++t) {
          seen.push_back(e.partner[static_cast<std::size_t>(t)]);
          if (e.robot[static_cast<std::size_t>(t)] != motionLabel(Motion::HomePositioning) &&
              e.partner[static_cast<std::size_t>(t)] == motionLabel(partner) && seen.size() > 20) {
            break;
          }
        }
        const InteractionDecision d = lib.decide(seen);
        ++total;
        right += d.interaction == static_cast<int>(i) && d.robotLabel == motionLabel(robot) &&
                 d.correspondence == correspondenceOf(robot);
      }
    }
  }
  std::printf("interaction recognized and decoded (robot label and correspondence) in %d of %d\n",
              right, total);
  EXPECT_GE(right, total * 98 / 100);
}

TEST(InteractionPrimitives, APartnerAtRestIsHomePositioningAndTheRobotStaysHome) {
  const InteractionLibrary lib = trainedLibrary();
  const int home = motionLabel(Motion::HomePositioning);
  const std::vector<int> resting(30, home);
  const InteractionDecision d = lib.decide(resting);
  EXPECT_EQ(lib.names()[static_cast<std::size_t>(d.interaction)], "Home Positioning");
  EXPECT_EQ(d.robotLabel, home);
  EXPECT_EQ(d.correspondence, Correspondence::None);
}

TEST(InteractionPrimitives, TheAnswerToARequestIsDecodedFromThePartnersRequest) {
  const InteractionLibrary lib = trainedLibrary();
  const int home = motionLabel(Motion::HomePositioning);
  std::vector<int> partner(8, home);
  for (int t = 0; t < 12; ++t) partner.push_back(motionLabel(Motion::LowTenRequest));
  const InteractionDecision d = lib.decide(partner);
  EXPECT_EQ(lib.names()[static_cast<std::size_t>(d.interaction)], "Low Ten");
  EXPECT_EQ(d.robotLabel, motionLabel(Motion::LowTenAnswer));
  EXPECT_EQ(d.correspondence, Correspondence::Opposite);
  EXPECT_GT(d.margin, 0.0);
}

// A partner's Fist Hitting Request reads as the answer in part (its held fist looks like the
// answer's strike), in learning by active involvement too. A partner starting with what reads
// as the answer then decodes, alone, to "the robot requests": a robot standing at home has
// requested nothing, and with the requests excluded it answers.
TEST(InteractionPrimitives, ARobotThatRequestedNothingAnswersWhatReadsAsAnAnswer) {
  const int request = motionLabel(Motion::FistHittingRequest);
  const int answer = motionLabel(Motion::FistHittingAnswer);
  const InteractionLibrary lib = trainedLibrary(7, [&](Episode& e, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int& l : e.partner) {
      if (l == request && u(rng) < 0.4) l = answer;  // the recognizer's confusion
    }
  });
  ASSERT_EQ(lib.variantRobotAction().size(), lib.models().size());
  const int home = motionLabel(Motion::HomePositioning);
  std::vector<int> partner(8, home);
  for (int t = 0; t < 12; ++t) partner.push_back(answer);
  const InteractionDecision alone = lib.decide(partner);
  EXPECT_EQ(lib.names()[static_cast<std::size_t>(alone.interaction)], "Fist Hitting");
  EXPECT_EQ(alone.robotLabel, request);
  const std::vector<std::uint8_t> requests = requestLabelMask();
  const InteractionDecision answering = lib.decide(partner, requests);
  EXPECT_EQ(lib.names()[static_cast<std::size_t>(answering.interaction)], "Fist Hitting");
  EXPECT_EQ(answering.robotLabel, answer);
  // A partner's request is answered as before.
  std::vector<int> lowTen(8, home);
  for (int t = 0; t < 12; ++t) lowTen.push_back(motionLabel(Motion::LowTenRequest));
  EXPECT_EQ(lib.decide(lowTen, requests).robotLabel, motionLabel(Motion::LowTenAnswer));
  int excluded = 0;
  for (Motion m : mocap::interactionMotions()) excluded += isRequest(m) ? 1 : 0;
  EXPECT_EQ(excluded, 4);
  EXPECT_EQ(requests[static_cast<std::size_t>(request)], 1);
  EXPECT_EQ(requests[static_cast<std::size_t>(answer)], 0);
}

TEST(InteractionPrimitives, BadInputIsRefusedByName) {
  std::mt19937 rng(3);
  Episode bad = episode(Motion::HighTen, Motion::HighTen, rng);
  bad.partner.pop_back();
  try {
    InteractionLibrary::train({"High Ten"}, {{bad}}, 12, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("interaction 'High Ten'"), std::string::npos);
  }
  EXPECT_THROW(InteractionLibrary::train({"A"}, {{}}, 12, 0), std::invalid_argument);
  EXPECT_THROW(InteractionLibrary::train({"A", "B"},
                                         {{episode(Motion::HighTen, Motion::HighTen, rng)}}, 12, 0),
               std::invalid_argument);
  const InteractionLibrary lib = trainedLibrary();
  const std::vector<int> wrong{0, 12};
  EXPECT_THROW(lib.decide(wrong), std::invalid_argument);
}

TEST(PaperInteractions, EightInteractionsCoverTheTwelveMotionsAndAnswers) {
  EXPECT_EQ(paperInteractions().size(), 8U);
  int covered = 0;
  for (Motion m : mocap::interactionMotions()) {
    const Motion a = cooperativeAnswer(m);
    EXPECT_GE(interactionOf(m, a), 0) << mocap::motionName(m);
    EXPECT_EQ(cooperativeAnswer(a), m) << mocap::motionName(m);  // the answer's answer
    ++covered;
  }
  EXPECT_EQ(covered, 12);
  EXPECT_EQ(cooperativeAnswer(Motion::LowTenRequest), Motion::LowTenAnswer);
  EXPECT_EQ(cooperativeAnswer(Motion::Squat), Motion::HomePositioning);  // not an interaction
  EXPECT_EQ(motionLabel(Motion::Squat), -1);
}

}  // namespace
}  // namespace mimetic::interaction
