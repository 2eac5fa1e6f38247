// Discrete multi-stream HMMs (sec. 4.2, 4.4): forward, Viterbi and posteriors against brute force
// over every state path; missing streams against the model without them; Baum-Welch properties
// (monotone, topology kept); uniform-segmentation counts; every validation branch; recognition of
// sampled sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mimetic/learning/hmm/discrete_hmm.hpp"

namespace mimetic::hmm {
namespace {

using Index = Eigen::Index;

constexpr Topology kTopologies[] = {Topology::LeftToRight, Topology::Periodic, Topology::Ergodic};
constexpr int kMissing = DiscreteSequence::kMissing;

/// A random model: transition and start probabilities on the allowed entries only.
DiscreteHmm randomModel(Topology topology, int n, const std::vector<int>& symbols,
                        std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.05, 1.0);
  const auto allowed = allowedTransitions(topology, n);
  const auto starts = allowedStarts(topology, n);
  DiscreteHmm h;
  h.topology = topology;
  h.pi = Eigen::VectorXd::Zero(n);
  h.A = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < n; ++i) {
    if (starts(i)) h.pi(i) = u(rng);
    for (Index j = 0; j < n; ++j) {
      if (allowed(i, j)) h.A(i, j) = u(rng);
    }
    h.A.row(i) /= h.A.row(i).sum();
  }
  h.pi /= h.pi.sum();
  for (const int k : symbols) {
    Eigen::MatrixXd e(k, n);
    for (Index j = 0; j < n; ++j) {
      for (Index r = 0; r < k; ++r) e(r, j) = u(rng);
      e.col(j) /= e.col(j).sum();
    }
    h.emissions.push_back(e);
  }
  validate(h);
  return h;
}

/// Uniformly random symbols, each element missing with probability `missing`.
DiscreteSequence randomSequence(const std::vector<int>& symbols, int frames, double missing,
                                std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  DiscreteSequence s;
  s.symbols.resize(static_cast<Index>(symbols.size()), frames);
  for (int t = 0; t < frames; ++t) {
    for (std::size_t k = 0; k < symbols.size(); ++k) {
      std::uniform_int_distribution<int> pick(0, symbols[k] - 1);
      s.symbols(static_cast<Index>(k), t) = u(rng) < missing ? kMissing : pick(rng);
    }
  }
  return s;
}

/// P(o_t | state), written independently of the library: a product over observed streams.
double emission(const DiscreteHmm& h, const DiscreteSequence& s, int state, int t) {
  double p = 1.0;
  for (int k = 0; k < h.streams(); ++k) {
    const int v = s.symbols(k, t);
    if (v != kMissing) p *= h.emissions[static_cast<std::size_t>(k)](v, state);
  }
  return p;
}

struct BruteForce {
  double likelihood = 0.0;  ///< P(O|λ), summed over paths
  Eigen::MatrixXd gamma;    ///< N x T, unnormalized P(q_t = j, O|λ)
  double bestJoint = -1.0;  ///< max over paths of P(O, Q|λ)
  std::vector<int> bestPath;
};

/// Enumerates all N^T paths in probability space (tiny models only).
BruteForce bruteForce(const DiscreteHmm& h, const DiscreteSequence& s) {
  const int n = h.states(), t = s.frames();
  BruteForce r;
  r.gamma = Eigen::MatrixXd::Zero(n, t);
  std::vector<int> q(static_cast<std::size_t>(t), 0);
  while (true) {
    double p = h.pi(q[0]) * emission(h, s, q[0], 0);
    for (int c = 1; c < t; ++c) {
      const auto cu = static_cast<std::size_t>(c);
      p *= h.A(q[cu - 1], q[cu]) * emission(h, s, q[cu], c);
    }
    r.likelihood += p;
    for (int c = 0; c < t; ++c) r.gamma(q[static_cast<std::size_t>(c)], c) += p;
    if (p > r.bestJoint) {
      r.bestJoint = p;
      r.bestPath = q;
    }
    int c = t - 1;
    while (c >= 0 && ++q[static_cast<std::size_t>(c)] == n) q[static_cast<std::size_t>(c--)] = 0;
    if (c < 0) break;
  }
  return r;
}

