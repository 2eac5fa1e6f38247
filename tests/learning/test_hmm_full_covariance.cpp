// Full-covariance Gaussian emissions: densities against the textbook formula (also marginalized
// for partial observations), training recovers correlations, EM monotone, the floor keeps
// under-determined covariances positive definite, and every validation branch.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "expect_error.hpp"
#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm {
namespace {

Eigen::MatrixXd randomSpd(int d, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd a(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) a(i, j) = n(rng);
  return a * a.transpose() + 0.5 * Eigen::MatrixXd::Identity(d, d);
}

GaussianHmm fullModel(int states, int d, std::mt19937_64& rng) {
  GaussianHmm m;
  m.topology = Topology::Ergodic;
  m.covariance = Covariance::Full;
  m.pi = Eigen::VectorXd::Constant(states, 1.0 / states);
  m.A = Eigen::MatrixXd::Constant(states, states, 0.1 / (states - 1));
  m.A.diagonal().setConstant(0.9);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  m.means.resize(d, states);
  m.variances.resize(d, states);
  for (int j = 0; j < states; ++j) {
    for (int k = 0; k < d; ++k) m.means(k, j) = u(rng);
    m.covariances.push_back(randomSpd(d, rng));
    m.variances.col(j) = m.covariances.back().diagonal();
  }
  return m;
}

double textbookLogDensity(const Eigen::VectorXd& x, const Eigen::VectorXd& mu,
                          const Eigen::MatrixXd& s) {
  const double k = static_cast<double>(x.size());
  const Eigen::VectorXd r = x - mu;
  return -0.5 * (k * std::log(2.0 * std::numbers::pi) + std::log(s.determinant()) +
                 r.dot(s.inverse() * r));
}

TEST(HmmFullCovariance, DensityMatchesTheTextbookFormulaAndMarginalizes) {
  std::mt19937_64 rng(3);
  const GaussianHmm m = fullModel(3, 4, rng);
  Sequence seq = sample(m, 6, rng).sequence;
  seq.mask.assign(static_cast<std::size_t>(seq.values.size()), 1);
  seq.mask[1 * 4 + 2] = 0;  // frame 1 misses dimension 2
  seq.mask[3 * 4 + 0] = 0;  // frame 3 misses dimensions 0 and 3
  seq.mask[3 * 4 + 3] = 0;
  for (int k = 0; k < 4; ++k) seq.mask[static_cast<std::size_t>(5 * 4 + k)] = 0;  // frame 5: none
  const Eigen::MatrixXd logB = emissionLogDensities(m, seq);
  for (int t = 0; t < 6; ++t) {
    std::vector<Eigen::Index> obs;
    for (int k = 0; k < 4; ++k)
      if (seq.observed(k, t)) obs.push_back(k);
    for (int j = 0; j < 3; ++j) {
      const double expected =
          obs.empty() ? 0.0
                      : textbookLogDensity(seq.values.col(t)(obs), m.means.col(j)(obs),
                                           m.covariances[static_cast<std::size_t>(j)](obs, obs));
      EXPECT_NEAR(logB(j, t), expected, 1e-10) << "state " << j << " frame " << t;
    }
  }
}

TEST(HmmFullCovariance, DiagonalCovariancesGiveTheDiagonalModel) {
  std::mt19937_64 rng(5);
  GaussianHmm full = fullModel(4, 5, rng);
  GaussianHmm diag = full;
  diag.covariance = Covariance::Diagonal;
  diag.covariances.clear();
  for (int j = 0; j < 4; ++j) {
    full.covariances[static_cast<std::size_t>(j)] = full.variances.col(j).asDiagonal();
  }
  const Sequence seq = sample(diag, 50, rng).sequence;
  EXPECT_LT(
      (emissionLogDensities(full, seq) - emissionLogDensities(diag, seq)).cwiseAbs().maxCoeff(),
      1e-9);
  EXPECT_NEAR(logLikelihood(full, seq), logLikelihood(diag, seq), 1e-8);
}

TEST(HmmFullCovariance, TrainingRecoversCorrelationsAndBeatsDiagonal) {
  std::mt19937_64 rng(8);
  GaussianHmm truth = fullModel(2, 3, rng);
  truth.A << 0.95, 0.05, 0.05, 0.95;
  std::vector<Sequence> data;
  for (int s = 0; s < 4; ++s) data.push_back(sample(truth, 1500, rng).sequence);
  TrainOptions o;
  o.states = 2;
  o.topology = Topology::Ergodic;
  o.covariance = Covariance::Full;
  o.maxIterations = 50;
  o.initialTransitionPseudoCount = 1.0;
  TrainReport fullReport, diagReport;
  const GaussianHmm learned = train(data, o, &fullReport);
  ASSERT_NO_THROW(validate(learned));
  o.covariance = Covariance::Diagonal;
  const GaussianHmm diagonal = train(data, o, &diagReport);
  // Match learned states to true ones by their means.
  for (int j = 0; j < 2; ++j) {
    int best = 0;
    double dist = 1e9;
    for (int i = 0; i < 2; ++i) {
      const double e = (learned.means.col(i) - truth.means.col(j)).norm();
      if (e < dist) {
        dist = e;
        best = i;
      }
    }
    EXPECT_LT(dist, 0.15);
    const Eigen::MatrixXd& s = truth.covariances[static_cast<std::size_t>(j)];
    const Eigen::MatrixXd& l = learned.covariances[static_cast<std::size_t>(best)];
    EXPECT_LT((l - s).norm() / s.norm(), 0.1) << "state " << j;
  }
  const Sequence heldOut = sample(truth, 1000, rng).sequence;
  EXPECT_GT(logLikelihood(learned, heldOut), logLikelihood(diagonal, heldOut) + 10.0);
  for (std::size_t i = 1; i < fullReport.logLikelihood.size(); ++i) {
    EXPECT_GE(fullReport.logLikelihood[i],
              fullReport.logLikelihood[i - 1] - 1e-9 * std::abs(fullReport.logLikelihood[i - 1]))
        << "EM decreased the log-likelihood at iteration " << i;
  }
}

TEST(HmmFullCovariance, FloorKeepsUnderdeterminedStatesPositiveDefinite) {
  // 3 frames per state in 6 dimensions: the sample covariances are singular.
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  Sequence s;
  s.values.resize(6, 12);
  for (Eigen::Index i = 0; i < s.values.size(); ++i) s.values.data()[i] = n(rng);
  TrainOptions o;
  o.states = 4;
  o.topology = Topology::LeftToRight;
  o.covariance = Covariance::Full;
  o.maxIterations = 5;
  const GaussianHmm m = train({s}, o);
  EXPECT_NO_THROW(validate(m));
  for (const Eigen::MatrixXd& c : m.covariances) {
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(c).info(), Eigen::Success);
  }
  EXPECT_TRUE(std::isfinite(logLikelihood(m, s)));
}

