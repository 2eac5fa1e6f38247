// Continuous Gaussian HMMs (sec. 4.1, eq. 5): forward, Viterbi and marginalization against brute
// force over every state path; Baum-Welch properties (monotone, topology kept, variance floor);
// recognition of sampled sequences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm {
namespace {

using Index = Eigen::Index;

constexpr Topology kTopologies[] = {Topology::LeftToRight, Topology::Periodic, Topology::Ergodic};

/// A random model of the topology: probabilities drawn on the allowed entries only.
GaussianHmm randomModel(Topology topology, int n, int d, std::mt19937_64& rng,
                        double spread = 1.0) {
  std::uniform_real_distribution<double> u(0.05, 1.0), m(-spread, spread), v(0.2, 1.0);
  const auto allowed = allowedTransitions(topology, n);
  const auto starts = allowedStarts(topology, n);
  GaussianHmm h;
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
  h.means.resize(d, n);
  h.variances.resize(d, n);
  for (Index j = 0; j < n; ++j) {
    for (Index k = 0; k < d; ++k) {
      h.means(k, j) = m(rng);
      h.variances(k, j) = v(rng);
    }
  }
  validate(h);
  return h;
}

/// log N(x; mu, var) of one dimension, written independently of the library.
double logNormal1(double x, double mu, double var) {
  return -0.5 * std::log(2.0 * std::numbers::pi * var) - (x - mu) * (x - mu) / (2.0 * var);
}

double logEmission(const GaussianHmm& h, const Sequence& s, int state, int t) {
  double l = 0.0;
  for (int k = 0; k < h.dims(); ++k) {
    if (s.observed(k, t)) l += logNormal1(s.values(k, t), h.means(k, state), h.variances(k, state));
  }
  return l;
}

/// log P(O, Q|λ) of one path.
double logJoint(const GaussianHmm& h, const Sequence& s, const std::vector<int>& q) {
  double l = std::log(h.pi(q[0])) + logEmission(h, s, q[0], 0);
  for (std::size_t t = 1; t < q.size(); ++t) {
    l += std::log(h.A(q[t - 1], q[t])) + logEmission(h, s, q[t], static_cast<int>(t));
  }
  return l;
}

struct BruteForce {
  double logLikelihood = 0.0;
  double bestLogJoint = -std::numeric_limits<double>::infinity();
  std::vector<int> bestPath;
};

/// Enumerates all N^T paths.
BruteForce bruteForce(const GaussianHmm& h, const Sequence& s) {
  const int n = h.states(), t = s.frames();
  std::vector<int> q(static_cast<std::size_t>(t), 0);
  std::vector<double> joints;
  BruteForce r;
  for (;;) {
    const double l = logJoint(h, s, q);
    joints.push_back(l);
    if (l > r.bestLogJoint) {
      r.bestLogJoint = l;
      r.bestPath = q;
    }
    int k = t - 1;
    while (k >= 0 && q[static_cast<std::size_t>(k)] == n - 1) q[static_cast<std::size_t>(k--)] = 0;
    if (k < 0) break;
    ++q[static_cast<std::size_t>(k)];
  }
  const double mx = *std::max_element(joints.begin(), joints.end());
  double sum = 0.0;
  for (double j : joints) sum += std::exp(j - mx);
  r.logLikelihood = mx + std::log(sum);
  return r;
}

std::vector<std::uint8_t> randomMask(int d, int t, double missing, std::mt19937_64& rng) {
  std::bernoulli_distribution drop(missing);
  std::vector<std::uint8_t> m(static_cast<std::size_t>(d * t));
  for (auto& e : m) e = drop(rng) ? 0 : 1;
  return m;
}

TEST(GaussianHmm, TopologyMasks) {
  const auto p = allowedTransitions(Topology::Periodic, 4);
  EXPECT_EQ(p.cast<int>().sum(), 8);
  EXPECT_TRUE(p(3, 0));
  EXPECT_TRUE(p(2, 3));
  EXPECT_FALSE(p(0, 2));
  EXPECT_FALSE(p(1, 0));
  const auto l = allowedTransitions(Topology::LeftToRight, 4);
  EXPECT_EQ(l.cast<int>().sum(), 7);
  EXPECT_FALSE(l(3, 0));
  EXPECT_EQ(allowedStarts(Topology::LeftToRight, 4).cast<int>().sum(), 1);
  EXPECT_EQ(allowedTransitions(Topology::Ergodic, 4).cast<int>().sum(), 16);
}

TEST(GaussianHmm, ForwardEqualsBruteForce) {
  std::mt19937_64 rng(11);
  for (Topology topo : kTopologies) {
    for (int rep = 0; rep < 3; ++rep) {
      const GaussianHmm h = randomModel(topo, 3, 2, rng);
      std::mt19937_64 srng(rng());
      const Sequence s = sample(h, 5, srng).sequence;
      const BruteForce b = bruteForce(h, s);
      EXPECT_NEAR(logLikelihood(h, s), b.logLikelihood, 1e-9) << topologyName(topo);
    }
  }
}

TEST(GaussianHmm, ForwardOfSeparatedStatesHasNoUnderflow) {
  // Densities far below double range per frame: the per-frame max shift keeps it finite.
  std::mt19937_64 rng(3);
  GaussianHmm h = randomModel(Topology::Ergodic, 3, 2, rng);
  h.variances.setConstant(1e-6);
  Sequence s;
  s.values = Eigen::MatrixXd::Constant(2, 5, 50.0);
  const BruteForce b = bruteForce(h, s);
  const double l = logLikelihood(h, s);
  ASSERT_TRUE(std::isfinite(l));
  EXPECT_NEAR(l, b.logLikelihood, 1e-9 * std::abs(b.logLikelihood));
}

TEST(GaussianHmm, ForwardKeepsAPathThatFallsFarBehindAndThenWins) {
  // Left-to-right, states at 0, 10, 20 with variance 0.01, observed 0, 0, 20. At frame 1 state 1
  // is exp(-5000) behind state 0, but only through it can frame 2 reach state 2: log P is about
  // -5000, every other path about -20000. A scaled forward pass in linear probabilities
  // underflows state 1 to exactly 0 at frame 1 and finds the sequence impossible.
  GaussianHmm h;
  h.topology = Topology::LeftToRight;
  h.pi = Eigen::Vector3d(1.0, 0.0, 0.0);
  h.A.setZero(3, 3);
  h.A << 0.5, 0.5, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 1.0;
  h.means = Eigen::RowVector3d(0.0, 10.0, 20.0);
  h.variances = Eigen::RowVector3d::Constant(0.01);
  validate(h);
  Sequence s;
  s.values = Eigen::RowVector3d(0.0, 0.0, 20.0);
  const BruteForce b = bruteForce(h, s);
  ASSERT_LT(b.logLikelihood, -4000.0);
  const double l = logLikelihood(h, s);
  ASSERT_TRUE(std::isfinite(l));
  EXPECT_NEAR(l, b.logLikelihood, 1e-12 * std::abs(b.logLikelihood));
  // The posteriors: paths 0-1-2 and 0-0-1 tie (both pay one 10-unit miss and two halvings).
  const Posteriors p = posteriors(h, s);
  ASSERT_TRUE(p.gamma.allFinite());
  EXPECT_NEAR(p.gamma(0, 1), 0.5, 1e-9);
  EXPECT_NEAR(p.gamma(1, 1), 0.5, 1e-9);
  EXPECT_NEAR(p.gamma(2, 2), 0.5, 1e-9);
  EXPECT_NEAR(p.gamma(1, 2), 0.5, 1e-9);
  EXPECT_NEAR(p.xiSum(0, 1), 1.0, 1e-9);  // 0 -> 1 at frame 0 or at frame 1
  EXPECT_NEAR(p.xiSum(1, 2), 0.5, 1e-9);
  EXPECT_TRUE(p.xiSum.allFinite());
}

TEST(GaussianHmm, MaskedDimensionEqualsTheMarginal) {
  std::mt19937_64 rng(5);
  for (Topology topo : kTopologies) {
    const GaussianHmm h = randomModel(topo, 3, 2, rng);
    std::mt19937_64 srng(rng());
    Sequence s = sample(h, 5, srng).sequence;
    // Dimension 1 missing everywhere (NaN, never read) == the 1-D marginal model.
    s.mask.assign(10, 1);
    for (int t = 0; t < 5; ++t) {
      s.mask[static_cast<std::size_t>(2 * t + 1)] = 0;
      s.values(1, t) = std::numeric_limits<double>::quiet_NaN();
    }
    GaussianHmm marginal = h;
    marginal.means = h.means.topRows(1);
    marginal.variances = h.variances.topRows(1);
    Sequence reduced;
    reduced.values = s.values.topRows(1);
    const double brute = bruteForce(marginal, reduced).logLikelihood;
    EXPECT_NEAR(logLikelihood(h, s), brute, 1e-9) << topologyName(topo);
    EXPECT_NEAR(logLikelihood(marginal, reduced), brute, 1e-9);
    // A random per-element mask against the brute force that sums only observed elements.
    Sequence r = sample(h, 5, srng).sequence;
    r.mask = randomMask(2, 5, 0.4, srng);
    EXPECT_NEAR(logLikelihood(h, r), bruteForce(h, r).logLikelihood, 1e-9);
  }
}

TEST(GaussianHmm, FullyMaskedFrameOnlyMultipliesByTransitions) {
  std::mt19937_64 rng(9);
  const GaussianHmm h = randomModel(Topology::Ergodic, 3, 2, rng);
  std::mt19937_64 srng(1);
  Sequence s = sample(h, 5, srng).sequence;
  s.mask.assign(10, 1);
  s.mask[4] = s.mask[5] = 0;  // frame 2
  s.values.col(2).setConstant(std::numeric_limits<double>::quiet_NaN());
  const ForwardResult f = forward(h, s);
  EXPECT_EQ(emissionLogDensities(h, s).col(2), Eigen::Vector3d::Zero());
  // The filtered distribution is just propagated and the frame adds nothing to log P.
  EXPECT_LT((f.alpha.col(2) - h.A.transpose() * f.alpha.col(1)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(f.logScale(2), 0.0, 1e-15);
  EXPECT_NEAR(f.logLikelihood, bruteForce(h, s).logLikelihood, 1e-9);
  // Nothing observed at all: every path sums to probability 1.
  s.mask.assign(10, 0);
  EXPECT_NEAR(logLikelihood(h, s), 0.0, 1e-12);
}

TEST(GaussianHmm, ViterbiEqualsBruteForceArgmax) {
  std::mt19937_64 rng(21);
  for (Topology topo : kTopologies) {
    for (int rep = 0; rep < 4; ++rep) {
      const GaussianHmm h = randomModel(topo, 3, 2, rng);
      std::mt19937_64 srng(rng());
      Sequence s = sample(h, 5, srng).sequence;
      if (rep % 2 == 1) s.mask = randomMask(2, 5, 0.3, srng);
      const BruteForce b = bruteForce(h, s);
      const ViterbiResult v = viterbi(h, s);
      EXPECT_EQ(v.path, b.bestPath) << topologyName(topo) << " rep " << rep;
      EXPECT_NEAR(v.logProbability, b.bestLogJoint, 1e-9);
    }
  }
}

TEST(GaussianHmm, PosteriorsAreDistributionsAndMatchBruteForce) {
  std::mt19937_64 rng(31);
  const GaussianHmm h = randomModel(Topology::Periodic, 3, 2, rng);
  std::mt19937_64 srng(2);
  const Sequence s = sample(h, 5, srng).sequence;
  const Posteriors p = posteriors(h, s);
  // gamma_t(j) by brute force: sum over paths with q_t = j.
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(3, 5);
  const double l = bruteForce(h, s).logLikelihood;
  std::vector<int> q(5, 0);
  for (int code = 0; code < 243; ++code) {
    int c = code;
    for (int t = 0; t < 5; ++t, c /= 3) q[static_cast<std::size_t>(t)] = c % 3;
    const double w = std::exp(logJoint(h, s, q) - l);
    for (int t = 0; t < 5; ++t) g(q[static_cast<std::size_t>(t)], t) += w;
  }
  EXPECT_LT((p.gamma - g).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(p.xiSum.sum(), 4.0, 1e-9);
}

std::vector<Sequence> sampleSet(const GaussianHmm& h, int count, int frames, std::mt19937_64& rng,
                                double missing) {
  std::vector<Sequence> out;
  for (int i = 0; i < count; ++i) {
    Sequence s = sample(h, frames, rng).sequence;
    if (missing > 0.0) {
      s.mask = randomMask(h.dims(), frames, missing, rng);
      for (int k = 0; k < h.dims(); ++k) s.mask[static_cast<std::size_t>(3 * h.dims() + k)] = 0;
    }
    out.push_back(std::move(s));
  }
  return out;
}

TEST(GaussianHmmTraining, EmNeverDecreasesTheLogLikelihood) {
  for (Topology topo : kTopologies) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      std::mt19937_64 rng(seed);
      const GaussianHmm truth = randomModel(topo, 4, 3, rng);
      const std::vector<Sequence> data = sampleSet(truth, 4, 40, rng, seed % 2 ? 0.2 : 0.0);
      TrainOptions o;
      o.states = 4;
      o.topology = topo;
      o.tolerance = 0.0;
      o.maxIterations = 30;
      TrainReport rep;
      const GaussianHmm m = train(data, o, &rep);
      ASSERT_GE(rep.logLikelihood.size(), 2U);
      for (std::size_t i = 1; i < rep.logLikelihood.size(); ++i) {
        EXPECT_GE(rep.logLikelihood[i],
                  rep.logLikelihood[i - 1] - 1e-9 * std::abs(rep.logLikelihood[i - 1]))
            << topologyName(topo) << " seed " << seed << " iteration " << i;
      }
      EXPECT_GT(rep.logLikelihood.back(), rep.logLikelihood.front());
      // The report's last entry is the returned model's log-likelihood.
      double total = 0.0;
      for (const Sequence& s : data) total += logLikelihood(m, s);
      EXPECT_NEAR(total, rep.logLikelihood.back(), 1e-8 * std::abs(total));
    }
  }
}

TEST(GaussianHmmTraining, TransitionsOutsideTheTopologyStayExactlyZero) {
  for (Topology topo : {Topology::LeftToRight, Topology::Periodic}) {
    std::mt19937_64 rng(7);
    // Data from an ergodic model: EM would like jumps the topology forbids.
    const GaussianHmm truth = randomModel(Topology::Ergodic, 5, 2, rng);
    const std::vector<Sequence> data = sampleSet(truth, 5, 50, rng, 0.1);
    TrainOptions o;
    o.states = 5;
    o.topology = topo;
    o.maxIterations = 25;
    const GaussianHmm m = train(data, o);
    EXPECT_NO_THROW(validate(m));
    const auto allowed = allowedTransitions(topo, 5);
    const auto starts = allowedStarts(topo, 5);
    for (Index i = 0; i < 5; ++i) {
      if (!starts(i)) {
        EXPECT_EQ(m.pi(i), 0.0);
      }
      for (Index j = 0; j < 5; ++j) {
        if (!allowed(i, j)) {
          EXPECT_EQ(m.A(i, j), 0.0) << topologyName(topo) << i << "->" << j;
        }
      }
    }
    if (topo == Topology::Periodic) {
      EXPECT_GT(m.A(4, 0), 0.0);
    }
  }
}

TEST(GaussianHmmTraining, ConvergesByRelativeGain) {
  std::mt19937_64 rng(4);
  const GaussianHmm truth = randomModel(Topology::Periodic, 3, 2, rng);
  const std::vector<Sequence> data = sampleSet(truth, 3, 60, rng, 0.0);
  TrainOptions o;
  o.states = 3;
  o.tolerance = 1e-3;
  o.maxIterations = 200;
  TrainReport rep;
  train(data, o, &rep);
  EXPECT_TRUE(rep.converged);
  EXPECT_LT(rep.iterations, 200);
  const std::size_t k = rep.logLikelihood.size();
  EXPECT_LT(rep.logLikelihood[k - 1] - rep.logLikelihood[k - 2],
            1e-3 * std::abs(rep.logLikelihood[k - 2]));
  o.tolerance = 0.0;
  o.maxIterations = 3;
  train(data, o, &rep);
  EXPECT_EQ(rep.iterations, 3);
  EXPECT_EQ(rep.logLikelihood.size(), 4U);
}

TEST(GaussianHmmTraining, VarianceFloorHolds) {
  std::mt19937_64 rng(8);
  const GaussianHmm truth = randomModel(Topology::LeftToRight, 3, 2, rng);
  std::vector<Sequence> data = sampleSet(truth, 3, 30, rng, 0.0);
  for (Sequence& s : data) s.values.row(1).setConstant(0.25);  // zero variance
  TrainOptions o;
  o.states = 3;
  o.topology = Topology::LeftToRight;
  o.varianceFloor = 1e-3;
  o.relativeVarianceFloor = 0.0;
  const GaussianHmm m = train(data, o);
  EXPECT_GE(m.variances.minCoeff(), 1e-3);
  EXPECT_EQ(m.variances.row(1).maxCoeff(), 1e-3);
  EXPECT_NEAR(m.means.row(1).maxCoeff(), 0.25, 1e-12);
  EXPECT_TRUE(std::isfinite(logLikelihood(m, data[0])));
}

TEST(GaussianHmmTraining, UniformSegmentationInitialization) {
  Sequence s;
  s.values.resize(1, 6);
  s.values << 0.0, 0.0, 10.0, 10.0, 20.0, 22.0;
  TrainOptions o;
  o.states = 3;
  o.topology = Topology::LeftToRight;
  o.varianceFloor = 1e-9;
  o.relativeVarianceFloor = 0.0;
  const GaussianHmm m = initializeUniform({s}, o);
  EXPECT_NEAR(m.means(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(m.means(0, 1), 10.0, 1e-12);
  EXPECT_NEAR(m.means(0, 2), 21.0, 1e-12);
  EXPECT_NEAR(m.variances(0, 2), 1.0, 1e-12);
  EXPECT_EQ(m.variances(0, 0), 1e-9);
  EXPECT_EQ(m.pi(0), 1.0);
  // Counts from the segmentation (one stay, one move) plus the pseudo-count 0.5 on each.
  EXPECT_NEAR(m.A(0, 0), 0.5, 1e-12);
  EXPECT_NEAR(m.A(0, 1), 0.5, 1e-12);
  EXPECT_EQ(m.A(2, 2), 1.0);  // left-to-right: the last state absorbs
  EXPECT_EQ(m.A(0, 2), 0.0);
}

TEST(GaussianHmmRecognition, PicksTheGeneratingModel) {
  std::mt19937_64 rng(42);
  std::vector<GaussianHmm> truths;
  for (Topology topo : kTopologies) truths.push_back(randomModel(topo, 4, 3, rng, 2.0));
  // Models trained from 5 samples each, and the true ones.
  std::vector<GaussianHmm> trained;
  for (std::size_t m = 0; m < truths.size(); ++m) {
    TrainOptions o;
    o.states = 4;
    o.topology = truths[m].topology;
    trained.push_back(train(sampleSet(truths[m], 5, 40, rng, 0.0), o));
  }
  int correctTrue = 0, correctTrained = 0, total = 0;
  for (int i = 0; i < 60; ++i) {
    const int m = i % 3;
    const Sequence s = sample(truths[static_cast<std::size_t>(m)], 40, rng).sequence;
    const Recognition r = recognize(truths, s);
    ASSERT_EQ(r.logLikelihoods.size(), 3);
    EXPECT_EQ(r.logLikelihoods(r.best), r.logLikelihoods.maxCoeff());
    correctTrue += r.best == m ? 1 : 0;
    correctTrained += recognize(trained, s).best == m ? 1 : 0;
    ++total;
  }
  EXPECT_GE(correctTrue, 57) << "of " << total;
  EXPECT_GE(correctTrained, 57) << "of " << total;
  EXPECT_EQ(recognize({}, Sequence{}).best, -1);
}

TEST(GaussianHmmErrors, RejectsMismatchedInput) {
  std::mt19937_64 rng(1);
  GaussianHmm h = randomModel(Topology::Periodic, 3, 2, rng);
  Sequence s;
  s.values = Eigen::MatrixXd::Zero(3, 4);
  EXPECT_THROW(logLikelihood(h, s), std::invalid_argument);
  s.values = Eigen::MatrixXd::Zero(2, 4);
  s.mask.assign(5, 1);
  EXPECT_THROW(logLikelihood(h, s), std::invalid_argument);
  h.A(0, 2) = 0.1;  // outside the periodic ring
  h.A(0, 0) -= 0.1;
  EXPECT_THROW(validate(h), std::invalid_argument);
  EXPECT_THROW(train({}, TrainOptions{}), std::invalid_argument);
  Sequence never;
  never.values = Eigen::MatrixXd::Zero(2, 4);
  never.mask.assign(8, 0);
  for (int t = 0; t < 4; ++t) never.mask[static_cast<std::size_t>(2 * t)] = 1;
  TrainOptions o;
  o.states = 2;
  EXPECT_THROW(train({never}, o), std::invalid_argument);  // dimension 1 never observed
}

}  // namespace
}  // namespace mimetic::hmm
