// The online strategy over the human's label stream (interaction_tracker.hpp): interactions
// with Home Positioning between them, chained ones without it (the paper's two failures),
// unknown motions, and the decision delay.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "interaction_fixtures.hpp"
#include "mimetic/learning/interaction/interaction_tracker.hpp"

namespace mimetic::interaction {
namespace {

using mocap::Motion;

const InteractionLibrary& library() {
  static const InteractionLibrary lib = test::trainedLibrary();
  return lib;
}

int label(Motion m) {
  return motionLabel(m);
}

// A person's label stream: `frames` of each motion in turn, with a few wrong frames.
std::vector<int> stream(const std::vector<std::pair<Motion, int>>& parts, std::mt19937& rng,
                        double errorRate = 0.03) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int> out;
  for (const auto& [m, frames] : parts) {
    for (int t = 0; t < frames; ++t) {
      out.push_back(u(rng) < errorRate ? static_cast<int>(u(rng) * 12.0) % 12 : label(m));
    }
  }
  return out;
}

// The decisions (robot labels of Act decisions) a stream produces, in order, and their delays.
struct Decisions {
  std::vector<int> actedRobotLabels;
  std::vector<std::string> interactions;
  std::vector<long> delays;  // decision frame minus segment start
};
Decisions run(const std::vector<int>& labels) {
  InteractionTracker tracker(library());
  Decisions r;
  for (int l : labels) {
    const StrategyDecision& d = tracker.update(l);
    if (d.changed && d.kind == StrategyDecision::Kind::Act) {
      r.actedRobotLabels.push_back(d.robotLabel);
      r.interactions.push_back(library().names()[static_cast<std::size_t>(d.interaction)]);
      r.delays.push_back(d.decidedAt - d.segmentStart);
    }
  }
  return r;
}

TEST(InteractionTracker, InteractionsSeparatedByHomePositioning) {
  std::mt19937 rng(5);
  const Decisions r = run(stream({{Motion::HomePositioning, 10},
                                  {Motion::RightHandHighFive, 25},
                                  {Motion::HomePositioning, 10},
                                  {Motion::LowTenRequest, 25},
                                  {Motion::HomePositioning, 10}},
                                 rng, 0.0));
  ASSERT_EQ(r.interactions.size(), 2U);
  EXPECT_EQ(r.interactions[0], "Right Hand High Five");
  EXPECT_EQ(r.actedRobotLabels[0], label(Motion::RightHandHighFive));
  EXPECT_EQ(r.interactions[1], "Low Ten");
  EXPECT_EQ(r.actedRobotLabels[1], label(Motion::LowTenAnswer));
  for (long d : r.delays) EXPECT_EQ(d, 2);  // decided on the 3rd frame of the action (0.3 s)
}

TEST(InteractionTracker, ChainedInteractionsWithoutHomePositioningAreRecognized) {
  // Random pairs of interactions, the second started straight from the first (a short-cut), 3 %
  // of the frames misrecognized. Each must give its own decision, with the right robot label.
  std::mt19937 rng(7);
  const std::vector<Motion> starts{
      Motion::HighTen,           Motion::RightHandHighFive,       Motion::LeftHandHighFive,
      Motion::LowTenRequest,     Motion::RightHandLowFiveRequest, Motion::LeftHandLowFiveRequest,
      Motion::FistHittingRequest};
  int right = 0, total = 0;
  for (Motion a : starts) {
    for (Motion b : starts) {
      if (a == b) continue;
      const Decisions r = run(stream(
          {{Motion::HomePositioning, 10}, {a, 25}, {b, 25}, {Motion::HomePositioning, 10}}, rng));
      total += 2;
      if (r.actedRobotLabels.size() == 2) {  // exactly one decision per interaction
        right += r.actedRobotLabels.front() == label(cooperativeAnswer(a));
        right += r.actedRobotLabels.back() == label(cooperativeAnswer(b));
      }
    }
  }
  std::printf("chained interactions (no Home between): %d of %d decided right\n", right, total);
  EXPECT_GE(right, total * 98 / 100);
}

TEST(InteractionTracker, WithoutSegmentationAShortCutIsMissed) {
  // What the paper saw: one window over the whole stream, as a plain left-to-right model sees a
  // short-cut, finds the first interaction but not the second.
  const int home = label(Motion::HomePositioning);
  std::vector<int> labels(10, home);
  labels.insert(labels.end(), 25, label(Motion::RightHandHighFive));
  labels.insert(labels.end(), 12, label(Motion::FistHittingRequest));
  const InteractionDecision whole = library().decide(labels);
  EXPECT_NE(library().names()[static_cast<std::size_t>(whole.interaction)], "Fist Hitting");
  const Decisions r = run(labels);
  ASSERT_EQ(r.interactions.size(), 2U);
  EXPECT_EQ(r.interactions[1], "Fist Hitting");
  EXPECT_EQ(r.actedRobotLabels[1], label(Motion::FistHittingAnswer));
}

TEST(InteractionTracker, AnUnknownMotionKeepsTheRobotHome) {
  InteractionTracker tracker(library());
  for (int t = 0; t < 10; ++t) tracker.update(label(Motion::HomePositioning));
  for (int t = 0; t < 30; ++t) {
    const StrategyDecision& d = tracker.update(kUnknownLabel);
    EXPECT_EQ(d.kind, StrategyDecision::Kind::Unknown);
    EXPECT_EQ(d.robotLabel, label(Motion::HomePositioning));
  }
  // Back to a known motion: decided as usual.
  for (int t = 0; t < 5; ++t) tracker.update(label(Motion::HighTen));
  EXPECT_EQ(tracker.decision().kind, StrategyDecision::Kind::Act);
  EXPECT_EQ(tracker.decision().robotLabel, label(Motion::HighTen));
  EXPECT_EQ(tracker.decision().correspondence, Correspondence::Opposite);
}

TEST(InteractionTracker, AShortHomeDipDoesNotEndTheAction) {
  InteractionTracker tracker(library());
  for (int t = 0; t < 6; ++t) tracker.update(label(Motion::RightHandHighFive));
  const long decided = tracker.decision().decidedAt;
  tracker.update(label(Motion::HomePositioning));  // one misrecognized frame
  for (int t = 0; t < 6; ++t) tracker.update(label(Motion::RightHandHighFive));
  EXPECT_EQ(tracker.decision().kind, StrategyDecision::Kind::Act);
  EXPECT_EQ(tracker.decision().decidedAt, decided);  // the same decision, not a new one
  for (int t = 0; t < 3; ++t) tracker.update(label(Motion::HomePositioning));
  EXPECT_EQ(tracker.decision().kind, StrategyDecision::Kind::Rest);
}

TEST(InteractionTracker, BadLabelsAndOptionsAreRefused) {
  InteractionTracker tracker(library());
  EXPECT_THROW(tracker.update(12), std::invalid_argument);
  EXPECT_THROW(tracker.update(-1), std::invalid_argument);
  TrackerOptions o;
  o.decisionFrames = 0;
  EXPECT_THROW(InteractionTracker(library(), o), std::invalid_argument);
}

}  // namespace
}  // namespace mimetic::interaction
