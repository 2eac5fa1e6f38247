#include "mimetic/learning/interaction/interaction_tracker.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

namespace mimetic::interaction {

InteractionTracker::InteractionTracker(const InteractionLibrary& library,
                                       const TrackerOptions& options)
    : lib_(library), options_(options) {
  if (options.decisionFrames < 1 || options.leadInFrames < 0 || options.maxSegmentFrames < 1 ||
      options.homeFramesToRest < 1 || options.maxWaitFrames < 0 || options.maxWindows < 1 ||
      !(options.minMargin >= 0.0)) {
    throw std::invalid_argument(
        "interaction tracker: decisionFrames, maxSegmentFrames, homeFramesToRest and maxWindows "
        "must be >= 1, leadInFrames, maxWaitFrames and minMargin >= 0");
  }
  reset();
}

void InteractionTracker::reset() {
  decision_ = {};
  decision_.robotLabel = lib_.homeLabel();
  action_.clear();
  changes_.clear();
  actionStart_ = 0;
  acting_ = false;
  homeRun_ = 0;
  lastAction_ = -1;
  run_ = 0;
  waited_ = 0;
  frame_ = 0;
}

void InteractionTracker::toRest(StrategyDecision::Kind kind) {
  acting_ = false;
  action_.clear();
  changes_.clear();
  lastAction_ = -1;
  run_ = 0;
  waited_ = 0;
  decision_ = {};
  decision_.kind = kind;
  decision_.robotLabel = lib_.homeLabel();
  decision_.segmentStart = frame_;
  decision_.changed = true;
}

void InteractionTracker::appendAction(int label) {
  action_.push_back(label);
  if (static_cast<int>(action_.size()) > options_.maxSegmentFrames) {
    action_.erase(action_.begin());
    ++actionStart_;
    while (!changes_.empty() && changes_.front() < actionStart_) changes_.erase(changes_.begin());
  }
}

InteractionDecision InteractionTracker::decideFrames(long from, long to) const {
  std::vector<int> window(static_cast<std::size_t>(options_.leadInFrames), lib_.homeLabel());
  window.insert(window.end(), action_.begin() + (from - actionStart_),
                action_.begin() + (to - actionStart_));
  return lib_.decide(window, options_.excludedRobotActions);
}

InteractionTracker::WindowChoice InteractionTracker::bestWindow() const {
  const long end = actionStart_ + static_cast<long>(action_.size());
  WindowChoice best;
  // One interaction over all the frames of the action.
  const InteractionDecision whole = decideFrames(actionStart_, end);
  double bestScore = whole.logLikelihoods.maxCoeff();
  best.decision = whole;
  best.start = actionStart_;
  // Or a split at one of the latest label changes (a short-cut), at a cost.
  const auto first =
      changes_.size() - std::min(changes_.size(), static_cast<std::size_t>(options_.maxWindows));
  for (std::size_t k = first; k < changes_.size(); ++k) {
    const long at = changes_[k];
    if (at <= actionStart_) continue;
    const InteractionDecision after = decideFrames(at, end);
    if (after.interaction == lib_.homeInteraction()) continue;
    const double score = decideFrames(actionStart_, at).logLikelihoods.maxCoeff() +
                         after.logLikelihoods.maxCoeff() - options_.splitPenalty;
    if (score > bestScore) {
      bestScore = score;
      best.decision = after;
      best.start = at;
    }
  }
  // Home Positioning while the person acts: too early to tell.
  best.valid =
      best.decision.interaction >= 0 && best.decision.interaction != lib_.homeInteraction();
  return best;
}

void InteractionTracker::commit(const WindowChoice& c) {
  decision_.kind = StrategyDecision::Kind::Act;
  decision_.interaction = c.decision.interaction;
  decision_.robotLabel = c.decision.robotLabel;
  decision_.correspondence = c.decision.correspondence;
  decision_.margin = c.decision.margin;
  decision_.segmentStart = c.start;
  decision_.decidedAt = frame_;
  decision_.changed = true;
  waited_ = 0;
  // A short-cut: the frames before it belonged to the last interaction and are done with.
  const auto drop = static_cast<std::ptrdiff_t>(c.start - actionStart_);
  action_.erase(action_.begin(), action_.begin() + drop);
  actionStart_ = c.start;
  while (!changes_.empty() && changes_.front() <= actionStart_) changes_.erase(changes_.begin());
}

const StrategyDecision& InteractionTracker::update(int label) {
  if (label != kUnknownLabel && (label < 0 || label >= lib_.labels())) {
    throw std::invalid_argument("interaction tracker: label " + std::to_string(label) +
                                " is neither a motion primitive (0.." +
                                std::to_string(lib_.labels() - 1) + ") nor unknown");
  }
  decision_.changed = false;
  const int home = lib_.homeLabel();
  if (label == home) {
    ++homeRun_;
    if (acting_ && homeRun_ < options_.homeFramesToRest) {
      appendAction(label);  // a short dip: still the same action
    } else if (decision_.kind != StrategyDecision::Kind::Rest) {
      toRest(StrategyDecision::Kind::Rest);
    }
  } else if (label == kUnknownLabel) {
    homeRun_ = 0;
    if (decision_.kind != StrategyDecision::Kind::Unknown) {
      toRest(StrategyDecision::Kind::Unknown);
    }
  } else {
    homeRun_ = 0;
    if (!acting_) {  // an action after rest or an unknown motion
      toRest(StrategyDecision::Kind::Pending);
      acting_ = true;
      actionStart_ = frame_;
    }
    if (label != lastAction_) {
      changes_.push_back(frame_);
      lastAction_ = label;
      run_ = 0;
    }
    ++run_;
    appendAction(label);
    if (decision_.kind == StrategyDecision::Kind::Pending && run_ >= options_.decisionFrames) {
      const WindowChoice c = bestWindow();
      if (c.valid &&
          (c.decision.margin >= options_.minMargin || waited_ >= options_.maxWaitFrames)) {
        commit(c);
      } else {
        ++waited_;
      }
    } else if (decision_.kind == StrategyDecision::Kind::Act && run_ == options_.decisionFrames) {
      // A new label has lasted long enough: a short-cut to another interaction, or the motion
      // the onset belonged to. Revise only for a clear, different decision.
      const WindowChoice c = bestWindow();
      if (c.valid && c.decision.margin >= options_.minMargin &&
          (c.decision.interaction != decision_.interaction ||
           c.decision.robotLabel != decision_.robotLabel)) {
        commit(c);
      }
    }
  }
  ++frame_;
  return decision_;
}

}  // namespace mimetic::interaction
