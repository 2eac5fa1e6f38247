// The online forward filters: equal to the batch forward pass (eq. 5) frame by frame, the window
// score equal to the batch log-scales summed over the window, a chained change of motion picked
// up, bad frames handled, no allocation after configure, and every configuration error.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "expect_error.hpp"
#include "mimetic/learning/hmm/online_recognizer.hpp"

namespace mimetic::hmm {
namespace {

GaussianHmm randomModel(Topology topology, int states, int dims, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GaussianHmm m;
  m.topology = topology;
  const auto allowed = allowedTransitions(topology, states);
  const auto starts = allowedStarts(topology, states);
  m.pi.resize(states);
  m.A.resize(states, states);
  for (int i = 0; i < states; ++i) {
    m.pi(i) = starts(i) ? 0.1 + u(rng) : 0.0;
    for (int j = 0; j < states; ++j) m.A(i, j) = allowed(i, j) ? 0.1 + u(rng) : 0.0;
    m.A.row(i) /= m.A.row(i).sum();
  }
  m.pi /= m.pi.sum();
  m.means.resize(dims, states);
  m.variances.resize(dims, states);
  for (int j = 0; j < states; ++j) {
    for (int k = 0; k < dims; ++k) {
      m.means(k, j) = 4.0 * u(rng) - 2.0;
      m.variances(k, j) = 0.05 + 0.3 * u(rng);
    }
  }
  return m;
}

std::vector<GaussianHmm> modelSet(std::mt19937_64& rng) {
  return {randomModel(Topology::Periodic, 6, 5, rng), randomModel(Topology::LeftToRight, 4, 5, rng),
          randomModel(Topology::Ergodic, 5, 5, rng)};
}

/// Hides elements at random and one whole frame.
Sequence partial(Sequence s, std::mt19937_64& rng) {
  s.mask.assign(static_cast<std::size_t>(s.values.size()), 1);
  std::bernoulli_distribution drop(0.2);
  for (std::size_t i = 0; i < s.mask.size(); ++i) {
    if (drop(rng)) {
      s.mask[i] = 0;
      s.values.data()[i] = std::nan("");
    }
  }
  for (int k = 0; k < s.dims(); ++k) s.mask[static_cast<std::size_t>(7 * s.dims() + k)] = 0;
  return s;
}

void feed(OnlineRecognizer& r, const Sequence& s, int frame) {
  const auto d = static_cast<std::size_t>(s.dims());
  r.update(s.values.col(frame).data(),
           s.mask.empty() ? nullptr : &s.mask[static_cast<std::size_t>(frame) * d]);
}

TEST(OnlineRecognizer, WithoutForgettingEqualsTheBatchForwardPass) {
  std::mt19937_64 rng(1);
  const std::vector<GaussianHmm> models = modelSet(rng);
  const Sequence s = partial(sample(models[0], 80, rng).sequence, rng);
  OnlineOptions o;
  o.window = 0;
  o.forgetting = 1.0;
  o.restartProbability = 0.0;
  OnlineRecognizer r(models, o);
  for (int t = 0; t < s.frames(); ++t) feed(r, s, t);
  for (int m = 0; m < 3; ++m) {
    const ForwardResult batch = forward(models[static_cast<std::size_t>(m)], s);
    EXPECT_NEAR(r.scores()(m), batch.logLikelihood, 1e-9 * std::abs(batch.logLikelihood));
    EXPECT_LT((r.stateDistribution(m) - batch.alpha.col(s.frames() - 1)).cwiseAbs().maxCoeff(),
              1e-9);
  }
}

TEST(OnlineRecognizer, WindowScoreIsTheBatchLogScalesOverTheWindow) {
  std::mt19937_64 rng(2);
  const std::vector<GaussianHmm> models = modelSet(rng);
  const Sequence s = partial(sample(models[2], 120, rng).sequence, rng);
  OnlineOptions o;
  o.window = 25;
  o.restartProbability = 0.0;
  OnlineRecognizer r(models, o);
  std::vector<ForwardResult> batch;
  for (const GaussianHmm& m : models) batch.push_back(forward(m, s));
  for (int t = 0; t < s.frames(); ++t) {
    feed(r, s, t);
    for (int m = 0; m < 3; ++m) {
      const Eigen::VectorXd& ls = batch[static_cast<std::size_t>(m)].logScale;
      const int from = std::max(0, t - o.window + 1);
      const double expected = ls.segment(from, t - from + 1).sum();
      ASSERT_NEAR(r.scores()(m), expected, 1e-8 * (1.0 + std::abs(expected)))
          << "model " << m << " frame " << t;
    }
  }
}

TEST(OnlineRecognizer, FollowsAChangeOfMotionWithoutAPause) {
  std::mt19937_64 rng(3);
  const std::vector<GaussianHmm> models = modelSet(rng);
  const Sequence a = sample(models[0], 150, rng).sequence;
  const Sequence b = sample(models[1], 150, rng).sequence;
  OnlineRecognizer r(models, OnlineOptions{});
  int rightA = 0, rightB = 0;
  for (int t = 0; t < a.frames(); ++t) {
    feed(r, a, t);
    rightA += t >= 60 && r.best() == 0 ? 1 : 0;
  }
  for (int t = 0; t < b.frames(); ++t) {
    feed(r, b, t);
    rightB += t >= 60 && r.best() == 1 ? 1 : 0;
  }
  // After one window of each motion, the table's best row is the motion being performed.
  EXPECT_EQ(rightA, 90);
  EXPECT_EQ(rightB, 90);
}

TEST(OnlineRecognizer, BadFramesAreReportedAndHarmless) {
  std::mt19937_64 rng(4);
  const std::vector<GaussianHmm> models = modelSet(rng);
  OnlineRecognizer r(models, OnlineOptions{});
  double x[5] = {0.1, 0.2, 0.3, 0.4, 0.5};
  EXPECT_EQ(r.update(x, nullptr), OnlineStatus::Ok);
  const Eigen::VectorXd before = r.scores();
  x[2] = std::nan("");
  EXPECT_EQ(r.update(x, nullptr), OnlineStatus::NonFinite);
  EXPECT_EQ(r.scores(), before);
  EXPECT_EQ(r.frames(), 1);
  const std::uint8_t none[5] = {0, 0, 0, 0, 0};
  EXPECT_EQ(r.update(x, none), OnlineStatus::NothingObserved);  // the NaN is not observed
  EXPECT_TRUE(r.scores().allFinite());
  EXPECT_EQ(r.frames(), 2);
  r.reset();
  EXPECT_EQ(r.frames(), 0);
  EXPECT_EQ(r.best(), -1);
}

TEST(OnlineRecognizer, UpdateAndResetDoNotAllocate) {
  std::mt19937_64 rng(5);
  const std::vector<GaussianHmm> models = modelSet(rng);
  const Sequence s = partial(sample(models[1], 100, rng).sequence, rng);
  for (const OnlineOptions& o : {OnlineOptions{}, OnlineOptions{0, 0.95, 0.01}}) {
    OnlineRecognizer r(models, o);
    test::AllocGuard guard;
    for (int t = 0; t < s.frames(); ++t) feed(r, s, t);
    r.reset();
    feed(r, s, 0);
    EXPECT_EQ(guard.allocations(), 0u);
  }
}

TEST(OnlineRecognizer, ConfigurationErrorsNameTheProblem) {
  std::mt19937_64 rng(6);
  std::vector<GaussianHmm> models = modelSet(rng);
  auto expectError = [](const std::vector<GaussianHmm>& m, const OnlineOptions& o,
                        const char* text) {
    test::expectThrowsWith<std::invalid_argument>([&] { OnlineRecognizer r(m, o); }, {text});
  };
  expectError({}, OnlineOptions{}, "no models");
  expectError(models, OnlineOptions{-1, 1.0, 0.0}, "window");
  expectError(models, OnlineOptions{0, 0.0, 0.0}, "forgetting");
  expectError(models, OnlineOptions{10, 1.0, 1.0}, "restartProbability");
  std::vector<GaussianHmm> mixed = models;
  mixed.push_back(randomModel(Topology::Ergodic, 3, 4, rng));
  expectError(mixed, OnlineOptions{}, "model 3 has 4 dimensions");
  std::vector<GaussianHmm> broken = models;
  broken[1].A(0, 0) = -0.5;
  expectError(broken, OnlineOptions{}, "model 1: hmm: A(0, 0) is not a probability");
  std::vector<GaussianHmm> full = models;
  full[2].covariance = Covariance::Full;
  for (int j = 0; j < full[2].states(); ++j) {
    full[2].covariances.emplace_back(full[2].variances.col(j).asDiagonal());
  }
  expectError(full, OnlineOptions{}, "model 2 has full covariances");
}

}  // namespace
}  // namespace mimetic::hmm
