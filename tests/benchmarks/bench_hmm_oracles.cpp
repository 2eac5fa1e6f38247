// HMM timings against GHMM 0.9 (libghmm, C) at the size of the issue: 20 states x 67-D Gaussians,
// forward over 200 frames, Baum-Welch over 5 sequences x 200 frames x 20 iterations. GHMM's
// multivariate normal is full covariance only, so the like-for-like pair is GHMM against our
// full-covariance model, on the same data and the same initial model (initializeUniform with
// Covariance::Full, converted by tests/oracle/ghmm_support). The data are those of bench_hmm's
// BM_Forward and BM_BaumWelch20Iterations (same generator, same seeds).
//
// GHMM quirks (see tests/oracle/test_ghmm_oracle.cpp):
//   - ghmm_cmodel_logp wants the number of doubles, T * d, as the sequence length;
//   - ghmm_cmodel_baum_welch stops on its own relative-gain rule (1e-4) whatever eps it is
//     given, so 20 iterations here are 20 calls with max_iter = 1 (one E-step and one M-step
//     each, no extra likelihood pass);
//   - with fewer frames per state than dimensions (here about 50 < 67) GHMM's M-step leaves a
//     singular covariance (it has no floor or ridge), and its next E-step fails or goes NaN.
//     BM_GhmmBaumWelch20Iterations reports that as an error; BM_GhmmBaumWelch20StepsAlongOurs
//     times 20 GHMM steps each started from our iterate (conversion untimed), which is GHMM's
//     cost of 20 iterations on well-posed models.
// Ours: baumWelch with tolerance 0 stops at the first step whose likelihood gain is < 0 (at this
// size after 16 diagonal and 3 full-covariance iterations), so the exact-20 figures are
// BM_Ours*BaumWelch20StepsAlongOurs (20 one-step calls, the extra E-step of each subtracted).
//
// `bench_hmm_oracles --write-pomegranate-inputs=DIR` writes the diagonal models and data in the
// format of tests/oracle/pomegranate_oracle.py (for tools/bench/pomegranate_bench.py) and exits.
#include <benchmark/benchmark.h>
#include <ghmm/sfoba.h>
#include <ghmm/sreestimate.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "ghmm_support.hpp"
#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm {
namespace {

constexpr int kStates = 20, kDims = 67, kFrames = 200, kSequences = 5, kIterations = 20;
using Index = Eigen::Index;

/// bench_hmm.cpp's generator (same draws for the same seed).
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

/// bench_hmm's BM_Forward problem: the model and one 200-frame sequence.
struct ForwardProblem {
  GaussianHmm model;
  Sequence sequence;
};
const ForwardProblem& forwardProblem() {
  static const ForwardProblem p = [] {
    std::mt19937_64 rng(1);
    ForwardProblem f;
    f.model = periodicModel(rng);
    f.sequence = sample(f.model, kFrames, rng).sequence;
    return f;
  }();
  return p;
}

/// bench_hmm's BM_BaumWelch20Iterations problem, with the full-covariance initial model too.
struct TrainProblem {
  std::vector<Sequence> data;
  TrainOptions diagonal, full;
  GaussianHmm initialDiagonal, initialFull;
  /// Our iterates lambda_0 .. lambda_20, one Baum-Welch step apart (baumWelch itself stops
  /// earlier at this size: its likelihood decreases at some step, and tolerance 0 stops there).
  std::vector<GaussianHmm> diagonalIterates, fullIterates;
};
const TrainProblem& trainProblem() {
  static const TrainProblem p = [] {
    std::mt19937_64 rng(2);
    const GaussianHmm truth = periodicModel(rng);
    TrainProblem t;
    for (int s = 0; s < kSequences; ++s) t.data.push_back(sample(truth, kFrames, rng).sequence);
    t.diagonal.states = kStates;
    t.diagonal.topology = Topology::Periodic;
    t.diagonal.maxIterations = kIterations;
    t.diagonal.tolerance = 0.0;  // exactly 20 iterations
    t.full = t.diagonal;
    t.full.covariance = Covariance::Full;
    t.initialDiagonal = initializeUniform(t.data, t.diagonal);
    t.initialFull = initializeUniform(t.data, t.full);
    for (const bool full : {false, true}) {
      TrainOptions one = full ? t.full : t.diagonal;
      one.maxIterations = 1;
      std::vector<GaussianHmm>& it = full ? t.fullIterates : t.diagonalIterates;
      it.push_back(full ? t.initialFull : t.initialDiagonal);
      for (int i = 0; i < kIterations; ++i) it.push_back(baumWelch(it.back(), t.data, one));
    }
    return t;
  }();
  return p;
}

/// The full-covariance forward problem: our initial full-covariance model (the Baum-Welch
/// starting point) and the first 200-frame training sequence.
const GaussianHmm& fullForwardModel() {
  return trainProblem().initialFull;
}
const Sequence& fullForwardSequence() {
  return trainProblem().data.front();
}

double relDiff(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

// ---- ours, full covariance ---------------------------------------------------------------------

void BM_OursFullForward(benchmark::State& state) {
  const GaussianHmm& m = fullForwardModel();
  const Sequence& s = fullForwardSequence();
  double l = 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(l = logLikelihood(m, s));
  state.counters["logL"] = l;
}
BENCHMARK(BM_OursFullForward)->Unit(benchmark::kMicrosecond);

void BM_OursFullBaumWelch20Iterations(benchmark::State& state) {
  const TrainProblem& p = trainProblem();
  TrainReport report;
  for (auto _ : state) benchmark::DoNotOptimize(baumWelch(p.initialFull, p.data, p.full, &report));
  state.counters["iterations"] = report.iterations;
  state.counters["logL"] = report.logLikelihood.back();
}
BENCHMARK(BM_OursFullBaumWelch20Iterations)->Unit(benchmark::kMillisecond);

/// Our 20 steps along our own iterates, an exact 20 E-steps and 20 M-steps (for the figures
/// against GHMM's steps and pomegranate's 20 iterations): baumWelch(lambda_i, maxIterations = 1)
/// does an E-step, an M-step and the E-step of lambda_{i+1} (to report its likelihood); the time
/// of that last E-step (posteriors of lambda_{i+1} on every sequence, timed separately) is
/// subtracted.
void oursStepsAlongOurs(benchmark::State& state, bool full) {
  using Clock = std::chrono::steady_clock;
  const TrainProblem& p = trainProblem();
  TrainOptions one = full ? p.full : p.diagonal;
  one.maxIterations = 1;
  const std::vector<GaussianHmm>& it = full ? p.fullIterates : p.diagonalIterates;
  for (auto _ : state) {
    double seconds = 0.0;
    for (std::size_t i = 0; i < kIterations; ++i) {
      const auto t0 = Clock::now();
      benchmark::DoNotOptimize(baumWelch(it[i], p.data, one));
      const auto t1 = Clock::now();
      for (const Sequence& s : p.data) benchmark::DoNotOptimize(posteriors(it[i + 1], s));
      const auto t2 = Clock::now();
      seconds += std::chrono::duration<double>((t1 - t0) - (t2 - t1)).count();
    }
    state.SetIterationTime(seconds);
  }
}
void BM_OursDiagonalBaumWelch20StepsAlongOurs(benchmark::State& state) {
  oursStepsAlongOurs(state, false);
}
BENCHMARK(BM_OursDiagonalBaumWelch20StepsAlongOurs)->Unit(benchmark::kMillisecond)->UseManualTime();
void BM_OursFullBaumWelch20StepsAlongOurs(benchmark::State& state) {
  oursStepsAlongOurs(state, true);
}
BENCHMARK(BM_OursFullBaumWelch20StepsAlongOurs)->Unit(benchmark::kMillisecond)->UseManualTime();

// ---- GHMM (full covariance) --------------------------------------------------------------------

void BM_GhmmForward(benchmark::State& state) {
  const auto g = oracle::toGhmm(fullForwardModel());
  Eigen::MatrixXd values = fullForwardSequence().values;  // GHMM takes a non-const pointer
  const int length = static_cast<int>(values.size());     // T * d (quirk above)
  double lp = 0.0;
  for (auto _ : state) {
    if (ghmm_cmodel_logp(&g->mo, values.data(), length, &lp) != 0) {
      state.SkipWithError("ghmm_cmodel_logp failed");
      break;
    }
    benchmark::DoNotOptimize(lp);
  }
  state.counters["logL"] = lp;
  state.counters["relDiffToOurs"] =
      relDiff(lp, logLikelihood(fullForwardModel(), fullForwardSequence()));
}
BENCHMARK(BM_GhmmForward)->Unit(benchmark::kMicrosecond);

/// One GHMM Baum-Welch iteration (max_iter = 1); false when GHMM reports an error.
bool ghmmStep(oracle::CModel& g, const oracle::CSeqs& sq, double& logp) {
  ghmm_cmodel_baum_welch_context cs{&g.mo, sq.sq, &logp, 0.0, 1};
  return ghmm_cmodel_baum_welch(&cs) == 0 && std::isfinite(logp);
}

void BM_GhmmBaumWelch20Iterations(benchmark::State& state) {
  const TrainProblem& p = trainProblem();
  const auto sq = oracle::toGhmm(p.data);
  int done = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto g = oracle::toGhmm(p.initialFull);
    state.ResumeTiming();
    double logp = 0.0;
    for (done = 0; done < kIterations && ghmmStep(*g, *sq, logp); ++done) {
    }
    if (done < kIterations) {
      state.SkipWithError(("GHMM failed at iteration " + std::to_string(done + 1) +
                           " (GHMM has no covariance floor; ~50 frames per state < 67 dimensions)")
                              .c_str());
      break;
    }
  }
  state.counters["iterations"] = done;
}
BENCHMARK(BM_GhmmBaumWelch20Iterations)->Unit(benchmark::kMillisecond);

void BM_GhmmBaumWelch20StepsAlongOurs(benchmark::State& state) {
  const TrainProblem& p = trainProblem();
  const auto sq = oracle::toGhmm(p.data);
  std::vector<double> ours;  // summed log-likelihood of our iterate i
  for (int i = 0; i < kIterations; ++i) {
    ours.push_back(0.0);
    for (const Sequence& s : p.data) {
      ours.back() += logLikelihood(p.fullIterates[static_cast<std::size_t>(i)], s);
    }
  }
  double worst = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < kIterations; ++i) {
      state.PauseTiming();
      auto g = oracle::toGhmm(p.fullIterates[static_cast<std::size_t>(i)]);
      state.ResumeTiming();
      double logp = 0.0;
      if (!ghmmStep(*g, *sq, logp)) {
        state.SkipWithError(("GHMM step " + std::to_string(i + 1) + " failed").c_str());
        return;
      }
      // GHMM's logp is that of the model it started from, our iterate i.
      worst = std::max(worst, relDiff(logp, ours[static_cast<std::size_t>(i)]));
    }
  }
  state.counters["relDiffLogLToOurs"] = worst;
}
BENCHMARK(BM_GhmmBaumWelch20StepsAlongOurs)->Unit(benchmark::kMillisecond);

