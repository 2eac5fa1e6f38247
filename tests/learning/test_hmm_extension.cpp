// Adding output elements (sec. 4.4, step 4): the old parameters stay bit-identical, the new ones
// are the per-state statistics of the Viterbi-aligned frames, recognition on the old dimensions
// is unchanged, and bad input is refused.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "expect_error.hpp"
#include "mimetic/learning/hmm/extension.hpp"

namespace mimetic::hmm {
namespace {

/// A left-to-right truth over 3 + 1 dimensions: the 4th (a "hand distance") falls with the state.
GaussianHmm truth() {
  GaussianHmm m;
  m.topology = Topology::LeftToRight;
  const int n = 4;
  m.pi = Eigen::VectorXd::Zero(n);
  m.pi(0) = 1.0;
  m.A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    m.A(i, i) = i + 1 < n ? 0.9 : 1.0;
    if (i + 1 < n) m.A(i, i + 1) = 0.1;
  }
  m.means.resize(4, n);
  m.means << 0, 1, 2, 3,  //
      1, 0, 1, 0,         //
      -1, -1, 1, 1,       //
      0.8, 0.6, 0.3, 0.05;
  m.variances = Eigen::MatrixXd::Constant(4, n, 0.04);
  m.variances.row(3).setConstant(1e-4);
  return m;
}

struct Data {
  std::vector<Sequence> original, added;
};

Data split(const std::vector<Sequence>& full) {
  Data d;
  for (const Sequence& s : full) {
    Sequence o, a;
    o.values = s.values.topRows(3);
    a.values = s.values.bottomRows(1);
    d.original.push_back(o);
    d.added.push_back(a);
  }
  return d;
}

TEST(HmmExtension, OldParametersStayBitIdenticalAndNewOnesFollowTheAlignment) {
  std::mt19937_64 rng(3);
  const GaussianHmm t = truth();
  std::vector<Sequence> full;
  for (int s = 0; s < 5; ++s) full.push_back(sample(t, 60, rng).sequence);
  const Data data = split(full);
  // The model that was "trained" on the original dimensions: the truth without its 4th row, so
  // the aligned states are the true ones and the new means can be checked against the truth.
  GaussianHmm trained = t;
  trained.means.conservativeResize(3, Eigen::NoChange);
  trained.variances.conservativeResize(3, Eigen::NoChange);
  const GaussianHmm extended = addOutputDimensions(trained, data.original, data.added);
  ASSERT_NO_THROW(validate(extended));
  ASSERT_EQ(extended.dims(), 4);
  EXPECT_EQ(extended.pi, trained.pi);
  EXPECT_EQ(extended.A, trained.A);
  EXPECT_EQ(Eigen::MatrixXd(extended.means.topRows(3)), trained.means);
  EXPECT_EQ(Eigen::MatrixXd(extended.variances.topRows(3)), trained.variances);
  // The new means, recomputed here from the Viterbi paths.
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(4), count = Eigen::VectorXd::Zero(4);
  for (std::size_t s = 0; s < full.size(); ++s) {
    const ViterbiResult v = viterbi(trained, data.original[s]);
    for (int f = 0; f < full[s].frames(); ++f) {
      sum(v.path[static_cast<std::size_t>(f)]) += data.added[s].values(0, f);
      count(v.path[static_cast<std::size_t>(f)]) += 1.0;
    }
  }
  for (int j = 0; j < 4; ++j) {
    ASSERT_GT(count(j), 0.0);
    EXPECT_NEAR(extended.means(3, j), sum(j) / count(j), 1e-12);
    EXPECT_NEAR(extended.means(3, j), t.means(3, j), 0.02) << "state " << j;
  }
}

TEST(HmmExtension, RecognitionOnTheOldDimensionsIsUnchanged) {
  std::mt19937_64 rng(4);
  const GaussianHmm t = truth();
  std::vector<Sequence> full;
  for (int s = 0; s < 3; ++s) full.push_back(sample(t, 100, rng).sequence);
  const Data data = split(full);
  TrainOptions o;
  o.states = 4;
  o.topology = Topology::LeftToRight;
  const GaussianHmm trained = train(data.original, o);
  const GaussianHmm extended = addOutputDimensions(trained, data.original, data.added);
  // The person's motion has no hand-distance element: it is missing, hence marginalized.
  Sequence observed = full[0];
  observed.mask.assign(static_cast<std::size_t>(observed.values.size()), 1);
  for (int f = 0; f < observed.frames(); ++f)
    observed.mask[static_cast<std::size_t>(4 * f + 3)] = 0;
  const double before = logLikelihood(trained, data.original[0]);
  EXPECT_NEAR(logLikelihood(extended, observed), before, 1e-9 * std::abs(before));
}

TEST(HmmExtension, FullCovarianceGetsAnUncorrelatedNewBlock) {
  std::mt19937_64 rng(5);
  const GaussianHmm t = truth();
  std::vector<Sequence> full;
  for (int s = 0; s < 4; ++s) full.push_back(sample(t, 150, rng).sequence);
  const Data data = split(full);
  TrainOptions o;
  o.states = 4;
  o.topology = Topology::LeftToRight;
  o.covariance = Covariance::Full;
  const GaussianHmm trained = train(data.original, o);
  const GaussianHmm extended = addOutputDimensions(trained, data.original, data.added);
  ASSERT_NO_THROW(validate(extended));
  for (int j = 0; j < 4; ++j) {
    const Eigen::MatrixXd& c = extended.covariances[static_cast<std::size_t>(j)];
    EXPECT_EQ(Eigen::MatrixXd(c.topLeftCorner(3, 3)),
              trained.covariances[static_cast<std::size_t>(j)]);
    EXPECT_EQ(c.topRightCorner(3, 1).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(c(3, 3), extended.variances(3, j));
  }
}

TEST(HmmExtension, RefusesMismatchedInput) {
  std::mt19937_64 rng(6);
  const GaussianHmm t = truth();
  const Data data = split({sample(t, 50, rng).sequence, sample(t, 60, rng).sequence});
  TrainOptions o;
  o.states = 4;
  o.topology = Topology::LeftToRight;
  const GaussianHmm m = train(data.original, o);
  auto expectError = [&](const std::vector<Sequence>& orig, const std::vector<Sequence>& add,
                         const char* text) {
    test::expectThrowsWith<std::invalid_argument>([&] { addOutputDimensions(m, orig, add); },
                                                  {text});
  };
  expectError({}, {}, "no sequences");
  expectError(data.original, {data.added[0]}, "2 original sequences but 1");
  std::vector<Sequence> swapped = {data.added[1], data.added[0]};
  expectError(data.original, swapped, "sequence 0: 60 frames of new values for 50 frames");
  std::vector<Sequence> wide = data.added;
  wide[1].values = Eigen::MatrixXd::Zero(2, 60);
  expectError(data.original, wide, "sequence 1 has 2 new dimensions");
  std::vector<Sequence> hidden = data.added;
  for (Sequence& s : hidden) s.mask.assign(static_cast<std::size_t>(s.values.size()), 0);
  expectError(data.original, hidden, "new dimension 0 is never observed");
}

}  // namespace
}  // namespace mimetic::hmm
