// Generation from motion primitives (sec. 4.6, footnote 8): expected-duration and Monte Carlo
// decoding on hand-built models, the features-to-markers inverse, and Figs. 17-18: generated
// Bye-Bye and Leaning Left stay close to what they were trained from and the marker controller
// follows them within joint limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "mimetic/learning/hmm/generation.hpp"
#include "mimetic/learning/hmm/observations.hpp"
#include "mimetic/learning/imitation/imitation.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"
#include "robots.hpp"

namespace mimetic::hmm {
namespace {

/// A 1-D chain whose state j emits mean j, with self-transition `stay` everywhere.
GaussianHmm ramp(Topology topology, int states, double stay) {
  GaussianHmm m;
  m.topology = topology;
  m.pi = Eigen::VectorXd::Zero(states);
  m.pi(0) = 1.0;
  m.A = Eigen::MatrixXd::Zero(states, states);
  for (int j = 0; j < states; ++j) {
    const bool last = j + 1 == states;
    if (last && topology == Topology::LeftToRight) {
      m.A(j, j) = 1.0;
    } else {
      m.A(j, j) = stay;
      m.A(j, (j + 1) % states) = 1.0 - stay;
    }
  }
  m.means.resize(1, states);
  for (int j = 0; j < states; ++j) m.means(0, j) = j;
  m.variances = Eigen::MatrixXd::Constant(1, states, 0.01);
  return m;
}

TEST(HmmGeneration, ExpectedDurationsAreOneOverOneMinusStay) {
  GaussianHmm m = ramp(Topology::LeftToRight, 4, 0.9);
  m.A(1, 1) = 0.8;
  m.A(1, 2) = 0.2;
  const Eigen::VectorXd d = expectedDurations(m);
  EXPECT_NEAR(d(0), 10.0, 1e-9);
  EXPECT_NEAR(d(1), 5.0, 1e-9);
  EXPECT_NEAR(d(2), 10.0, 1e-9);
  EXPECT_NEAR(d(3), 25.0 / 3.0, 1e-9);  // absorbing: mean of the others
}

TEST(HmmGeneration, ExpectedDurationRampIsMonotoneAndSpansTheMeans) {
  const GaussianHmm m = ramp(Topology::LeftToRight, 5, 0.9);
  const Eigen::MatrixXd g = generateExpectedDuration(m);
  ASSERT_EQ(g.cols(), 50);  // 5 states x 10 expected frames
  for (Eigen::Index c = 1; c < g.cols(); ++c) EXPECT_GE(g(0, c), g(0, c - 1) - 1e-12);
  EXPECT_NEAR(g(0, 0), 0.0, 1e-12);               // before the first centre: state 0's mean
  EXPECT_NEAR(g(0, g.cols() - 1), 4.0, 1e-12);    // after the last centre: the last mean
  EXPECT_NEAR(g(0, 25), 2.0 + 0.5 / 10.0, 1e-9);  // frame 25.5 is 0.05 past state 2's centre
}

TEST(HmmGeneration, PeriodicModelClosesTheLoop) {
  const GaussianHmm m = ramp(Topology::Periodic, 4, 0.75);  // 4 frames per state
  const Eigen::MatrixXd g = generateExpectedDuration(m, 16);
  // Before state 0's centre the trajectory comes from the last mean (3), after state 3's centre
  // it goes back towards the first (0): continuous across the period's wrap, where it is 1.5.
  EXPECT_NEAR(g(0, 0), 0.375 * 3.0, 1e-9);   // t = 0.5: 5/8 of the way from 3 to 0
  EXPECT_NEAR(g(0, 15), 0.625 * 3.0, 1e-9);  // t = 15.5: 3/8 of the way from 3 to 0
  EXPECT_NEAR(0.5 * (g(0, 0) + g(0, 15)), 1.5, 1e-9);
}

TEST(HmmGeneration, ErgodicChainFollowsMostLikelySuccessors) {
  GaussianHmm m = ramp(Topology::LeftToRight, 3, 0.5);
  m.topology = Topology::Ergodic;
  m.pi << 0.2, 0.1, 0.7;
  m.A << 0.5, 0.3, 0.2,  //
      0.6, 0.3, 0.1,     //
      0.1, 0.6, 0.3;
  EXPECT_EQ(generationChain(m), (std::vector<int>{2, 1, 0}));
}

TEST(HmmGeneration, MonteCarloAveragesToTheExpectedDurationShape) {
  const GaussianHmm m = ramp(Topology::LeftToRight, 6, 0.9);
  std::mt19937_64 rng(7);
  MonteCarloOptions o;
  o.samples = 400;
  o.frames = 60;
  const Eigen::MatrixXd mc = generateMonteCarlo(m, o, rng);
  const Eigen::MatrixXd ed = generateExpectedDuration(m, 60);
  ASSERT_EQ(mc.cols(), 60);
  // Equal stays: after time normalization every state takes 1/6 of the time on average; the
  // random durations blur the steps between means (spaced 1 apart) a little.
  EXPECT_LT((mc - ed).cwiseAbs().maxCoeff(), 0.4);
  EXPECT_LT((mc - ed).norm() / std::sqrt(60.0), 0.25);
  // ... but it is a ramp from the first mean to the last.
  EXPECT_LT(mc(0, 0), 0.5);
  EXPECT_GT(mc(0, 59), 4.5);
  // Same seed, same result.
  std::mt19937_64 again(7);
  EXPECT_EQ(generateMonteCarlo(m, o, again), mc);
}

TEST(HmmGeneration, RefusesBadArguments) {
  const GaussianHmm m = ramp(Topology::LeftToRight, 3, 0.5);
  std::mt19937_64 rng(1);
  MonteCarloOptions o;
  o.samples = 0;
  EXPECT_THROW(generateMonteCarlo(m, o, rng), std::invalid_argument);
  EXPECT_THROW(generateExpectedDuration(m, -1), std::invalid_argument);
  GaussianHmm broken = m;
  broken.A(0, 0) = 2.0;
  EXPECT_THROW(generateExpectedDuration(broken), std::invalid_argument);
}

const mocap::MarkerSet& markerSet() {
  static const mocap::MarkerSet s = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  return s;
}

TEST(HmmGeneration, MarkersFromFeaturesInvertsExtraction) {
  const mocap::MarkerSequence clip =
      mocap::synthesize(mocap::randomSubject(mocap::Motion::LeaningLeft, 3), markerSet());
  const mocap::FeatureSequence f = mocap::extractFeatures(clip, markerSet());
  ASSERT_EQ(f.baseValid.front(), 1);
  const mocap::MarkerSequence back =
      mocap::markersFromFeatures(f.values, markerSet(), f.baseModel, f.basePose.front(), f.rateHz);
  ASSERT_EQ(back.frameCount(), clip.frameCount());
  ASSERT_EQ(back.markerCount(), clip.markerCount());
  double worstUpper = 0.0, worstBase = 0.0;
  for (int t = 0; t < clip.frameCount(); ++t) {
    for (int k : markerSet().upperBody) {
      worstUpper = std::max(worstUpper, (back.position(t, k) - clip.position(t, k)).norm());
    }
    for (int k : f.baseModel.markers) {
      worstBase = std::max(worstBase, (back.position(t, k) - clip.position(t, k)).norm());
    }
  }
  EXPECT_LT(worstUpper, 1e-9);  // exact inverse up to rounding
  // The base markers come from the rigid base model: off by what the synthetic pelvis markers
  // move against each other (measured 8.7 mm).
  EXPECT_LT(worstBase, 0.015);
  EXPECT_THROW(mocap::markersFromFeatures(f.values.topRows(10), markerSet(), f.baseModel,
                                          Pose::identity(), 100.0),
               std::invalid_argument);
}

/// Dynamic time warping of `x` onto the frames of `ref` (both d x T, upper-body rows only used;
/// missing elements of x are NaN and skipped): for each frame of ref, the mean of the frames of x
/// aligned to it.
Eigen::MatrixXd alignTo(const Eigen::MatrixXd& ref, const Eigen::MatrixXd& x) {
  const Eigen::Index n = ref.cols(), m = x.cols(), d = ref.rows() - mocap::kBaseFeatureDims;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n + 1, m + 1, kInf);
  cost(0, 0) = 0.0;
  for (Eigen::Index i = 1; i <= n; ++i) {
    for (Eigen::Index j = 1; j <= m; ++j) {
      const double c = (ref.col(i - 1).tail(d) - x.col(j - 1).tail(d))
                           .unaryExpr([](double v) { return std::isfinite(v) ? v * v : 0.0; })
                           .sum();
      cost(i, j) = c + std::min({cost(i - 1, j), cost(i, j - 1), cost(i - 1, j - 1)});
    }
  }
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(ref.rows(), n);
  Eigen::MatrixXd count = Eigen::MatrixXd::Zero(ref.rows(), n);
  Eigen::Index i = n, j = m;
  while (i > 0 && j > 0) {
    const auto finite = x.col(j - 1).array().isFinite();
    sum.col(i - 1) += finite.select(x.col(j - 1), 0.0).matrix();
    count.col(i - 1) += finite.cast<double>().matrix();
    const double diag = cost(i - 1, j - 1), up = cost(i - 1, j), left = cost(i, j - 1);
    if (diag <= up && diag <= left) {
      --i;
      --j;
    } else if (up < left) {
      --i;
    } else {
      --j;
    }
  }
  return sum.cwiseQuotient(count.cwiseMax(1.0));
}

/// RMS over frames and upper-body markers of the marker distance [m].
double markerRms(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::Index markers = (a.rows() - mocap::kBaseFeatureDims) / 3;
  double sum = 0.0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    for (Eigen::Index k = 0; k < markers; ++k) {
      const Eigen::Index row = mocap::kBaseFeatureDims + 3 * k;
      sum += (a.col(c).segment<3>(row) - b.col(c).segment<3>(row)).squaredNorm();
    }
  }
  return std::sqrt(sum / static_cast<double>(a.cols() * markers));
}

