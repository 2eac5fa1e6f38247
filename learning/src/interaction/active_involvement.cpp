#include "mimetic/learning/interaction/active_involvement.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <stdexcept>

#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/learning/interaction/rest_detector.hpp"
#include "mimetic/learning/interaction/return_detector.hpp"
#include "mimetic/learning/mocap/features.hpp"

namespace mimetic::interaction {

namespace {

using mocap::MarkerSequence;
using mocap::Motion;

constexpr double kRate = 100.0;  // the synthetic people's capture rate [Hz]

// The frame where one of `hands` reaches forward (+x) most; `which` and `hand` tell which
// marker and where.
int reachPeak(const MarkerSequence& s, std::initializer_list<int> hands, int& which,
              Eigen::Vector3d& hand) {
  int best = 0;
  double bestX = -1e9;
  for (int f = 0; f < s.frameCount(); ++f) {
    for (int m : hands) {
      if (s.isVisible(f, m) && s.position(f, m).x() > bestX) {
        bestX = s.position(f, m).x();
        best = f;
        which = m;
        hand = s.position(f, m);
      }
    }
  }
  return best;
}

// `clip` placed by `pose`, starting at `start` in a timeline of `total` frames, holding its
// first and last frames outside.
MarkerSequence onTimeline(const MarkerSequence& clip, const Pose& pose, int start, int total) {
  MarkerSequence out;
  out.labels = clip.labels;
  out.rateHz = clip.rateHz;
  out.resize(total, clip.markerCount());
  for (int f = 0; f < total; ++f) {
    const int g = std::clamp(f - start, 0, clip.frameCount() - 1);
    for (int i = 0; i < clip.markerCount(); ++i) {
      if (clip.isVisible(g, i)) out.set(f, i, pose * clip.position(g, i));
    }
  }
  return out;
}

// The partner's reaction is one motion primitive: its most frequent label other than Home.
// Other action labels in the episode are the recognizer's transients (the onset of a motion
// reads as another primitive for a few frames, the first frames of a stream before the windows
// fill): marked missing, so the interaction HMM learns the interaction, not the recognizer's
// slips. Home frames stay (they time the reaction).
void dropTransients(std::vector<int>& partner, int home) {
  std::vector<int> counts;
  for (int l : partner) {
    if (l < 0 || l == home) continue;
    if (l >= static_cast<int>(counts.size())) counts.resize(static_cast<std::size_t>(l) + 1, 0);
    ++counts[static_cast<std::size_t>(l)];
  }
  if (counts.empty()) return;
  const auto reaction =
      static_cast<int>(std::max_element(counts.begin(), counts.end()) - counts.begin());
  for (int& l : partner) {
    if (l >= 0 && l != home && l != reaction) l = hmm::DiscreteSequence::kMissing;
  }
}

}  // namespace

MarkerSequence cleanPerformance(Motion m, unsigned seed, const mocap::MarkerSet& set) {
  mocap::SynthesisOptions o = mocap::randomSubject(m, seed);
  o.variation.noise = 0.0;
  o.variation.occlusionRate = 0.0;
  o.variation.labelSwapProbability = 0.0;
  o.variation.placement = Pose();
  o.rateHz = kRate;
  return mocap::synthesize(o, set);
}

Correspondence simulatedMeeting(Motion m) noexcept {
  switch (m) {
    case Motion::HomePositioning:
      return Correspondence::None;
    case Motion::HighTen:
    case Motion::LowTenRequest:
    case Motion::LowTenAnswer:
      return Correspondence::Opposite;
    default:
      return Correspondence::Same;
  }
}

FacingPair facingPair(Motion selfMotion, unsigned selfSeed, Motion partnerMotion,
                      unsigned partnerSeed, Correspondence meeting, const mocap::MarkerSet& set,
                      const ActiveInvolvementOptions& options) {
  const int rh = set.index("r_hand"), lh = set.index("l_hand");
  if (rh < 0 || lh < 0) {
    throw std::invalid_argument("marker set '" + set.name + "' has no r_hand / l_hand markers");
  }
  const MarkerSequence self = cleanPerformance(selfMotion, selfSeed, set);
  const MarkerSequence other = cleanPerformance(partnerMotion, partnerSeed, set);
  int selfMarker = rh, otherMarker = rh;
  Eigen::Vector3d selfHand, otherHand;
  const int selfPeak = reachPeak(self, {rh, lh}, selfMarker, selfHand);
  Pose turn;
  turn.R = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  int otherPeak = 0;
  if (meeting == Correspondence::None) {
    otherPeak = reachPeak(other, {rh, lh}, otherMarker, otherHand);
    turn.p = Eigen::Vector3d(1.6, 0.0, 0.0);
  } else {
    const bool sameSide = meeting == Correspondence::Same;
    const int wanted = (selfMarker == rh) == sameSide ? rh : lh;
    otherPeak = reachPeak(other, {wanted}, otherMarker, otherHand);
    turn.p = selfHand + Eigen::Vector3d(0.04, 0.0, 0.0) - turn.R * otherHand;
  }

  // Peaks at the same time; the partner starts at least minReactionSeconds after self (self
  // starts later when the partner's motion takes longer to reach forward).
  const int rest = static_cast<int>(std::lround(options.restSeconds * kRate));
  const int reaction = static_cast<int>(std::lround(options.minReactionSeconds * kRate));
  FacingPair pair;
  pair.selfStart = rest + std::max(0, otherPeak + reaction - selfPeak);
  pair.selfEnd = pair.selfStart + self.frameCount();
  pair.partnerStart = pair.selfStart + selfPeak - otherPeak;
  pair.partnerEnd = pair.partnerStart + other.frameCount();
  const int total = std::max(pair.selfEnd, pair.partnerEnd) + rest;
  pair.self = onTimeline(self, Pose(), pair.selfStart, total);
  pair.partner = onTimeline(other, turn, pair.partnerStart, total);
  pair.partnerPlace = turn;
  return pair;
}

FacingPair chainedPair(const FacingPair& pair, Motion held, unsigned heldSeed,
                       const mocap::MarkerSet& set, const ActiveInvolvementOptions& options) {
  const int rh = set.index("r_hand"), lh = set.index("l_hand");
  if (rh < 0 || lh < 0) {
    throw std::invalid_argument("marker set '" + set.name + "' has no r_hand / l_hand markers");
  }
  const MarkerSequence before = cleanPerformance(held, heldSeed, set);
  int hand = rh;
  Eigen::Vector3d at;
  const int peak = reachPeak(before, {rh, lh}, hand, at);  // where the hands are held out
  // `held` whole after a rest, then its peak held for heldSeconds up to the partner's motion.
  const int rest = static_cast<int>(std::lround(options.restSeconds * kRate));
  const int hold = static_cast<int>(std::lround(options.heldSeconds * kRate));
  const int shift = std::max(0, rest + peak + hold - pair.partnerStart);
  const int heldStart = pair.partnerStart + shift - hold - peak;
  const int total = pair.partner.frameCount() + shift;
  const int blend = std::max(1, static_cast<int>(std::lround(options.blendSeconds * kRate)));
  FacingPair out = pair;
  out.selfStart += shift;
  out.selfEnd += shift;
  out.partnerStart += shift;
  out.partnerEnd += shift;
  out.self.resize(total, pair.self.markerCount());
  out.partner.resize(total, pair.partner.markerCount());
  for (int f = 0; f < total; ++f) {
    const int g = std::max(0, f - shift);  // the frame of the unchained pair
    for (int i = 0; i < pair.self.markerCount(); ++i) {
      if (pair.self.isVisible(g, i)) out.self.set(f, i, pair.self.position(g, i));
    }
    for (int i = 0; i < pair.partner.markerCount(); ++i) {
      const int h = std::clamp(f - heldStart, 0, peak);
      const bool heldSeen = before.isVisible(h, i);
      const Eigen::Vector3d heldAt = pair.partnerPlace * before.position(h, i);
      if (f < out.partnerStart) {
        if (heldSeen) out.partner.set(f, i, heldAt);
        continue;
      }
      if (!pair.partner.isVisible(g, i)) continue;
      // From the held pose into the motion, as the simulated partner blends (smoothstep).
      const double x = std::min(1.0, static_cast<double>(f - out.partnerStart) / blend);
      const double b = heldSeen ? x * x * (3.0 - 2.0 * x) : 1.0;
      out.partner.set(f, i, heldAt + b * (pair.partner.position(g, i) - heldAt));
    }
  }
  return out;
}

HandPaths handPaths(const FacingPair& pair, const mocap::MarkerSet& set) {
  const int rh = set.index("r_hand"), lh = set.index("l_hand"), pelvis = set.index("pelvis_rf");
  const Eigen::Vector3d origin = pelvis >= 0 && pair.self.isVisible(0, pelvis)
                                     ? pair.self.position(0, pelvis)
                                     : Eigen::Vector3d::Zero();
  HandPaths p;
  const auto at = [&](const MarkerSequence& s, int f, int m) {
    return s.isVisible(f, m) ? Eigen::Vector3d(s.position(f, m) - origin)
                             : Eigen::Vector3d::Constant(std::nan(""));
  };
  for (int f = 0; f < pair.self.frameCount(); ++f) {
    p.selfRight.push_back(at(pair.self, f, rh));
    p.selfLeft.push_back(at(pair.self, f, lh));
    p.partnerRight.push_back(at(pair.partner, f, rh));
    p.partnerLeft.push_back(at(pair.partner, f, lh));
  }
  return p;
}

std::vector<int> recognizePartner(const FacingPair& pair, const MotionPrimitiveLibrary& library,
                                  const mocap::MarkerSet& set) {
  const mocap::FeatureSequence features = mocap::extractFeatures(pair.partner, set);
  const hmm::Sequence obs = library.observations(features);
  OnlineMotionRecognizer recognizer(library);
  RestDetector rest(set);
  ReturnDetector drawnBack(set);
  const int step = std::max(1, library.decimation());
  const int home = motionLabel(Motion::HomePositioning);
  std::vector<int> labels(static_cast<std::size_t>(pair.partner.frameCount()), -1);
  for (int t = 0; t < obs.frames(); ++t) {
    const MotionEstimate& e = recognizer.update(obs, t);
    const std::uint8_t* mask =
        obs.mask.empty()
            ? nullptr
            : &obs.mask[static_cast<std::size_t>(t) * static_cast<std::size_t>(obs.dims())];
    const bool resting = rest.update(obs.values.col(t).data(), mask);
    const bool returning = drawnBack.update(obs.values.col(t).data(), mask);
    if (resting) drawnBack.reset();
    const int label = resting || returning                  ? home
                      : e.verdict == MotionVerdict::Known   ? e.label
                      : e.verdict == MotionVerdict::Unknown ? kUnknownLabel
                                                            : -1;
    for (int k = 0; k < step; ++k) {
      const std::size_t f = (static_cast<std::size_t>(t) * static_cast<std::size_t>(step)) +
                            static_cast<std::size_t>(k);
      if (f < labels.size()) labels[f] = label;
    }
  }
  return labels;
}

ActiveInvolvementData learnByActiveInvolvement(const MotionPrimitiveLibrary& library,
                                               const mocap::MarkerSet& set,
                                               const ActiveInvolvementOptions& options) {
  if (!(options.symbolRateHz > 0.0) || options.symbolRateHz > kRate || options.repetitions < 1 ||
      options.chainedRepetitions < 0 || !(options.heldSeconds >= 0.0) ||
      !(options.blendSeconds >= 0.0)) {
    throw std::invalid_argument(
        "active involvement: symbolRateHz must be in (0, 100], repetitions >= 1, "
        "chainedRepetitions, heldSeconds and blendSeconds >= 0");
  }
  const int home = motionLabel(Motion::HomePositioning);
  const int every = static_cast<int>(std::lround(kRate / options.symbolRateHz));
  ActiveInvolvementData data;
  std::vector<std::vector<Correspondence>> perMotion(mocap::interactionMotions().size());
  unsigned seed = options.seed;
  const std::vector<Motion>& from = startingMotions();
  std::size_t chains = 0;
  for (const InteractionSpec& spec : paperInteractions()) {
    data.names.push_back(spec.name);
    data.episodes.emplace_back();
    for (const auto& [robot, partner] : spec.pairs) {
      if (motionLabel(robot) < 0 || motionLabel(partner) < 0) {
        throw std::invalid_argument("active involvement: interaction '" + spec.name +
                                    "' needs a motion outside the library");
      }
      // Home Positioning straight from held hands is the last interaction's return, not a
      // reaction of its own (the return detector reads it as Home): not chained.
      const int chainedHere = partner == Motion::HomePositioning ? 0 : options.chainedRepetitions;
      for (int k = 0; k < options.repetitions + chainedHere; ++k) {
        // Step 1: the robot replays its primitive; step 2: the partner answers, from home or
        // (chained) straight from the hands it held out in another interaction.
        const bool chained = k >= options.repetitions;
        const FacingPair alone =
            facingPair(robot, seed, partner, seed + 5000, simulatedMeeting(robot), set, options);
        // The hands meet as in the pair alone (the held pose before is another interaction's).
        const Correspondence c = correspondenceType(handPaths(alone, set), options.contactRange);
        if (!chained) perMotion[static_cast<std::size_t>(motionLabel(robot))].push_back(c);
        const Motion held = chained ? from[chains++ % from.size()] : Motion::HomePositioning;
        const FacingPair pair =
            chained ? chainedPair(alone, held, seed + 5000, set, options) : alone;
        seed += 1;
        const std::vector<int> recognized = recognizePartner(pair, library, set);
        // What the held motion read as: in the reaction, those labels are the last interaction
        // lingering in the recognizer's window, not the reaction (unless it is the same motion).
        std::vector<std::uint8_t> lingering(mocap::interactionMotions().size(), 0);
        if (chained && held != partner) {
          for (int f = 0; f < pair.partnerStart; ++f) {
            const int l = recognized[static_cast<std::size_t>(f)];
            if (l >= 0 && l != home) lingering[static_cast<std::size_t>(l)] = 1;
          }
        }
        // Step 3's training sequence at the symbolic rate. Before a chained reaction, Home: the
        // interaction layer explains a short-cut's frames behind a lead-in of Home
        // (interaction_tracker.hpp).
        Episode e;
        for (int f = 0; f < pair.self.frameCount(); f += every) {
          const bool robotActs = f >= pair.selfStart && f < pair.selfEnd;
          const bool partnerActs = f >= pair.partnerStart && f < pair.partnerEnd;
          const int seen =
              chained && f < pair.partnerStart ? home : recognized[static_cast<std::size_t>(f)];
          e.robot.push_back(robotActs ? motionLabel(robot) : home);
          e.partner.push_back(seen >= 0 && lingering[static_cast<std::size_t>(seen)] == 0
                                  ? seen
                                  : hmm::DiscreteSequence::kMissing);
          e.correspondence.push_back(
              static_cast<int>(robotActs && partnerActs ? c : Correspondence::None));
          if (seen >= 0) {
            ++data.partnerFrames;
            data.partnerFramesRight += seen == (partnerActs ? motionLabel(partner) : home);
          }
        }
        if (options.dropTransientLabels) dropTransients(e.partner, home);
        data.episodes.back().push_back(std::move(e));
      }
    }
  }
  for (const auto& list : perMotion) {
    int same = 0, opposite = 0, none = 0;
    for (Correspondence c : list) {
      same += c == Correspondence::Same;
      opposite += c == Correspondence::Opposite;
      none += c == Correspondence::None;
    }
    data.measuredCorrespondence.push_back(none >= same && none >= opposite ? Correspondence::None
                                          : same >= opposite               ? Correspondence::Same
                                                             : Correspondence::Opposite);
  }
  return data;
}

}  // namespace mimetic::interaction
