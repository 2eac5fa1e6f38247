#pragma once
// The online strategy of sec. 4.5-4.6 over the stream of the human's recognized motion
// primitives: which interaction the person has started, and so which motion primitive the
// robot performs and which hands are to meet.
//
// Beyond the paper (its two failures from a person who skipped Home Positioning between two
// interactions, sec. 6.4): the stream is cut into segments at every change of the human's
// label, Home to action and also action to another action, and each action segment is
// recognized on its own, behind a canonical lead-in of Home frames. A left-to-right interaction
// HMM so always sees the shape it was trained on (rest, then action), whether or not the person
// returned home in between. A short-cut therefore costs nothing but the usual decision delay.
//
// An unknown motion (the motion layer's Unknown label) is never an interaction: the robot stays
// home. Not real-time code: the symbolic thread calls update() at the symbolic rate.

#include <cstdint>
#include <vector>

#include "mimetic/learning/interaction/interaction_primitives.hpp"

namespace mimetic::interaction {

/// The label the motion layer gives a motion that is not in the library.
inline constexpr int kUnknownLabel = -2;

struct TrackerOptions {
  /// Frames an action label must last before the interaction is decided: 3 frames at 10 Hz
  /// (0.3 s) lets one misrecognized frame pass without a decision.
  int decisionFrames = 3;
  /// Home frames put in front of each segment (the models' rest phase before an action).
  int leadInFrames = 8;
  /// Longest action window kept [frames]; older frames of a long segment are dropped.
  int maxSegmentFrames = 60;
  /// Frames of Home that end an action segment (shorter dips are misrecognitions).
  int homeFramesToRest = 3;
};

struct StrategyDecision {
  enum class Kind : std::uint8_t {
    Rest,     ///< the person is at home (or nothing yet): the robot holds Home Positioning
    Pending,  ///< an action began, not yet long enough to decide
    Act,      ///< the interaction is decided: the robot performs robotLabel
    Unknown,  ///< the person does something the library does not know: the robot stays home
  };
  Kind kind = Kind::Rest;
  int interaction = -1;  ///< index in the library (Act)
  int robotLabel = -1;   ///< the robot's motion primitive (Act; Home otherwise)
  Correspondence correspondence = Correspondence::None;
  double margin = 0.0;    ///< log-likelihood margin of the decision
  long segmentStart = 0;  ///< frame at which the current segment began
  long decidedAt = -1;    ///< frame of the decision (Act)
  bool changed = false;   ///< this update changed the decision
};

class InteractionTracker {
 public:
  /// Keeps a reference to `library` (must outlive the tracker). Throws std::invalid_argument on
  /// non-positive options.
  InteractionTracker(const InteractionLibrary& library, const TrackerOptions& options = {});

  /// One symbolic frame with the human's label: a motion-primitive index, or kUnknownLabel.
  /// Throws std::invalid_argument for any other value.
  const StrategyDecision& update(int humanLabel);
  const StrategyDecision& decision() const noexcept { return decision_; }
  long frames() const noexcept { return frame_; }
  void reset();

 private:
  void startSegment(int label);
  const InteractionLibrary& lib_;
  TrackerOptions options_;
  StrategyDecision decision_;
  std::vector<int> segment_;  // the current action segment's labels
  int segmentLabel_ = -1;     // the label that opened it (-1: resting)
  int homeRun_ = 0;           // consecutive Home frames
  int candidate_ = -1;        // another action label seen while one is decided
  int candidateRun_ = 0;      // its consecutive frames
  long frame_ = 0;
};

}  // namespace mimetic::interaction
