// Independent oracle: GHMM 0.9 (libghmm) on the same data and initial parameters as ours.
//   - discrete (ghmm_dmodel, one stream: GHMM has no factorized streams): forward log-likelihood
//     and ten Baum-Welch iterates (pi, A, B), one GHMM iteration per call (GHMM stops on its own
//     1e-4 gain rule whatever tolerance it is given);
//   - continuous full covariance (ghmm_cmodel, one multivariate normal per state): forward and
//     ten Baum-Welch steps (pi, A, means, covariances) along our iterates (see the quirk below).
//     Many frames per state: GHMM's covariance turns NaN without warning when a state has fewer
//     frames than dimensions.
#include <gtest/gtest.h>

#include <ghmm/foba.h>
#include <ghmm/reestimate.h>
#include <ghmm/sfoba.h>
#include <ghmm/sreestimate.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "ghmm_support.hpp"

namespace mimetic::oracle {
namespace {

using hmm::DiscreteHmm;
using hmm::DiscreteSequence;
using hmm::GaussianHmm;
using hmm::Sequence;
using hmm::Topology;
using Index = Eigen::Index;

double relDiff(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

/// Random transition structure of `topology` (allowed entries only).
void randomChain(Topology topology, int n, std::mt19937_64& rng, Eigen::VectorXd& pi,
                 Eigen::MatrixXd& a) {
  std::uniform_real_distribution<double> u(0.1, 1.0);
  const auto allowed = hmm::allowedTransitions(topology, n);
  const auto starts = hmm::allowedStarts(topology, n);
  pi = Eigen::VectorXd::Zero(n);
  a = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < n; ++i) {
    if (starts(i)) pi(i) = u(rng);
    for (Index j = 0; j < n; ++j) {
      if (allowed(i, j)) a(i, j) = u(rng) + (i == j ? 3.0 : 0.0);  // states persist a while
    }
    a.row(i) /= a.row(i).sum();
  }
  pi /= pi.sum();
}

DiscreteHmm randomDiscrete(Topology topology, int n, int k, std::mt19937_64& rng) {
  DiscreteHmm h;
  h.topology = topology;
  randomChain(topology, n, rng, h.pi, h.A);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  Eigen::MatrixXd e(k, n);
  for (Index j = 0; j < n; ++j) {
    for (Index r = 0; r < k; ++r) e(r, j) = u(rng);
    e.col(j) /= e.col(j).sum();
  }
  h.emissions.push_back(e);
  hmm::validate(h);
  return h;
}

TEST(GhmmOracleDiscrete, ForwardLogLikelihoodAgrees) {
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    const Topology topology = seed % 2 == 0 ? Topology::Ergodic : Topology::LeftToRight;
    const DiscreteHmm h = randomDiscrete(topology, 5, 7, rng);
    const auto g = toGhmm(h);
    for (int k = 0; k < 4; ++k) {
      const DiscreteSequence s = hmm::sample(h, 80 + 40 * k, rng).sequence;
      double lp = 0.0;
      ASSERT_EQ(ghmm_dmodel_logp(g->mo, s.symbols.data(), s.frames(), &lp), 0);
      const double ours = hmm::logLikelihood(h, s);
      EXPECT_LT(relDiff(ours, lp), 1e-8) << ours << " vs GHMM " << lp;
      worst = std::max(worst, relDiff(ours, lp));
    }
  }
  std::cout << "[ MEASURED ] discrete forward: max relative difference to GHMM " << worst << "\n";
}

TEST(GhmmOracleDiscrete, BaumWelchIteratesAgree) {
  double worstParam = 0.0, worstLik = 0.0;
  for (std::uint64_t seed = 11; seed <= 13; ++seed) {
    std::mt19937_64 rng(seed);
    const Topology topology = seed == 12 ? Topology::Ergodic : Topology::LeftToRight;
    const DiscreteHmm truth = randomDiscrete(topology, 4, 6, rng);
    std::vector<DiscreteSequence> data;
    for (int k = 0; k < 5; ++k) data.push_back(hmm::sample(truth, 100, rng).sequence);
    DiscreteHmm ours = randomDiscrete(topology, 4, 6, rng);  // the common initial model
    const auto g = toGhmm(ours);
    const auto sq = toGhmm(data);
    hmm::DiscreteTrainOptions one;
    one.maxIterations = 1;
    one.tolerance = 0.0;
    for (int iter = 1; iter <= 10; ++iter) {
      hmm::TrainReport rep;
      ours = hmm::baumWelch(ours, data, one, &rep);
      ASSERT_EQ(rep.iterations, 1);
      ASSERT_EQ(ghmm_dmodel_baum_welch_nstep(g->mo, sq->sq, 1, 0.0), 0) << "iteration " << iter;
      const DiscreteHmm theirs = fromGhmm(*g, ours);
      const double d = std::max({(ours.pi - theirs.pi).cwiseAbs().maxCoeff(),
                                 (ours.A - theirs.A).cwiseAbs().maxCoeff(),
                                 (ours.emissions[0] - theirs.emissions[0]).cwiseAbs().maxCoeff()});
      EXPECT_LT(d, 1e-8) << "seed " << seed << " iteration " << iter;
      worstParam = std::max(worstParam, d);
      // The likelihood of the new iterate, summed over the sequences, both ways.
      const double l = ghmm_dmodel_likelihood(g->mo, sq->sq);
      double mine = 0.0;
      for (const DiscreteSequence& s : data) mine += hmm::logLikelihood(ours, s);
      EXPECT_LT(relDiff(mine, l), 1e-8);
      worstLik = std::max(worstLik, relDiff(mine, l));
    }
  }
  std::cout << "[ MEASURED ] discrete Baum-Welch, 10 iterates: max |parameter difference| "
            << worstParam << ", max relative log-likelihood difference " << worstLik << "\n";
}

// ---- continuous, full covariance
// -----------------------------------------------------------------

GaussianHmm randomFull(Topology topology, int n, int d, std::mt19937_64& rng) {
  GaussianHmm h;
  h.topology = topology;
  h.covariance = hmm::Covariance::Full;
  randomChain(topology, n, rng, h.pi, h.A);
  std::normal_distribution<double> z(0.0, 1.0);
  h.means.resize(d, n);
  h.variances.resize(d, n);
  for (Index j = 0; j < n; ++j) {
    Eigen::MatrixXd m(d, d);
    for (Index r = 0; r < m.size(); ++r) m(r) = z(rng);
    Eigen::MatrixXd c = 0.3 * m * m.transpose() + 0.2 * Eigen::MatrixXd::Identity(d, d);
    h.covariances.push_back(c);
    h.variances.col(j) = c.diagonal();
    for (Index k = 0; k < d; ++k) h.means(k, j) = 3.0 * z(rng);
  }
  hmm::validate(h);
  return h;
}

/// Samples the state path with the library and the correlated observations here.
Sequence sampleFull(const GaussianHmm& h, int frames, std::mt19937_64& rng) {
  const std::vector<int> path = hmm::sample(h, frames, rng).states;
  std::normal_distribution<double> z(0.0, 1.0);
  Sequence s;
  s.values.resize(h.dims(), frames);
  for (int t = 0; t < frames; ++t) {
    const auto j = static_cast<std::size_t>(path[static_cast<std::size_t>(t)]);
    Eigen::VectorXd e(h.dims());
    for (Index k = 0; k < e.size(); ++k) e(k) = z(rng);
    s.values.col(t) =
        h.means.col(static_cast<Index>(j)) + Eigen::MatrixXd(h.covariances[j].llt().matrixL()) * e;
  }
  return s;
}

double maxCovDiff(const GaussianHmm& a, const GaussianHmm& b) {
  double d = 0.0;
  for (std::size_t j = 0; j < a.covariances.size(); ++j) {
    d = std::max(d, (a.covariances[j] - b.covariances[j]).cwiseAbs().maxCoeff() /
                        b.covariances[j].cwiseAbs().maxCoeff());
  }
  return d;
}

TEST(GhmmOracleFullCovariance, ForwardLogLikelihoodAgrees) {
  double worst = 0.0;
  for (std::uint64_t seed = 21; seed <= 24; ++seed) {
    std::mt19937_64 rng(seed);
    const Topology topology = seed % 2 == 0 ? Topology::Ergodic : Topology::LeftToRight;
    const GaussianHmm h = randomFull(topology, 3, 3, rng);
    auto g = toGhmm(h);
    for (int k = 0; k < 3; ++k) {
      Sequence s = sampleFull(h, 500 + 100 * k, rng);
      double lp = 0.0;
      // GHMM quirk: despite sfoba.h ("T: length of sequence, O is T*dim long"), the length it
      // wants is the number of doubles, T * dim; with T it silently scores only T / dim frames.
      ASSERT_EQ(ghmm_cmodel_logp(&g->mo, s.values.data(), static_cast<int>(s.values.size()), &lp),
                0);
      const double ours = hmm::logLikelihood(h, s);
      EXPECT_LT(relDiff(ours, lp), 1e-8) << ours << " vs GHMM " << lp;
      worst = std::max(worst, relDiff(ours, lp));
    }
  }
  std::cout << "[ MEASURED ] full-covariance forward: max relative difference to GHMM " << worst
            << "\n";
}

TEST(GhmmOracleFullCovariance, BaumWelchIteratesAgree) {
  std::mt19937_64 rng(31);
  const GaussianHmm truth = randomFull(Topology::LeftToRight, 3, 3, rng);
  std::vector<Sequence> data;
  for (int k = 0; k < 3; ++k) data.push_back(sampleFull(truth, 600, rng));
  // The common initial model: the truth with shifted means and inflated covariances.
  GaussianHmm ours = truth;
  std::normal_distribution<double> z(0.0, 0.5);
  for (Index r = 0; r < ours.means.size(); ++r) ours.means(r) += z(rng);
  for (Eigen::MatrixXd& c : ours.covariances) c *= 1.5;
  ours.variances *= 1.5;
  ours.A = 0.5 * ours.A + 0.5 * hmm::allowedTransitions(ours.topology, 3)
                                    .cast<double>()
                                    .cwiseQuotient(Eigen::MatrixXd::Constant(3, 3, 2.0));
  ours.A(2, 2) = 1.0;
  for (Index i = 0; i < 3; ++i) ours.A.row(i) /= ours.A.row(i).sum();
  hmm::validate(ours);
  auto sq = toGhmm(data);
  hmm::TrainOptions one;
  one.covariance = hmm::Covariance::Full;
  one.maxIterations = 1;
  one.tolerance = 0.0;
  one.varianceFloor = 1e-12;  // ours floors variances; GHMM does not
  one.relativeVarianceFloor = 0.0;
  double worstMean = 0.0, worstCov = 0.0, worstChain = 0.0;
  for (int iter = 1; iter <= 10; ++iter) {
    // GHMM quirk: its multivariate M-step centres the covariance on the previous mean,
    //   Sigma_GHMM = sum_t g_t (x_t - mu_old)(x_t - mu_old)^T / sum_t g_t
    //              = Sigma_ML + (mu_new - mu_old)(mu_new - mu_old)^T,
    // so its iterates leave the maximum-likelihood path after one step. Each iteration therefore
    // starts GHMM from our current iterate and compares its step, with that term removed.
    const GaussianHmm previous = ours;
    auto g = toGhmm(previous);
    hmm::TrainReport rep;
    ours = hmm::baumWelch(previous, data, one, &rep);
    ASSERT_EQ(rep.iterations, 1);
    double logp = 0.0;
    ghmm_cmodel_baum_welch_context cs{&g->mo, sq->sq, &logp, 0.0, 1};
    ASSERT_EQ(ghmm_cmodel_baum_welch(&cs), 0) << "iteration " << iter;
    GaussianHmm theirs = fromGhmm(*g, ours);
    ASSERT_TRUE(theirs.means.allFinite()) << "GHMM iterate " << iter << " is not finite";
    for (std::size_t j = 0; j < theirs.covariances.size(); ++j) {
      const Eigen::VectorXd shift =
          theirs.means.col(static_cast<Index>(j)) - previous.means.col(static_cast<Index>(j));
      theirs.covariances[j] -= shift * shift.transpose();
    }
    const double dm =
        (ours.means - theirs.means).cwiseAbs().maxCoeff() / theirs.means.cwiseAbs().maxCoeff();
    const double dc = maxCovDiff(ours, theirs);
    const double da = std::max((ours.pi - theirs.pi).cwiseAbs().maxCoeff(),
                               (ours.A - theirs.A).cwiseAbs().maxCoeff());
    EXPECT_LT(dm, 1e-8) << "iteration " << iter;
    EXPECT_LT(dc, 1e-8) << "iteration " << iter;
    EXPECT_LT(da, 1e-8) << "iteration " << iter;
    worstMean = std::max(worstMean, dm);
    worstCov = std::max(worstCov, dc);
    worstChain = std::max(worstChain, da);
  }
  std::cout << "[ MEASURED ] full-covariance Baum-Welch, 10 iterates: max relative mean "
            << worstMean << ", covariance " << worstCov << ", |pi, A| " << worstChain << "\n";
}

}  // namespace
}  // namespace mimetic::oracle