TEST(DiscreteHmm, ForwardEqualsBruteForceSumOverPaths) {
  std::mt19937_64 rng(11);
  const std::vector<int> symbols = {3, 2, 4};
  for (const Topology topology : kTopologies) {
    for (int trial = 0; trial < 4; ++trial) {
      const DiscreteHmm h = randomModel(topology, 3, symbols, rng);
      const DiscreteSequence s = randomSequence(symbols, 6, 0.3, rng);
      const BruteForce b = bruteForce(h, s);
      ASSERT_GT(b.likelihood, 0.0);
      EXPECT_NEAR(logLikelihood(h, s), std::log(b.likelihood), 1e-10) << topologyName(topology);
      const ForwardResult f = forward(h, s);
      for (Index c = 0; c < f.alpha.cols(); ++c) EXPECT_NEAR(f.alpha.col(c).sum(), 1.0, 1e-12);
    }
  }
}

TEST(DiscreteHmm, ViterbiEqualsBruteForceArgmax) {
  std::mt19937_64 rng(12);
  const std::vector<int> symbols = {4, 3};
  for (const Topology topology : kTopologies) {
    for (int trial = 0; trial < 4; ++trial) {
      const DiscreteHmm h = randomModel(topology, 3, symbols, rng);
      const DiscreteSequence s = randomSequence(symbols, 6, 0.2, rng);
      const BruteForce b = bruteForce(h, s);
      const ViterbiResult v = viterbi(h, s);
      EXPECT_NEAR(v.logProbability, std::log(b.bestJoint), 1e-10);
      EXPECT_EQ(v.path, b.bestPath) << topologyName(topology);
    }
  }
}

TEST(DiscreteHmm, PosteriorsMatchBruteForce) {
  std::mt19937_64 rng(13);
  const std::vector<int> symbols = {3, 3};
  for (const Topology topology : kTopologies) {
    const DiscreteHmm h = randomModel(topology, 3, symbols, rng);
    const DiscreteSequence s = randomSequence(symbols, 5, 0.25, rng);
    const BruteForce b = bruteForce(h, s);
    const Posteriors p = posteriors(h, s);
    EXPECT_LT((p.gamma - b.gamma / b.likelihood).cwiseAbs().maxCoeff(), 1e-12);
    // xi summed over t has total mass T - 1.
    EXPECT_NEAR(p.xiSum.sum(), s.frames() - 1.0, 1e-10);
  }
}

TEST(DiscreteHmm, MissingStreamEqualsTheModelWithoutIt) {
  std::mt19937_64 rng(14);
  const std::vector<int> symbols = {4, 3, 5};
  for (const Topology topology : kTopologies) {
    const DiscreteHmm h = randomModel(topology, 4, symbols, rng);
    DiscreteSequence s = randomSequence(symbols, 30, 0.1, rng);
    s.symbols.row(1).setConstant(kMissing);  // stream 1 never observed
    DiscreteHmm reduced = h;
    reduced.emissions.erase(reduced.emissions.begin() + 1);
    DiscreteSequence r;
    r.symbols.resize(2, s.frames());
    r.symbols.row(0) = s.symbols.row(0);
    r.symbols.row(1) = s.symbols.row(2);
    const double full = logLikelihood(h, s), without = logLikelihood(reduced, r);
    EXPECT_NEAR(full, without, 1e-12 * std::abs(without)) << topologyName(topology);
    EXPECT_EQ(viterbi(h, s).path, viterbi(reduced, r).path);
  }
}

TEST(DiscreteHmm, FramesWithEveryStreamMissingOnlyCarryTransitions) {
  std::mt19937_64 rng(15);
  const std::vector<int> symbols = {3, 2};
  const DiscreteHmm h = randomModel(Topology::Ergodic, 3, symbols, rng);
  DiscreteSequence s = randomSequence(symbols, 8, 0.0, rng);
  s.symbols.setConstant(kMissing);
  // The transition probabilities of all paths sum to 1.
  EXPECT_NEAR(logLikelihood(h, s), 0.0, 1e-12);
  EXPECT_EQ(emissionLogProbabilities(h, s).cwiseAbs().maxCoeff(), 0.0);
  // With some frames fully missing, the forward pass is still the brute-force sum.
  s = randomSequence(symbols, 6, 0.0, rng);
  s.symbols.col(2).setConstant(kMissing);
  s.symbols.col(3).setConstant(kMissing);
  EXPECT_NEAR(logLikelihood(h, s), std::log(bruteForce(h, s).likelihood), 1e-10);
}

