#include "mimetic/learning/interaction/interaction_tracker.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mimetic::interaction {

InteractionTracker::InteractionTracker(const InteractionLibrary& library,
                                       const TrackerOptions& options)
    : lib_(library), options_(options) {
  if (options.decisionFrames < 1 || options.leadInFrames < 0 || options.maxSegmentFrames < 1 ||
      options.homeFramesToRest < 1) {
    throw std::invalid_argument(
        "interaction tracker: decisionFrames, maxSegmentFrames and homeFramesToRest must be >= 1, "
        "leadInFrames >= 0");
  }
  reset();
}

void InteractionTracker::reset() {
  decision_ = {};
  decision_.robotLabel = lib_.homeLabel();
  segment_.clear();
  segmentLabel_ = -1;
  homeRun_ = 0;
  candidate_ = -1;
  candidateRun_ = 0;
  frame_ = 0;
}

void InteractionTracker::startSegment(int label) {
  segment_.clear();
  candidate_ = -1;
  candidateRun_ = 0;
  segmentLabel_ = label;
  decision_ = {};
  decision_.kind = StrategyDecision::Kind::Pending;
  decision_.robotLabel = lib_.homeLabel();
  decision_.segmentStart = frame_;
  decision_.changed = true;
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
    candidateRun_ = 0;
    candidate_ = -1;
    if (segmentLabel_ >= 0 && homeRun_ < options_.homeFramesToRest) {
      segment_.push_back(label);  // a short dip: still the same action
    } else if (decision_.kind != StrategyDecision::Kind::Rest) {
      segmentLabel_ = -1;
      segment_.clear();
      const long start = frame_;
      decision_ = {};
      decision_.robotLabel = home;
      decision_.segmentStart = start;
      decision_.changed = true;
    }
  } else if (label == kUnknownLabel) {
    homeRun_ = 0;
    if (decision_.kind != StrategyDecision::Kind::Unknown) {
      segmentLabel_ = -1;
      segment_.clear();
      decision_ = {};
      decision_.kind = StrategyDecision::Kind::Unknown;
      decision_.robotLabel = home;
      decision_.segmentStart = frame_;
      decision_.changed = true;
    }
  } else {
    homeRun_ = 0;
    if (segmentLabel_ < 0) {
      startSegment(label);  // an action after rest or an unknown motion
    } else if (label != segmentLabel_ && decision_.kind == StrategyDecision::Kind::Pending) {
      segmentLabel_ = label;  // undecided: the segment is named by its latest label
    } else if (label != segmentLabel_) {
      // Another action label: a short-cut to the next interaction, or a misrecognized frame.
      // A new segment starts once the new label has lasted decisionFrames frames; until then
      // the frame counts as part of the current action (the HMMs tolerate a few wrong labels).
      candidateRun_ = label == candidate_ ? candidateRun_ + 1 : 1;
      candidate_ = label;
      if (candidateRun_ >= options_.decisionFrames) {
        const int run = candidateRun_;
        startSegment(label);
        segment_.assign(static_cast<std::size_t>(run - 1), label);
        decision_.segmentStart = frame_ - (run - 1);
      }
    } else {
      candidateRun_ = 0;
      candidate_ = -1;
    }
    segment_.push_back(label);
    if (static_cast<int>(segment_.size()) > options_.maxSegmentFrames) {
      segment_.erase(segment_.begin());
    }
    if (decision_.kind == StrategyDecision::Kind::Pending &&
        std::count(segment_.begin(), segment_.end(), segmentLabel_) >= options_.decisionFrames) {
      std::vector<int> window(static_cast<std::size_t>(options_.leadInFrames), home);
      window.insert(window.end(), segment_.begin(), segment_.end());
      const InteractionDecision d = lib_.decide(window);
      // Home Positioning while the person acts: too early to tell; decide on a later frame.
      if (d.interaction != lib_.homeInteraction()) {
        decision_.kind = StrategyDecision::Kind::Act;
        decision_.interaction = d.interaction;
        decision_.robotLabel = d.robotLabel;
        decision_.correspondence = d.correspondence;
        decision_.margin = d.margin;
        decision_.decidedAt = frame_;
        decision_.changed = true;
      }
    }
  }
  ++frame_;
  return decision_;
}

}  // namespace mimetic::interaction