// ---- inputs for the pomegranate timing ---------------------------------------------------------

/// MODEL format of pomegranate_oracle.py: N d, pi, A (row-major), means and variances (state by
/// state).
void writeModel(const std::filesystem::path& path, const GaussianHmm& h) {
  std::ofstream f(path);
  f << std::setprecision(17) << h.states() << ' ' << h.dims() << '\n';
  for (Index i = 0; i < h.pi.size(); ++i) f << h.pi(i) << ' ';
  f << '\n';
  for (Index i = 0; i < h.A.rows(); ++i) {
    for (Index j = 0; j < h.A.cols(); ++j) f << h.A(i, j) << ' ';
  }
  f << '\n';
  for (const Eigen::MatrixXd* m : {&h.means, &h.variances}) {
    for (Index j = 0; j < m->cols(); ++j) {
      for (Index k = 0; k < m->rows(); ++k) f << (*m)(k, j) << ' ';
    }
    f << '\n';
  }
}

/// DATA format of pomegranate_oracle.py: S, then per sequence T and the T x d values.
void writeData(const std::filesystem::path& path, const std::vector<Sequence>& data) {
  std::ofstream f(path);
  f << std::setprecision(17) << data.size() << '\n';
  for (const Sequence& s : data) {
    f << s.frames() << '\n';
    for (Index t = 0; t < s.values.cols(); ++t) {
      for (Index k = 0; k < s.values.rows(); ++k) f << s.values(k, t) << ' ';
      f << '\n';
    }
  }
}