TEST(DiscreteHmm, EmptySequenceAndImpossibleSymbols) {
  std::mt19937_64 rng(16);
  DiscreteHmm h = randomModel(Topology::LeftToRight, 2, {2}, rng);
  DiscreteSequence empty;
  empty.symbols.resize(1, 0);
  EXPECT_EQ(logLikelihood(h, empty), 0.0);
  h.emissions[0] << 1.0, 1.0, 0.0, 0.0;  // symbol 1 is impossible in every state
  DiscreteSequence s;
  s.symbols.resize(1, 3);
  s.symbols << 0, 1, 0;
  EXPECT_EQ(logLikelihood(h, s), -std::numeric_limits<double>::infinity());
  EXPECT_THROW(posteriors(h, s), std::domain_error);
}

TEST(DiscreteHmmTraining, EmNeverDecreasesTheLogLikelihood) {
  const std::vector<int> symbols = {4, 3, 2};
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    std::mt19937_64 rng(seed);
    const Topology topology = kTopologies[seed % 3];
    const DiscreteHmm truth = randomModel(topology, 4, symbols, rng);
    std::vector<DiscreteSequence> data;
    for (int k = 0; k < 4; ++k) {
      DiscreteSequence s = sample(truth, 40, rng).sequence;
      std::bernoulli_distribution drop(0.15);
      for (Index t = 0; t < s.symbols.cols(); ++t) {
        for (Index r = 0; r < s.symbols.rows(); ++r) {
          if (drop(rng)) s.symbols(r, t) = kMissing;
        }
      }
      data.push_back(s);
    }
    DiscreteTrainOptions o;
    o.states = 4;
    o.topology = topology;
    o.symbolsPerStream = symbols;
    o.maxIterations = 30;
    o.tolerance = 0.0;
    TrainReport rep;
    const DiscreteHmm m = train(data, o, &rep);
    validate(m);
    ASSERT_EQ(rep.logLikelihood.size(), static_cast<std::size_t>(rep.iterations) + 1);
    for (std::size_t i = 1; i < rep.logLikelihood.size(); ++i) {
      EXPECT_GE(rep.logLikelihood[i],
                rep.logLikelihood[i - 1] - 1e-9 * std::abs(rep.logLikelihood[i - 1]))
          << "seed " << seed << " iteration " << i;
    }
    // The report's last entry is the returned model's likelihood.
    double total = 0.0;
    for (const DiscreteSequence& s : data) total += logLikelihood(m, s);
    EXPECT_NEAR(total, rep.logLikelihood.back(), 1e-9 * std::abs(total));
  }
}

TEST(DiscreteHmmTraining, TransitionsOutsideTheTopologyStayExactlyZero) {
  std::mt19937_64 rng(21);
  const std::vector<int> symbols = {5, 3};
  for (const Topology topology : {Topology::LeftToRight, Topology::Periodic}) {
    // Data from an ergodic model, so EM would use forbidden transitions if it could.
    const DiscreteHmm truth = randomModel(Topology::Ergodic, 5, symbols, rng);
    std::vector<DiscreteSequence> data;
    for (int k = 0; k < 3; ++k) data.push_back(sample(truth, 60, rng).sequence);
    DiscreteTrainOptions o;
    o.states = 5;
    o.topology = topology;
    o.symbolsPerStream = symbols;
    o.maxIterations = 20;
    const DiscreteHmm m = train(data, o);
    const auto allowed = allowedTransitions(topology, 5);
    const auto starts = allowedStarts(topology, 5);
    for (Index i = 0; i < 5; ++i) {
      if (!starts(i)) {
        EXPECT_EQ(m.pi(i), 0.0);
      }
      for (Index j = 0; j < 5; ++j) {
        if (!allowed(i, j)) {
          EXPECT_EQ(m.A(i, j), 0.0) << i << " -> " << j;
        }
      }
    }
  }
}