struct Figure {
  mocap::Motion motion;
  const char* name;
};

class GeneratedPrimitive : public ::testing::TestWithParam<Figure> {};

TEST_P(GeneratedPrimitive, StaysNearTheTrainingMeanAndIsFollowable) {
  const mocap::Motion motion = GetParam().motion;
  std::vector<mocap::FeatureSequence> exemplars;
  std::vector<Sequence> data;
  for (unsigned e = 1; e <= 5; ++e) {
    exemplars.push_back(mocap::extractFeatures(
        mocap::synthesize(mocap::randomSubject(motion, e), markerSet()), markerSet()));
    data.push_back(observationsFromFeatures(exemplars.back()));
  }
  TrainOptions o;
  o.states = 20;
  o.topology = Topology::Periodic;
  o.maxIterations = 30;
  const GaussianHmm model = train(data, o);
  std::mt19937_64 rng(11);
  MonteCarloOptions mc;
  mc.samples = 100;
  Eigen::MatrixXd generated = generateMonteCarlo(model, mc, rng);
  normalizeBaseQuaternions(generated);
  Eigen::MatrixXd expected = generateExpectedDuration(model, static_cast<int>(generated.cols()));

  // The training mean after time alignment: every exemplar warped onto the generated frames.
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(generated.rows(), generated.cols());
  for (const mocap::FeatureSequence& f : exemplars) mean += alignTo(generated, f.values) / 5.0;
  const double rmsMc = markerRms(generated, mean);
  const double rmsExpected = markerRms(expected, alignTo(expected, mean));
  std::printf(
      "%s: %d generated frames, marker RMS to the aligned training mean: Monte Carlo "
      "%.1f mm, expected duration %.1f mm\n",
      GetParam().name, static_cast<int>(generated.cols()), 1e3 * rmsMc, 1e3 * rmsExpected);
  // The deterministic decoding stays within 3.5 cm. Measured 32.8 mm (Bye-Bye) and 30.3 mm
  // (Leaning Left) since the forward-backward runs in log space and EM trains to convergence
  // (10-20 iterations); the 25-27 mm measured before came from models that EM left after 1-2
  // iterations, when a numerical underflow (chain.cpp) stopped it. Monte Carlo averages samples
  // whose state boundaries jitter by several states after whole-sequence time normalization,
  // which shrinks oscillations such as the wave (measured 31.9 mm on Bye-Bye, 25.3 mm on
  // Leaning Left).
  EXPECT_LT(rmsExpected, 0.035);
  EXPECT_LT(rmsMc, 0.045);

  // The robot follows it: generated features -> markers in the first exemplar's base frame ->
  // the marker controller, never past a joint limit.
  const mocap::MarkerSequence markers =
      mocap::markersFromFeatures(generated, markerSet(), exemplars.front().baseModel,
                                 exemplars.front().basePose.front(), exemplars.front().rateHz);
  ImitationOptions io;
  const ImitationResult r = imitate(test::defaultRobot(), markers, markerSet(), io);
  ASSERT_TRUE(r.finite);
  const double margin = *std::min_element(r.jointMargin.begin(), r.jointMargin.end());
  std::printf("%s: robot follows with worst joint-limit margin %.3f rad\n", GetParam().name,
              margin);
  EXPECT_GE(margin, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Figs17And18, GeneratedPrimitive,
                         ::testing::Values(Figure{mocap::Motion::ByeBye, "bye_bye"},
                                           Figure{mocap::Motion::LeaningLeft, "leaning_left"}),
                         [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace mimetic::hmm
