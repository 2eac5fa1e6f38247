#include "mimetic/learning/interaction/interaction_primitives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace mimetic::interaction {

namespace {

using hmm::DiscreteSequence;

DiscreteSequence toSequence(const Episode& e, const std::string& name, int labels) {
  const int T = e.frames();
  if (static_cast<int>(e.partner.size()) != T || static_cast<int>(e.correspondence.size()) != T) {
    throw std::invalid_argument("interaction '" + name +
                                "': an episode's robot, partner and correspondence streams "
                                "differ in length");
  }
  DiscreteSequence s;
  s.symbols.resize(3, T);
  for (int t = 0; t < T; ++t) {
    const int v[3] = {e.robot[static_cast<std::size_t>(t)], e.partner[static_cast<std::size_t>(t)],
                      e.correspondence[static_cast<std::size_t>(t)]};
    const int limit[3] = {labels, labels, kCorrespondenceSymbols};
    for (int k = 0; k < 3; ++k) {
      if (v[k] != DiscreteSequence::kMissing && (v[k] < 0 || v[k] >= limit[k])) {
        throw std::invalid_argument("interaction '" + name + "': symbol " + std::to_string(v[k]) +
                                    " outside [0, " + std::to_string(limit[k]) + ") in stream " +
                                    std::to_string(k) + " at frame " + std::to_string(t));
      }
      s.symbols(k, t) = v[k];
    }
  }
  return s;
}

// Every emission probability at least `floor`, columns renormalized.
void floorEmissions(hmm::DiscreteHmm& m, double floor) {
  for (Eigen::MatrixXd& b : m.emissions) {
    b = b.cwiseMax(floor);
    for (Eigen::Index j = 0; j < b.cols(); ++j) b.col(j) /= b.col(j).sum();
  }
}

// The robot's action in an episode: its most frequent label other than Home (Home when it
// never leaves home). Episodes of one interaction with the same action form one variant.
int robotAction(const Episode& e, int home) {
  std::map<int, int> counts;
  for (int l : e.robot) {
    if (l != home && l != DiscreteSequence::kMissing) ++counts[l];
  }
  int best = home, most = 0;
  for (const auto& [label, n] : counts) {
    if (n > most) {
      most = n;
      best = label;
    }
  }
  return best;
}

}  // namespace

InteractionLibrary InteractionLibrary::train(const std::vector<std::string>& names,
                                             const std::vector<std::vector<Episode>>& episodes,
                                             int labels, int homeLabel,
                                             const InteractionTrainOptions& options) {
  if (names.size() != episodes.size() || names.empty()) {
    throw std::invalid_argument("interaction primitives: " + std::to_string(names.size()) +
                                " names for " + std::to_string(episodes.size()) +
                                " episode lists (need one list per name, at least one)");
  }
  if (labels < 1 || homeLabel < 0 || homeLabel >= labels) {
    throw std::invalid_argument("interaction primitives: home label " + std::to_string(homeLabel) +
                                " outside [0, " + std::to_string(labels) + ")");
  }
  InteractionLibrary lib;
  lib.names_ = names;
  lib.labels_ = labels;
  lib.home_ = homeLabel;
  hmm::DiscreteTrainOptions o;
  o.states = options.states;
  o.topology = hmm::Topology::LeftToRight;
  o.maxIterations = options.maxIterations;
  o.tolerance = options.tolerance;
  o.emissionPseudoCount = options.emissionPseudoCount;
  o.symbolsPerStream = {labels, labels, kCorrespondenceSymbols};
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (episodes[i].empty()) {
      throw std::invalid_argument("interaction '" + names[i] + "': no episodes to train from");
    }
    std::map<int, std::vector<DiscreteSequence>> variants;  // by the robot's action
    for (const Episode& e : episodes[i]) {
      variants[robotAction(e, homeLabel)].push_back(toSequence(e, names[i], labels));
    }
    for (const auto& [action, seqs] : variants) {
      hmm::DiscreteHmm m = hmm::train(seqs, o);  // step 3: EM (Rabiner 1989)
      floorEmissions(m, options.emissionFloor);
      lib.models_.push_back(std::move(m));
      lib.variantOf_.push_back(static_cast<int>(i));
      lib.robotActionOf_.push_back(action);
    }
  }
  double most = -1.0;
  for (std::size_t v = 0; v < lib.models_.size(); ++v) {
    const double mass = lib.models_[v].emissions[kRobotStream].row(homeLabel).mean();
    if (mass > most) {
      most = mass;
      lib.homeInteraction_ = lib.variantOf_[v];
    }
  }
  return lib;
}

