// Independent oracle: pomegranate 0.14 (python3) forward log-likelihoods of a diagonal Gaussian
// HMM of the paper's size (20 states, 67-D) on the same model and data. The script runs through
// std::system with /usr/bin/python3; model, data and results pass through files in a temporary
// directory. Skips (with the reason) when python3 or pomegranate is unavailable.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::oracle {
namespace {

using hmm::GaussianHmm;
using hmm::Sequence;
using Index = Eigen::Index;

GaussianHmm randomDiagonal(int n, int d, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.1, 1.0), m(-2.0, 2.0), v(0.05, 1.5);
  GaussianHmm h;
  h.topology = hmm::Topology::Periodic;
  const auto allowed = hmm::allowedTransitions(h.topology, n);
  h.pi = Eigen::VectorXd::Zero(n);
  h.A = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < n; ++i) {
    h.pi(i) = u(rng);
    for (Index j = 0; j < n; ++j) {
      if (allowed(i, j)) h.A(i, j) = u(rng) + (i == j ? 4.0 : 0.0);
    }
    h.A.row(i) /= h.A.row(i).sum();
  }
  h.pi /= h.pi.sum();
  h.means.resize(d, n);
  h.variances.resize(d, n);
  for (Index r = 0; r < h.means.size(); ++r) {
    h.means(r) = m(rng);
    h.variances(r) = v(rng);
  }
  hmm::validate(h);
  return h;
}

void writeModel(const std::filesystem::path& p, const GaussianHmm& h) {
  std::ofstream f(p);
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

void writeData(const std::filesystem::path& p, const std::vector<Sequence>& data) {
  std::ofstream f(p);
  f << std::setprecision(17) << data.size() << '\n';
  for (const Sequence& s : data) {
    f << s.frames() << '\n';
    for (Index t = 0; t < s.values.cols(); ++t) {
      for (Index k = 0; k < s.values.rows(); ++k) f << s.values(k, t) << ' ';
      f << '\n';
    }
  }
}

TEST(PomegranateOracle, DiagonalForwardLogLikelihoodAgrees) {
  if (std::system("/usr/bin/python3 -c 'import numpy, pomegranate' > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 cannot import numpy and pomegranate";
  }
  std::mt19937_64 rng(61);
  const GaussianHmm h = randomDiagonal(20, 67, rng);
  std::vector<Sequence> data;
  for (int k = 0; k < 3; ++k) data.push_back(hmm::sample(h, 200, rng).sequence);

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("mimetic_pomegranate_" + std::to_string(::getpid()) + "_" + std::to_string(rng() % 100000));
  std::filesystem::create_directories(dir);
  writeModel(dir / "model.txt", h);
  writeData(dir / "data.txt", data);
  const std::string cmd = std::string("/usr/bin/python3 '") + MIMETIC_POMEGRANATE_SCRIPT + "' '" +
                          (dir / "model.txt").string() + "' '" + (dir / "data.txt").string() +
                          "' '" + (dir / "out.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  std::vector<double> theirs;
  {
    std::ifstream f(dir / "out.txt");
    double v = 0.0;
    while (f >> v) theirs.push_back(v);
  }
  std::filesystem::remove_all(dir);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 77) GTEST_SKIP() << "pomegranate unavailable";
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << " failed: " << status;
  ASSERT_EQ(theirs.size(), data.size());
  double worst = 0.0;
  for (std::size_t s = 0; s < data.size(); ++s) {
    const double ours = hmm::logLikelihood(h, data[s]);
    const double rel = std::abs(ours - theirs[s]) / std::abs(theirs[s]);
    EXPECT_LT(rel, 1e-6) << "sequence " << s << ": ours " << ours << ", pomegranate " << theirs[s];
    worst = std::max(worst, rel);
  }
  std::cout << "[ MEASURED ] diagonal 20 x 67-D forward: max relative difference to pomegranate "
            << worst << "\n";
}

}  // namespace
}  // namespace mimetic::oracle
