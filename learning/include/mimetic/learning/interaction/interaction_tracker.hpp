#pragma once
// The online strategy of sec. 4.5-4.6 over the stream of the human's recognized motion
// primitives: which interaction the person has started, and so which motion primitive the
// robot performs and which hands are to meet.
//
// Beyond the paper (its two failures from a person who skipped Home Positioning between two
// interactions, sec. 6.4): the tracker keeps the frames of the current action (since the person
// left home, or since the last short-cut) and the frames where the label changed. Each decision
// compares two explanations of the same frames: one interaction over all of them, or a split at
// a label change -- the frames before it one interaction, the frames after it another (each
// behind a canonical lead-in of Home frames, the models' rest phase), less a split penalty. A
// short-cut (the next interaction straight from the last) is explained best by the split, and
// the earlier frames are dropped; the onset of a motion, where the recognizer briefly reads
// another label, is explained best together with the motion it belongs to. A decision also waits
// for a margin between the best and the second interaction (or for a longest wait), so an
// ambiguous first 0.3 s does not commit the robot. An ongoing decision is revisited when a new
// label has lasted decisionFrames frames.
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
  /// Log-likelihood margin (nats) over the second interaction needed to decide ...
  double minMargin = 2.0;
  /// ... unless the decision has waited this many frames since it could first be taken.
  int maxWaitFrames = 7;
  /// Splits considered per decision: at the latest label changes.
  int maxWindows = 8;
  /// Log-likelihood cost (nats) of explaining the frames as two interactions instead of one.
  double splitPenalty = 5.0;
  /// Robot actions the decisions leave out (InteractionLibrary::decide; one byte per label,
  /// non-zero = excluded; empty: none). The firmware, whose partner starts every interaction
  /// while the robot stands at home, excludes the requests (requestLabelMask()).
  std::vector<std::uint8_t> excludedRobotActions;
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
  struct WindowChoice {
    InteractionDecision decision;
    long start = 0;  // frame where the decided interaction begins
    bool valid = false;
  };
  void toRest(StrategyDecision::Kind kind);
  void appendAction(int label);
  WindowChoice bestWindow() const;
  InteractionDecision decideFrames(long from, long to) const;  // [from, to) behind the lead-in
  void commit(const WindowChoice& c);
  const InteractionLibrary& lib_;
  TrackerOptions options_;
  StrategyDecision decision_;
  std::vector<int> action_;    // labels of the current action (bounded)
  std::vector<long> changes_;  // frames where a new action label run began, oldest first
  long actionStart_ = 0;       // frame of action_[0]
  bool acting_ = false;        // the person is away from home
  int homeRun_ = 0;            // consecutive Home frames
  int lastAction_ = -1;        // the latest non-Home label
  int run_ = 0;                // its consecutive frames (Home dips do not break it)
  int waited_ = 0;             // frames a Pending decision has waited for its margin
  long frame_ = 0;
};

}  // namespace mimetic::interaction
