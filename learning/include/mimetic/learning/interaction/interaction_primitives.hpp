#pragma once
// Interaction primitives (sec. 4.2, 4.4 step 3, 4.5, 4.6): left-to-right discrete HMMs over
// three symbol streams per frame -- the robot's motion-primitive label, the partner's recognized
// motion-primitive label and the hand-correspondence type -- trained by Baum-Welch from episodes
// of learning by active involvement.
//
// One HMM per role order ("variant") of an interaction, not one per interaction: Low Five is
// learned both as robot-requests/partner-answers and as robot-answers/partner-requests, and the
// streams are factorized given the state, so one left-to-right chain over both orders would mix
// them in every state and lose which robot label goes with which partner label (a partner's
// request would decode to "request" half the time). Episodes are grouped by the robot's action
// label; an interaction's likelihood is its best variant's, and decoding uses that variant. Online,
// only the partner's stream is known: the robot's stream and the correspondence are marginalized
// (recognition from partial observations), the interaction is the argmax of log P(O|lambda) (eq.
// 5), and the robot's motion primitive and the correspondence are decoded from the filtered state
// distribution at the end of the window. Not real-time code (the symbolic layer runs on its own
// thread at the recognition rate).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mimetic/learning/hmm/discrete_hmm.hpp"
#include "mimetic/learning/interaction/hand_correspondence.hpp"

namespace mimetic::interaction {

/// The three streams of an interaction primitive's observation.
inline constexpr int kRobotStream = 0;
inline constexpr int kPartnerStream = 1;
inline constexpr int kCorrespondenceStream = 2;

/// One episode at the symbolic rate: per frame the robot's label, the partner's recognized
/// label (motion-primitive indices) and the correspondence (Correspondence as int). Equal
/// lengths; hmm::DiscreteSequence::kMissing where a stream is unknown.
struct Episode {
  std::vector<int> robot, partner, correspondence;
  int frames() const noexcept { return static_cast<int>(robot.size()); }
};

struct InteractionTrainOptions {
  int states = 6;           ///< per interaction HMM (left-to-right)
  int maxIterations = 50;   ///< Baum-Welch
  double tolerance = 1e-4;  ///< relative log-likelihood gain that stops EM
  double emissionPseudoCount = 0.5;
  /// Floor on every emission probability after training, renormalized: a partner who does
  /// something never seen in that state must lower the likelihood, not make it -inf.
  double emissionFloor = 1e-3;
};

/// What recognition and decoding give for a window of the partner's labels.
struct InteractionDecision {
  int interaction = -1;            ///< argmax of the log-likelihoods; -1 without frames
  Eigen::VectorXd logLikelihoods;  ///< per interaction, log P(partner labels | lambda)
  double margin = 0.0;             ///< best minus second-best log-likelihood
  int robotLabel = -1;             ///< the robot's motion primitive to generate (sec. 4.6)
  Correspondence correspondence = Correspondence::None;
};

class InteractionLibrary {
 public:
  /// Trains one HMM per interaction from its episodes. `labels` is the number of motion
  /// primitives (the alphabet of the robot and partner streams), `homeLabel` the index of Home
  /// Positioning (the rest pose between interactions). Throws std::invalid_argument naming the
  /// interaction for an empty episode list, an episode with streams of unequal length or a
  /// label outside [0, labels), or names and episodes of different counts.
  static InteractionLibrary train(const std::vector<std::string>& names,
                                  const std::vector<std::vector<Episode>>& episodes, int labels,
                                  int homeLabel, const InteractionTrainOptions& options = {});

  /// Recognition from the partner's labels alone (sec. 4.5), then decoding (sec. 4.6): the
  /// robot label maximizes sum_j alpha_T(j) b_robot(l, j) over the labels other than Home
  /// (Home when the partner's last label is Home), the correspondence likewise (None only
  /// with a Home label). Throws std::invalid_argument for a label outside [0, labels).
  ///
  /// `excludedRobotActions` (empty, or one byte per label; non-zero = excluded) leaves out the
  /// variants whose robot action is such a label. Beyond the paper: a robot standing at home
  /// has requested nothing, so the variants where the robot requests and the partner answers
  /// cannot be what the partner is doing -- the partner is initiating (paper_interactions.hpp,
  /// requestLabels()). Without it a Fist Hitting Request the recognizer reads as its answer
  /// decodes to "the robot requests" and the robot answers a request with a request.
  InteractionDecision decide(std::span<const int> partnerLabels,
                             std::span<const std::uint8_t> excludedRobotActions = {}) const;

  /// One HMM per variant (role order) of an interaction; variantInteraction() maps them.
  const std::vector<hmm::DiscreteHmm>& models() const noexcept { return models_; }
  /// The interaction (index in names()) each model of models() belongs to.
  const std::vector<int>& variantInteraction() const noexcept { return variantOf_; }
  /// The robot's action label of each model of models() (what its episodes had the robot do).
  const std::vector<int>& variantRobotAction() const noexcept { return robotActionOf_; }
  const std::vector<std::string>& names() const noexcept { return names_; }
  int labels() const noexcept { return labels_; }
  int homeLabel() const noexcept { return home_; }
  /// The interaction of rest: the one whose robot stream puts the most mass on Home.
  int homeInteraction() const noexcept { return homeInteraction_; }

 private:
  std::vector<std::string> names_;
  std::vector<hmm::DiscreteHmm> models_;
  std::vector<int> variantOf_;      // per model: its interaction
  std::vector<int> robotActionOf_;  // per model: the robot's action label
  int labels_ = 0;
  int home_ = 0;
  int homeInteraction_ = 0;
};

}  // namespace mimetic::interaction