TEST(DiscreteHmmTraining, ConvergesByRelativeGainAndCountsIterations) {
  std::mt19937_64 rng(22);
  const DiscreteHmm truth = randomModel(Topology::LeftToRight, 3, {4}, rng);
  std::vector<DiscreteSequence> data;
  for (int k = 0; k < 5; ++k) data.push_back(sample(truth, 50, rng).sequence);
  DiscreteTrainOptions o;
  o.states = 3;
  o.symbolsPerStream = {4};
  o.maxIterations = 500;
  o.tolerance = 1e-6;
  TrainReport rep;
  train(data, o, &rep);
  ASSERT_TRUE(rep.converged);
  ASSERT_GE(rep.logLikelihood.size(), 2U);
  const double last = rep.logLikelihood.back(),
               prev = rep.logLikelihood[rep.logLikelihood.size() - 2];
  EXPECT_LT(last - prev, o.tolerance * std::abs(prev));
  o.maxIterations = 0;
  train(data, o, &rep);
  EXPECT_EQ(rep.iterations, 0);
  EXPECT_EQ(rep.logLikelihood.size(), 1U);
  EXPECT_FALSE(rep.converged);
}

TEST(DiscreteHmmTraining, UniformSegmentationCounts) {
  // Two sequences of 4 frames over 2 states: frames 0-1 are state 0, frames 2-3 state 1.
  DiscreteSequence a, b;
  a.symbols.resize(2, 4);
  a.symbols << 0, 0, 1, 2,  //
      1, kMissing, 0, 0;
  b.symbols.resize(2, 4);
  b.symbols << 0, 1, 2, 2,  //
      1, 1, kMissing, kMissing;
  DiscreteTrainOptions o;
  o.states = 2;
  o.symbolsPerStream = {3, 2};
  o.emissionPseudoCount = 0.0;
  o.initialTransitionPseudoCount = 1.0;
  DiscreteHmm m = initializeUniform({a, b}, o);
  validate(m);
  // Stream 0, state 0 saw symbols {0, 0, 0, 1}; state 1 saw {1, 2, 2, 2}.
  EXPECT_DOUBLE_EQ(m.emissions[0](0, 0), 0.75);
  EXPECT_DOUBLE_EQ(m.emissions[0](1, 0), 0.25);
  EXPECT_EQ(m.emissions[0](2, 0), 0.0);
  EXPECT_DOUBLE_EQ(m.emissions[0](2, 1), 0.75);
  // Stream 1: state 0 saw {1, 1, 1}, state 1 saw {0, 0}; missing frames counted nowhere.
  EXPECT_EQ(m.emissions[1](1, 0), 1.0);
  EXPECT_EQ(m.emissions[1](0, 1), 1.0);
  // Transitions: 0->0 twice, 0->1 twice, 1->1 twice, each plus the pseudo-count 1.
  EXPECT_DOUBLE_EQ(m.A(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(m.A(0, 1), 0.5);
  EXPECT_EQ(m.A(1, 1), 1.0);
  EXPECT_EQ(m.pi(0), 1.0);
  // A pseudo-count leaves no symbol at probability 0.
  o.emissionPseudoCount = 0.5;
  m = initializeUniform({a, b}, o);
  for (const Eigen::MatrixXd& e : m.emissions) EXPECT_GT(e.minCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(m.emissions[0](2, 0), 0.5 / 5.5);
}

TEST(DiscreteHmmRecognition, PicksTheGeneratingModelAmongThree) {
  // Three left-to-right primitives over (robot label, partner label, hand type); recognition with
  // the robot's own label missing, as at interaction time (sec. 4.4).
  std::mt19937_64 rng(31);
  const std::vector<int> symbols = {6, 6, 3};
  std::vector<DiscreteHmm> truths, trained;
  for (int m = 0; m < 3; ++m) {
    DiscreteHmm h = randomModel(Topology::LeftToRight, 4, symbols, rng);
    // Sharpen the emissions so the primitives differ clearly.
    for (Eigen::MatrixXd& e : h.emissions) {
      e = e.array().pow(4.0).matrix();
      for (Index j = 0; j < e.cols(); ++j) e.col(j) /= e.col(j).sum();
    }
    truths.push_back(h);
  }
  DiscreteTrainOptions o;
  o.states = 4;
  o.symbolsPerStream = symbols;
  o.maxIterations = 50;
  for (const DiscreteHmm& h : truths) {
    std::vector<DiscreteSequence> data;
    for (int k = 0; k < 10; ++k) data.push_back(sample(h, 40, rng).sequence);
    trained.push_back(train(data, o));
  }
  int correct = 0, total = 0;
  for (int m = 0; m < 3; ++m) {
    for (int k = 0; k < 10; ++k) {
      DiscreteSequence s = sample(truths[static_cast<std::size_t>(m)], 40, rng).sequence;
      s.symbols.row(0).setConstant(kMissing);
      const Recognition r = recognize(trained, s);
      ASSERT_EQ(r.logLikelihoods.size(), 3);
      EXPECT_EQ(r.logLikelihoods.maxCoeff(), r.logLikelihoods(r.best));
      correct += r.best == m ? 1 : 0;
      ++total;
    }
  }
  EXPECT_GE(correct, total - 1) << correct << " of " << total;
  EXPECT_EQ(recognize({}, randomSequence(symbols, 3, 0.0, rng)).best, -1);
}

TEST(DiscreteHmm, SampleFollowsTheModel) {
  std::mt19937_64 rng(41);
  const DiscreteHmm h = randomModel(Topology::LeftToRight, 3, {3, 2}, rng);
  const DiscreteSample s = sample(h, 2000, rng);
  ASSERT_EQ(s.sequence.frames(), 2000);
  ASSERT_EQ(s.sequence.streams(), 2);
  EXPECT_EQ(s.states.front(), 0);  // left-to-right starts in state 0
  for (std::size_t t = 1; t < s.states.size(); ++t) EXPECT_LE(s.states[t - 1], s.states[t]);
  EXPECT_GE(s.sequence.symbols.minCoeff(), 0);
  EXPECT_LT(s.sequence.symbols.row(1).maxCoeff(), 2);
  EXPECT_THROW(sample(h, -1, rng), std::invalid_argument);
}

// ---- every validation branch --------------------------------------------------------------------

/// Expects std::invalid_argument whose message contains `needle`.
template <class F>
void expectInvalid(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

DiscreteHmm goodModel() {
  std::mt19937_64 rng(51);
  return randomModel(Topology::LeftToRight, 3, {3, 2}, rng);
}

TEST(DiscreteHmmErrors, ValidateNamesEachProblem) {
  DiscreteHmm h = goodModel();
  validate(h);
  h.pi.resize(0);
  expectInvalid([&] { validate(h); }, "no states");
  h = goodModel();
  h.A = Eigen::MatrixXd::Identity(2, 2);
  expectInvalid([&] { validate(h); }, "A must be N x N");
  h = goodModel();
  h.emissions.clear();
  expectInvalid([&] { validate(h); }, "no emission streams");
  h = goodModel();
  h.pi(0) = std::numeric_limits<double>::quiet_NaN();
  expectInvalid([&] { validate(h); }, "pi(0) is not a probability");
  h = goodModel();
  h.pi << 0.5, 0.5, 0.0;
  expectInvalid([&] { validate(h); }, "pi(1) is outside the left_to_right topology");
  h = goodModel();
  h.A(0, 0) = -0.1;
  expectInvalid([&] { validate(h); }, "A(0, 0) is not a probability");
  h = goodModel();
  h.A.row(0) << 0.4, 0.3, 0.3;
  expectInvalid([&] { validate(h); }, "A(0, 2) is outside the left_to_right topology");
  h = goodModel();
  h.A(1, 1) += 0.1;
  expectInvalid([&] { validate(h); }, "row 1 of A does not sum to 1");
  h = goodModel();
  h.topology = Topology::Ergodic;
  h.pi << 0.5, 0.25, 0.3;
  expectInvalid([&] { validate(h); }, "pi does not sum to 1");
  h = goodModel();
  h.emissions[1].resize(0, 3);
  expectInvalid([&] { validate(h); }, "stream 1 has no symbols");
  h = goodModel();
  h.emissions[0] = Eigen::MatrixXd::Constant(3, 2, 1.0 / 3.0);
  expectInvalid([&] { validate(h); }, "stream 0 has 2 columns, expected N = 3");
  h = goodModel();
  h.emissions[1](0, 2) = std::numeric_limits<double>::infinity();
  expectInvalid([&] { validate(h); }, "stream 1 holds an entry that is not a probability");
  h = goodModel();
  h.emissions[0](0, 1) += 0.01;
  expectInvalid([&] { validate(h); }, "stream 0: column 1 does not sum to 1");
}

TEST(DiscreteHmmErrors, SequenceShapeAndSymbols) {
  const DiscreteHmm h = goodModel();
  DiscreteSequence s;
  s.symbols.resize(3, 2);
  s.symbols.setZero();
  expectInvalid([&] { logLikelihood(h, s); }, "sequence has 3 streams, expected 2");
  s.symbols.resize(2, 2);
  s.symbols << 0, 3, 0, 1;
  expectInvalid([&] { forward(h, s); }, "symbol 3 of stream 0 at frame 1 is outside [0, 3)");
  s.symbols << 0, 1, -2, 1;
  expectInvalid([&] { viterbi(h, s); }, "symbol -2 of stream 1 at frame 0");
  expectInvalid([&] { posteriors(h, s); }, "symbol -2");
  expectInvalid([&] { recognize({h}, s); }, "symbol -2");
}

TEST(DiscreteHmmErrors, TrainingInputs) {
  DiscreteSequence s;
  s.symbols.resize(2, 5);
  s.symbols.setZero();
  DiscreteTrainOptions o;
  o.states = 2;
  o.symbolsPerStream = {3, 2};
  initializeUniform({s}, o);
  expectInvalid([&] { initializeUniform({}, o); }, "at least one sequence");
  DiscreteTrainOptions bad = o;
  bad.states = 0;
  expectInvalid([&] { initializeUniform({s}, bad); }, "states must be >= 1");
  bad = o;
  bad.symbolsPerStream.clear();
  expectInvalid([&] { initializeUniform({s}, bad); }, "symbolsPerStream is empty");
  bad = o;
  bad.symbolsPerStream[1] = 0;
  expectInvalid([&] { initializeUniform({s}, bad); }, "symbolsPerStream[1] must be >= 1");
  bad = o;
  bad.emissionPseudoCount = -1.0;
  expectInvalid([&] { initializeUniform({s}, bad); }, "emissionPseudoCount");
  bad = o;
  bad.initialTransitionPseudoCount = 0.0;
  expectInvalid([&] { initializeUniform({s}, bad); }, "initialTransitionPseudoCount");
  bad = o;
  bad.symbolsPerStream = {3, 2, 2};
  expectInvalid([&] { initializeUniform({s}, bad); }, "sequence 0 has 2 streams, expected 3");
  DiscreteSequence outOfRange = s;
  outOfRange.symbols(1, 4) = 2;
  expectInvalid([&] { initializeUniform({s, outOfRange}, o); }, "sequence 1: symbol 2 of stream 1");

  const DiscreteHmm m = initializeUniform({s}, o);
  expectInvalid([&] { baumWelch(m, {}, o); }, "at least one sequence");
  bad = o;
  bad.maxIterations = -1;
  expectInvalid([&] { baumWelch(m, {s}, bad); }, "maxIterations");
  bad = o;
  bad.tolerance = -1.0;
  expectInvalid([&] { baumWelch(m, {s}, bad); }, "tolerance");
  expectInvalid([&] { baumWelch(m, {outOfRange}, o); }, "sequence 0: symbol 2");
  DiscreteHmm broken = m;
  broken.A(0, 0) = 2.0;
  expectInvalid([&] { baumWelch(broken, {s}, o); }, "row 0 of A does not sum to 1");
  // A sequence impossible under the initial model.
  DiscreteTrainOptions strict = o;
  strict.emissionPseudoCount = 0.0;
  const DiscreteHmm zeroed = initializeUniform({s}, strict);  // symbol 1 never seen
  DiscreteSequence other = s;
  other.symbols(0, 0) = 1;
  EXPECT_THROW(baumWelch(zeroed, {other}, o), std::domain_error);
}

}  // namespace
}  // namespace mimetic::hmm
