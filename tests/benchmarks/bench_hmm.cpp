// HMM timings at the size of the issue: 20 states x 67-D diagonal Gaussians, 200-frame
// sequences; Baum-Welch over 5 sequences x 20 iterations; the online update of 12 models.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"
#include "mimetic/learning/hmm/online_recognizer.hpp"

namespace mimetic::hmm {
namespace {

constexpr int kStates = 20, kDims = 67, kFrames = 200;

GaussianHmm periodicModel(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GaussianHmm m;
  m.topology = Topology::Periodic;
  m.pi = Eigen::VectorXd::Constant(kStates, 1.0 / kStates);
  m.A = Eigen::MatrixXd::Zero(kStates, kStates);
  for (int i = 0; i < kStates; ++i) {
    m.A(i, i) = 0.9;
    m.A(i, (i + 1) % kStates) = 0.1;
  }
  m.means.resize(kDims, kStates);
  m.variances.resize(kDims, kStates);
  for (int j = 0; j < kStates; ++j) {
    for (int k = 0; k < kDims; ++k) {
      m.means(k, j) = u(rng);
      m.variances(k, j) = 0.01 + 0.05 * u(rng);
    }
  }
  return m;
}

void BM_Forward(benchmark::State& state) {
  std::mt19937_64 rng(1);
  const GaussianHmm m = periodicModel(rng);
  const Sequence s = sample(m, kFrames, rng).sequence;
  for (auto _ : state) benchmark::DoNotOptimize(logLikelihood(m, s));
}
BENCHMARK(BM_Forward)->Unit(benchmark::kMicrosecond);

void BM_BaumWelch20Iterations(benchmark::State& state) {
  std::mt19937_64 rng(2);
  const GaussianHmm truth = periodicModel(rng);
  std::vector<Sequence> data;
  for (int s = 0; s < 5; ++s) data.push_back(sample(truth, kFrames, rng).sequence);
  TrainOptions o;
  o.states = kStates;
  o.topology = Topology::Periodic;
  o.maxIterations = 20;
  o.tolerance = 0.0;  // exactly 20 iterations
  const GaussianHmm initial = initializeUniform(data, o);
  for (auto _ : state) benchmark::DoNotOptimize(baumWelch(initial, data, o));
}
BENCHMARK(BM_BaumWelch20Iterations)->Unit(benchmark::kMillisecond);

void BM_OnlineUpdate12Models(benchmark::State& state) {
  std::mt19937_64 rng(3);
  std::vector<GaussianHmm> models;
  for (int m = 0; m < 12; ++m) models.push_back(periodicModel(rng));
  const Sequence s = sample(models[0], kFrames, rng).sequence;
  OnlineRecognizer r(models, OnlineOptions{});
  int t = 0;
  for (auto _ : state) {
    r.update(s.values.col(t).data(), nullptr);
    t = (t + 1) % kFrames;
  }
}
BENCHMARK(BM_OnlineUpdate12Models)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mimetic::hmm
namespace mimetic::hmm {
namespace {
void BM_Emissions(benchmark::State& state) {
  std::mt19937_64 rng(1);
  const GaussianHmm m = periodicModel(rng);
  const Sequence s = sample(m, kFrames, rng).sequence;
  for (auto _ : state) benchmark::DoNotOptimize(emissionLogDensities(m, s));
}
BENCHMARK(BM_Emissions)->Unit(benchmark::kMicrosecond);
}  // namespace
}  // namespace mimetic::hmm