int writePomegranateInputs(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const ForwardProblem& fp = forwardProblem();
  const TrainProblem& tp = trainProblem();
  writeModel(dir / "forward_model.txt", fp.model);
  writeData(dir / "forward_data.txt", {fp.sequence});
  writeModel(dir / "bw_model.txt", tp.initialDiagonal);
  writeData(dir / "bw_data.txt", tp.data);
  TrainReport report;
  baumWelch(tp.initialDiagonal, tp.data, tp.diagonal, &report);
  // Our figures, for the script's sanity check: forward log-likelihood; summed log-likelihood of
  // the initial and of the last diagonal iterate; the number of iterations done.
  std::ofstream f(dir / "ours.txt");
  f << std::setprecision(17) << logLikelihood(fp.model, fp.sequence) << '\n'
    << report.logLikelihood.front() << '\n'
    << report.logLikelihood.back() << '\n'
    << report.iterations << '\n';
  return f ? 0 : 1;
}

}  // namespace
}  // namespace mimetic::hmm

int main(int argc, char** argv) {
  constexpr std::string_view kWrite = "--write-pomegranate-inputs=";
  for (int i = 1; i < argc; ++i) {
    const std::string_view a(argv[i]);
    if (a.starts_with(kWrite)) return mimetic::hmm::writePomegranateInputs(a.substr(kWrite.size()));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
