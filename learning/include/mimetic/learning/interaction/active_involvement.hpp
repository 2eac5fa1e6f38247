#pragma once
// Learning interaction primitives by active involvement (sec. 4.4, Fig. 7, steps 1-3, 5) in
// simulation: for every motion primitive the robot replays it (step 1), a cooperative
// synthetic partner facing it reacts with the answer (step 2), the partner's reaction is
// recognized online with the motion primitives (the same recognizer the robot runs live), the
// hands' correspondence is measured, and the sequence of (robot label, recognized partner
// label, correspondence) becomes an episode of the interaction (step 3's training data).
// Beyond the paper: the partner also reacts straight from the hands it held out in another
// interaction (chained episodes, sec. 6.4's short-cuts), where the motion layer reads some
// reactions differently than from home.
//
// The robot's replay is represented by the replayed motion's markers (a synthetic performer of
// the primitive standing where the robot stands): what matters here is when the robot acts and
// where its hands go, which the marker controller follows closely (issue 4). Not real-time code.

#include <string>
#include <vector>

#include "mimetic/control/se3.hpp"
#include "mimetic/learning/interaction/hand_correspondence.hpp"
#include "mimetic/learning/interaction/interaction_primitives.hpp"
#include "mimetic/learning/interaction/interaction_tracker.hpp"
#include "mimetic/learning/interaction/motion_layer.hpp"
#include "mimetic/learning/mocap/marker_sequence.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::interaction {

struct ActiveInvolvementOptions {
  int repetitions = 3;         ///< episodes per robot motion primitive
  unsigned seed = 100;         ///< robot performers and partners are drawn from seeds from here
  double symbolRateHz = 10.0;  ///< rate of the interaction layer's frames
  double restSeconds = 1.0;    ///< rest (Home) before and after each episode
  /// The partner starts reacting at least this long after the robot starts [s].
  double minReactionSeconds = 0.3;
  /// Hands closer than this at their closest count as meeting (hand_correspondence.hpp) [m].
  double contactRange = 0.25;
  /// Mark the partner's labels other than Home and its reaction's (the most frequent action
  /// label of the episode) missing: the recognizer's transients at a motion's onset.
  bool dropTransientLabels = true;
  /// Further episodes per robot motion primitive in which the partner reacts straight from the
  /// held hands of another interaction, without returning home (sec. 6.4's short-cuts), as
  /// people who chain interactions do. The motion layer reads a reaction differently there: a
  /// Fist Hitting Request from home reads as the fist or low-five answer, after a high five or
  /// ten as itself, and the interaction learned from home alone never saw that reading (the
  /// robot did not answer). Each chains from the next of startingMotions()
  /// (paper_interactions.hpp), in turn; 7 is one from each. Short-cut experiments (17 minutes,
  /// seeds 1-3, cooperative answers), at these defaults 691 of 708 (held-out seeds 4-6: 701 of
  /// 704). Swept before the hold and the lingering labels were added: 0 -> 675, 3 -> 675, 7 -> 690,
  /// 14 -> 688; 5 repetitions from home with 7 chained 691, 10 with 14 690. Fewer than 7 leave out
  /// held poses, and a reading seen once decides by chance.
  int chainedRepetitions = 7;
  /// [s] the partner holds the last interaction's hands out this long before it reacts ...
  double heldSeconds = 1.0;
  /// [s] ... and blends from the held pose into the reaction (the simulated partner's blend).
  double blendSeconds = 0.4;
};

/// A synthetic person (mocap::randomSubject(m, seed)) performing `m` at 100 Hz without marker
/// noise, occlusions, label swaps or placement: a body, not a recording.
mocap::MarkerSequence cleanPerformance(mocap::Motion m, unsigned seed, const mocap::MarkerSet& set);

/// Two people (or the robot and a person) facing each other at 100 Hz in one world frame.
struct FacingPair {
  mocap::MarkerSequence self, partner;   ///< equal frame counts, rest added before and after
  int selfStart = 0, selfEnd = 0;        ///< frames where self performs its motion
  int partnerStart = 0, partnerEnd = 0;  ///< frames where the partner performs its motion
  Pose partnerPlace;                     ///< the partner's clip placed in the world by this
};

/// How the simulated partner, like a person who knows the interaction, meets the other's
/// hands in `m`: Opposite for the two-handed High Ten and Low Ten, Same for the high fives, low
/// fives and fist hitting, None for Home Positioning. Only the simulation uses this: the robot
/// measures the correspondence from the hands' paths (hand_correspondence.hpp).
Correspondence simulatedMeeting(mocap::Motion m) noexcept;

/// `self` performs `selfMotion` (seed `selfSeed`) facing +x at the origin; the partner
/// (`partnerSeed`) performs `partnerMotion` turned to face it, placed so that self's
/// most-forward hand and the partner's hand `meeting` pairs it with (Same: the same side;
/// Opposite: the other) meet, 4 cm apart, when both reach forward most; the peaks coincide in
/// time and the partner starts at least `minReactionSeconds` after self. `meeting` None stands
/// the partner 1.6 m away, no hands meeting. Noise-free markers.
FacingPair facingPair(mocap::Motion selfMotion, unsigned selfSeed, mocap::Motion partnerMotion,
                      unsigned partnerSeed, Correspondence meeting, const mocap::MarkerSet& set,
                      const ActiveInvolvementOptions& options = {});

/// `pair` with the partner performing `held` up to its reach peak and holding that pose for
/// `options.heldSeconds` until it starts its motion, then blending from the held pose into it
/// over `options.blendSeconds`: a short-cut from another interaction. Frames are added in front so
/// `held` is performed whole after a rest; self holds its first frame there.
FacingPair chainedPair(const FacingPair& pair, mocap::Motion held, unsigned heldSeed,
                       const mocap::MarkerSet& set, const ActiveInvolvementOptions& options = {});

/// The hands (r_hand, l_hand markers) of a pair, in self's starting pelvis frame.
HandPaths handPaths(const FacingPair& pair, const mocap::MarkerSet& set);

/// The partner's online-recognized label per 100 Hz frame (kUnknownLabel for Unknown, -1 while
/// Pending), as the robot's symbolic layer reports it live: Home while the partner rests or
/// draws a hand back (rest_detector.hpp, return_detector.hpp).
std::vector<int> recognizePartner(const FacingPair& pair, const MotionPrimitiveLibrary& library,
                                  const mocap::MarkerSet& set);

struct ActiveInvolvementData {
  std::vector<std::string> names;              ///< the interactions (paperInteractions order)
  std::vector<std::vector<Episode>> episodes;  ///< per interaction
  int partnerFrames = 0;                       ///< symbolic frames with a partner label
  int partnerFramesRight = 0;                  ///< ... equal to the partner's true motion
  /// The correspondence measured for each robot motion (interactionMotions order), by majority
  /// over its repetitions.
  std::vector<Correspondence> measuredCorrespondence;
};

/// Steps 1-3 and 5 for every motion primitive of `library`. Throws std::invalid_argument when
/// the library lacks a motion the paper's interactions need.
ActiveInvolvementData learnByActiveInvolvement(const MotionPrimitiveLibrary& library,
                                               const mocap::MarkerSet& set,
                                               const ActiveInvolvementOptions& options = {});

}  // namespace mimetic::interaction