TEST(HmmFullCovariance, PartialObservationsTrainAndStayFinite) {
  std::mt19937_64 rng(4);
  const GaussianHmm truth = fullModel(2, 3, rng);
  Sequence s = sample(truth, 400, rng).sequence;
  s.mask.assign(static_cast<std::size_t>(s.values.size()), 1);
  std::bernoulli_distribution drop(0.2);
  for (std::size_t i = 0; i < s.mask.size(); ++i) {
    if (drop(rng)) {
      s.mask[i] = 0;
      s.values.data()[i] = std::nan("");  // missing values are never read
    }
  }
  TrainOptions o;
  o.states = 2;
  o.topology = Topology::Ergodic;
  o.covariance = Covariance::Full;
  o.maxIterations = 20;
  TrainReport r;
  const GaussianHmm m = train({s}, o, &r);
  EXPECT_NO_THROW(validate(m));
  EXPECT_TRUE(std::isfinite(r.logLikelihood.back()));
  // Full covariances are estimated from the complete frames only (means from every observed
  // element), so this is not exact EM and need not be monotone; it must stay finite and improve.
  EXPECT_GT(r.logLikelihood.back(), r.logLikelihood.front());
}

TEST(HmmFullCovariance, ValidateNamesEachProblem) {
  std::mt19937_64 rng(6);
  const GaussianHmm good = fullModel(2, 3, rng);
  ASSERT_NO_THROW(validate(good));
  auto expectInvalid = [](const GaussianHmm& m, const char* text) {
    test::expectThrowsWith<std::invalid_argument>([&] { validate(m); }, {text});
  };
  GaussianHmm m = good;
  m.covariances.pop_back();
  expectInvalid(m, "one covariance per state");
  m = good;
  m.covariances[1].resize(2, 2);
  expectInvalid(m, "state 1 is not d x d");
  m = good;
  m.covariances[0](0, 1) += 0.1;
  expectInvalid(m, "state 0 is not symmetric");
  m = good;
  m.covariances[1](2, 2) = std::nan("");
  expectInvalid(m, "state 1 is not finite");
  m = good;
  m.covariances[0] = -m.covariances[0];
  m.variances.col(0) = m.covariances[0].diagonal().cwiseAbs();
  expectInvalid(m, "state 0 is not positive definite");
  m = good;
  m.variances(1, 1) *= 2.0;
  expectInvalid(m, "diagonal other than");
  m = good;
  m.covariance = Covariance::Diagonal;
  expectInvalid(m, "a diagonal model carries full covariances");
}

}  // namespace
}  // namespace mimetic::hmm
