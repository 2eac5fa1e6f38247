// Motion primitives from synthetic people (sec. 6.2): the 11 motions trained from 5 exemplars
// each (subjects 1..5), 20 states, periodic topology, over the 67-D feature; held-out
// performances by other subjects (seeds 100+) recognized as the argmax of log P(O|λ) (eq. 5),
// complete and with 20 % of the markers missing per frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"
#include "mimetic/learning/hmm/observations.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::hmm {
namespace {

// Keep every kDecimation-th feature frame. Training at the full 100 Hz takes about 1 s for the 11
// models, so nothing is dropped; 4 (25 Hz) also recognizes 209 / 209 (measured) in a quarter of
// the time.
constexpr int kDecimation = 1;
constexpr int kTrainingExemplars = 5;
constexpr unsigned kFirstHeldOutSeed = 100;
constexpr int kHeldOutPerMotion = 19;  // 11 x 19 = 209 held-out performances

const mocap::MarkerSet& markerSet() {
  static const mocap::MarkerSet s = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  return s;
}

Sequence features(mocap::Motion motion, unsigned seed) {
  return observationsFromFeatures(
      mocap::extractFeatures(mocap::synthesize(mocap::randomSubject(motion, seed), markerSet()),
                             markerSet()),
      kDecimation);
}

struct Trained {
  std::vector<GaussianHmm> models;
  double seconds = 0.0;
};

const Trained& trained() {
  static const Trained t = [] {
    Trained r;
    TrainOptions o;
    o.states = 20;
    o.topology = Topology::Periodic;
    o.maxIterations = 30;
    o.tolerance = 1e-4;
    const auto start = std::chrono::steady_clock::now();
    for (mocap::Motion m : mocap::recognitionMotions()) {
      std::vector<Sequence> data;
      for (int e = 1; e <= kTrainingExemplars; ++e) {
        data.push_back(features(m, static_cast<unsigned>(e)));
      }
      TrainReport rep;
      r.models.push_back(train(data, o, &rep));
      std::printf("%-28s %3d frames, %2d iterations, log P %.1f\n", mocap::motionName(m),
                  data[0].frames(), rep.iterations, rep.logLikelihood.back());
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("training 11 models (incl. synthesis): %.2f s\n", r.seconds);
    return r;
  }();
  return t;
}

double heldOutAccuracy(double missingMarkers) {
  const auto& motions = mocap::recognitionMotions();
  const std::size_t n = motions.size();
  Eigen::MatrixXi confusion =
      Eigen::MatrixXi::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  int correct = 0, total = 0;
  for (std::size_t m = 0; m < n; ++m) {
    for (int i = 0; i < kHeldOutPerMotion; ++i) {
      const unsigned seed = kFirstHeldOutSeed + static_cast<unsigned>(i);
      Sequence s = features(motions[m], seed);
      if (missingMarkers > 0.0) {
        std::mt19937_64 rng(seed);
        s = hideMarkers(std::move(s), missingMarkers, rng);
      }
      const Recognition r = recognize(trained().models, s);
      ++confusion(static_cast<Eigen::Index>(m), r.best);
      correct += r.best == static_cast<int>(m) ? 1 : 0;
      ++total;
    }
  }
  std::printf("held-out, %.0f %% markers missing: %d / %d correct\n", 100.0 * missingMarkers,
              correct, total);
  for (std::size_t m = 0; m < n; ++m) {
    std::printf("%-28s", mocap::motionName(motions[m]));
    for (std::size_t k = 0; k < n; ++k)
      std::printf(" %3d", confusion(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(k)));
    std::printf("\n");
  }
  return static_cast<double>(correct) / static_cast<double>(total);
}

// Table 1 of the paper: log P(O|λ) of three held-out observations (columns) under every model
// (rows), the best of each column marked; the correct model must be the best.
TEST(HmmSynthetic, TableOneForThreeObservations) {
  const auto& motions = mocap::recognitionMotions();
  const std::vector<mocap::Motion> observed = {
      mocap::Motion::DualArmCircle, mocap::Motion::LeftHandUpDown, mocap::Motion::ByeBye};
  std::vector<Recognition> columns;
  for (mocap::Motion m : observed) {
    columns.push_back(recognize(trained().models, features(m, kFirstHeldOutSeed + 7)));
  }
  std::printf("%-28s", "HMM \\ observed motion");
  for (mocap::Motion m : observed) std::printf(" %18s", mocap::motionName(m));
  std::printf("\n");
  for (std::size_t row = 0; row < motions.size(); ++row) {
    std::printf("%-28s", mocap::motionName(motions[row]));
    for (const Recognition& r : columns) {
      std::printf(" %17.1f%s", r.logLikelihoods(static_cast<Eigen::Index>(row)),
                  r.best == static_cast<int>(row) ? "*" : " ");
    }
    std::printf("\n");
  }
  for (std::size_t c = 0; c < observed.size(); ++c) {
    const auto expected = std::find(motions.begin(), motions.end(), observed[c]) - motions.begin();
    EXPECT_EQ(columns[c].best, expected) << mocap::motionName(observed[c]);
  }
}

/// log P(O|λ) by a forward pass in log space (log-sum-exp over every allowed predecessor), with
/// the per-element densities written out: independent of the library's chain and expansion.
double referenceLogLikelihood(const GaussianHmm& h, const Sequence& s) {
  const int n = h.states();
  const double inf = std::numeric_limits<double>::infinity();
  auto logEmission = [&](int j, int t) {
    double l = 0.0;
    for (int k = 0; k < s.dims(); ++k) {
      if (!s.observed(k, t)) continue;
      const double v = h.variances(k, j), dx = s.values(k, t) - h.means(k, j);
      l -= 0.5 * (std::log(2.0 * std::numbers::pi * v) + dx * dx / v);
    }
    return l;
  };
  auto logSumExp = [&](const std::vector<double>& v) {
    const double mx = *std::max_element(v.begin(), v.end());
    if (!std::isfinite(mx)) return mx;
    double sum = 0.0;
    for (double e : v) sum += std::exp(e - mx);
    return mx + std::log(sum);
  };
  std::vector<double> a(static_cast<std::size_t>(n)), next(a.size()), terms;
  for (int j = 0; j < n; ++j) {
    a[static_cast<std::size_t>(j)] = (h.pi(j) > 0.0 ? std::log(h.pi(j)) : -inf) + logEmission(j, 0);
  }
  for (int t = 1; t < s.frames(); ++t) {
    for (int j = 0; j < n; ++j) {
      terms.clear();
      for (int i = 0; i < n; ++i) {
        if (h.A(i, j) > 0.0) terms.push_back(a[static_cast<std::size_t>(i)] + std::log(h.A(i, j)));
      }
      next[static_cast<std::size_t>(j)] = logSumExp(terms) + logEmission(j, t);
    }
    a.swap(next);
  }
  return logSumExp(a);
}

// SPEC practice 9: EM never decreases the log-likelihood, here on the features the motion layer
// trains on (67-D, 20 periodic states, variances at the floor): per-frame log-densities of the
// states differ by thousands of nats, so a forward pass that lets a path's probability
// underflow (it did: exp(-745) is 0 in double) loses it for good and under-reports log P by
// 10^4 nats on a better model, which looked like a decrease and stopped EM at its first step
// (measured before the fix, 3 exemplars: fist_hitting_request 177015 -> 166795, exact 204628;
// high_ten 161757 -> 174105, exact 180312, then stuck on NaN posteriors).
TEST(HmmSynthetic, EmNeverDecreasesTheLogLikelihoodOnFeatureData) {
  for (mocap::Motion motion : {mocap::Motion::HighTen, mocap::Motion::FistHittingRequest}) {
    std::vector<Sequence> data;
    for (unsigned e = 1; e <= 3; ++e) data.push_back(features(motion, e));
    TrainOptions o;
    o.states = 20;
    o.topology = Topology::Periodic;
    o.tolerance = 0.0;
    o.maxIterations = 8;
    TrainReport rep;
    const GaussianHmm m = train(data, o, &rep);
    const char* name = mocap::motionName(motion);
    ASSERT_EQ(rep.logLikelihood.size(), static_cast<std::size_t>(rep.iterations) + 1) << name;
    ASSERT_GE(rep.logLikelihood.size(), 2U) << name;
    std::printf("%s, 3 exemplars, 20 periodic states: log P", name);
    for (double l : rep.logLikelihood) std::printf(" %.1f", l);
    std::printf("\n");
    for (std::size_t i = 1; i < rep.logLikelihood.size(); ++i) {
      EXPECT_GE(rep.logLikelihood[i],
                rep.logLikelihood[i - 1] - 1e-9 * std::abs(rep.logLikelihood[i - 1]))
          << name << " iteration " << i;
    }
    // The returned model is the best seen, and its log P is the exact one.
    const double best = *std::max_element(rep.logLikelihood.begin(), rep.logLikelihood.end());
    double total = 0.0, reference = 0.0;
    for (const Sequence& s : data) {
      total += logLikelihood(m, s);
      reference += referenceLogLikelihood(m, s);
    }
    EXPECT_NEAR(total, best, 1e-9 * std::abs(best)) << name;
    EXPECT_EQ(rep.bestLogLikelihood(), best) << name;
    EXPECT_LE(rep.largestDecrease, 1e-9 * std::abs(best)) << name;
    EXPECT_NEAR(total, reference, 1e-9 * std::abs(reference)) << name;
    EXPECT_GT(total, rep.logLikelihood.front()) << name;
  }
}

TEST(HmmSynthetic, RecognizesHeldOutPerformances) {
  EXPECT_GE(heldOutAccuracy(0.0), 0.99);
}

TEST(HmmSynthetic, RecognizesWithTwentyPercentOfMarkersMissing) {
  EXPECT_GE(heldOutAccuracy(0.2), 0.97);
}

}  // namespace
}  // namespace mimetic::hmm