InteractionDecision InteractionLibrary::decide(
    std::span<const int> partnerLabels, std::span<const std::uint8_t> excludedRobotActions) const {
  InteractionDecision d;
  const int T = static_cast<int>(partnerLabels.size());
  d.logLikelihoods = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(names_.size()),
                                               -std::numeric_limits<double>::infinity());
  if (T == 0) return d;
  DiscreteSequence s;
  s.symbols = hmm::SymbolMatrix::Constant(3, T, DiscreteSequence::kMissing);
  for (int t = 0; t < T; ++t) {
    const int l = partnerLabels[static_cast<std::size_t>(t)];
    if (l < 0 || l >= labels_) {
      throw std::invalid_argument("interaction recognition: partner label " + std::to_string(l) +
                                  " outside [0, " + std::to_string(labels_) + ")");
    }
    s.symbols(kPartnerStream, t) = l;  // the robot stream and the correspondence stay missing
  }
  // (eq. 5) per variant; an interaction scores as its best variant.
  std::vector<hmm::ForwardResult> fwd(models_.size());  // excluded variants stay empty
  std::vector<std::size_t> bestVariant(names_.size(), 0);
  for (std::size_t v = 0; v < models_.size(); ++v) {
    const int action = robotActionOf_[v];
    if (action >= 0 && static_cast<std::size_t>(action) < excludedRobotActions.size() &&
        excludedRobotActions[static_cast<std::size_t>(action)] != 0) {
      continue;
    }
    fwd[v] = hmm::forward(models_[v], s);
    const auto i = static_cast<Eigen::Index>(variantOf_[v]);
    if (fwd[v].logLikelihood > d.logLikelihoods[i]) {
      d.logLikelihoods[i] = fwd[v].logLikelihood;
      bestVariant[static_cast<std::size_t>(i)] = v;
    }
  }
  d.logLikelihoods.maxCoeff(&d.interaction);
  double second = -std::numeric_limits<double>::infinity();
  for (Eigen::Index m = 0; m < d.logLikelihoods.size(); ++m) {
    if (m != d.interaction) second = std::max(second, d.logLikelihoods[m]);
  }
  d.margin = d.logLikelihoods[d.interaction] - second;

  // Decoding (sec. 4.6) from the filtered state distribution at the last frame.
  const std::size_t variant = bestVariant[static_cast<std::size_t>(d.interaction)];
  const hmm::DiscreteHmm& model = models_[variant];
  const Eigen::VectorXd alpha = fwd[variant].alpha.col(T - 1);
  const Eigen::VectorXd robot = model.emissions[kRobotStream] * alpha;
  const Eigen::VectorXd corr = model.emissions[kCorrespondenceStream] * alpha;
  if (partnerLabels.back() == home_) {
    d.robotLabel = home_;
    d.correspondence = Correspondence::None;
    return d;
  }
  double best = -1.0;
  for (int l = 0; l < labels_; ++l) {
    if (l != home_ && robot[l] > best) {
      best = robot[l];
      d.robotLabel = l;
    }
  }
  d.correspondence = corr[static_cast<int>(Correspondence::Same)] >=
                             corr[static_cast<int>(Correspondence::Opposite)]
                         ? Correspondence::Same
                         : Correspondence::Opposite;
  return d;
}

}  // namespace mimetic::interaction
