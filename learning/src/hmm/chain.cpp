#include "chain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace mimetic::hmm::chain {
namespace {
using Index = Eigen::Index;
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

Eigen::MatrixXd logOrMinusInf(const Eigen::MatrixXd& p) {
  return p.unaryExpr([](double v) { return v > 0.0 ? std::log(v) : -kInf; });
}

Eigen::MatrixXd normalizeRows(const Eigen::MatrixXd& counts,
                              const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& allowed,
                              const Eigen::MatrixXd& fallback) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(counts.rows(), counts.cols());
  for (Index i = 0; i < counts.rows(); ++i) {
    double s = 0.0;
    for (Index j = 0; j < counts.cols(); ++j) {
      if (allowed(i, j)) s += counts(i, j);
    }
    if (s > 0.0) {
      for (Index j = 0; j < counts.cols(); ++j) {
        if (allowed(i, j)) a(i, j) = counts(i, j) / s;  // outside the mask: exactly 0
      }
    } else {
      a.row(i) = fallback.row(i);
    }
  }
  return a;
}

namespace {

/// A linear sum below this may have lost terms that underflowed (exp(-745) is 0 in double,
/// exp(-708) already denormal): it is recomputed in log space. Above it, every term lost to
/// underflow is below 1e-300 of the sum, so the fast linear path is exact to rounding.
constexpr double kTiny = 1e-250;

/// The non-zero entries of A with their logs, by target column (forward) and by source row
/// (backward): the log-space fallback and xi sum over allowed transitions only.
struct Transitions {
  std::vector<Index> colStart, colSource, rowStart, rowTarget;
  std::vector<double> colLogA, rowLogA;
  explicit Transitions(const Eigen::MatrixXd& A) {
    const Index n = A.rows();
    colStart.push_back(0);
    for (Index j = 0; j < n; ++j) {
      for (Index i = 0; i < n; ++i) {
        if (A(i, j) > 0.0) {
          colSource.push_back(i);
          colLogA.push_back(std::log(A(i, j)));
        }
      }
      colStart.push_back(static_cast<Index>(colSource.size()));
    }
    rowStart.push_back(0);
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j < n; ++j) {
        if (A(i, j) > 0.0) {
          rowTarget.push_back(j);
          rowLogA.push_back(std::log(A(i, j)));
        }
      }
      rowStart.push_back(static_cast<Index>(rowTarget.size()));
    }
  }
};

/// log sum exp over entries [begin, end) of `logs`(index) + logA; -inf when all are -inf.
double logSumExp(const std::vector<Index>& index, const std::vector<double>& logA, Index begin,
                 Index end, const Eigen::VectorXd& logs) {
  double mx = -kInf;
  for (Index e = begin; e < end; ++e) {
    const auto u = static_cast<std::size_t>(e);
    mx = std::max(mx, logs(index[u]) + logA[u]);
  }
  if (!(mx > -kInf)) return -kInf;
  double sum = 0.0;
  for (Index e = begin; e < end; ++e) {
    const auto u = static_cast<std::size_t>(e);
    sum += std::exp(logs(index[u]) + logA[u] - mx);
  }
  return mx + std::log(sum);
}

/// log sum exp of a vector; -inf when every entry is -inf, NaN if one is.
double logSumExp(const Eigen::VectorXd& v) {
  const double mx = v.maxCoeff();
  if (!std::isfinite(mx)) return v.hasNaN() ? std::numeric_limits<double>::quiet_NaN() : mx;
  return mx + std::log((v.array() - mx).exp().sum());
}

/// The forward pass in log space, logAlpha(:, t) = log P(q_t = . | o_1..o_t). Linear
/// probabilities cannot carry a path that falls more than ~745 nats behind the best and later
/// wins (states of well-separated Gaussians differ by 10^4 nats per frame): it would underflow
/// to exactly 0 and be lost for good, under-reporting log P and corrupting the posteriors. Each
/// step is the scaled linear product A^T exp(a - max a) where that is exact, and a log-sum-exp
/// over the allowed predecessors where the linear sum is too small to trust.
ForwardResult forwardInLogSpace(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                                const Eigen::MatrixXd& logB, const Transitions& tr,
                                Eigen::MatrixXd& logAlpha) {
  const Index n = pi.size(), t = logB.cols();
  ForwardResult r;
  r.alpha.setZero(n, t);
  r.logScale.setZero(t);
  logAlpha.setConstant(n, t, -kInf);
  const Eigen::MatrixXd at = A.transpose();
  Eigen::VectorXd v(n), w(n), predicted(n);
  for (Index c = 0; c < t; ++c) {
    if (c == 0) {
      v = logOrMinusInf(pi) + logB.col(0);
    } else {
      const Eigen::VectorXd& prev = logAlpha.col(c - 1);
      const double m = prev.maxCoeff();  // in [-log N, 0]: the column is normalized
      w = (prev.array() - m).exp().matrix();
      predicted.noalias() = at * w;
      for (Index j = 0; j < n; ++j) {
        v(j) = predicted(j) > kTiny
                   ? std::log(predicted(j)) + m
                   : logSumExp(tr.colSource, tr.colLogA, tr.colStart[static_cast<std::size_t>(j)],
                               tr.colStart[static_cast<std::size_t>(j) + 1], prev);
      }
      v += logB.col(c);
    }
    const double scale = logSumExp(v);  // (Rabiner eq. 91) log c_t
    if (!std::isfinite(scale)) {
      r.logScale(c) = -kInf;
      r.logLikelihood = -kInf;
      return r;
    }
    logAlpha.col(c) = v.array() - scale;
    r.alpha.col(c) = logAlpha.col(c).array().exp().matrix();
    r.logScale(c) = scale;
  }
  r.logLikelihood = r.logScale.sum();  // (eq. 5) log P(O|λ) = sum_t log c_t
  return r;
}

}  // namespace

ForwardResult forward(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& logB) {
  Eigen::MatrixXd logAlpha;
  return forwardInLogSpace(pi, A, logB, Transitions(A), logAlpha);
}

Posteriors posteriors(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& logB) {
  const Transitions tr(A);
  Eigen::MatrixXd logAlpha;
  ForwardResult fwd = forwardInLogSpace(pi, A, logB, tr, logAlpha);
  if (!std::isfinite(fwd.logLikelihood)) {
    throw std::domain_error("hmm: the sequence is impossible under the model (log P = -inf)");
  }
  Posteriors p;
  p.fwd = std::move(fwd);
  const Index n = A.rows(), t = logB.cols();
  // Scaled backward variables in log space: log beta_t(i) = log sum_j A(i, j) b_j(o_{t+1})
  // beta_{t+1}(j) - log c_{t+1}, with the same fast path / fallback as the forward pass.
  Eigen::MatrixXd logBeta = Eigen::MatrixXd::Zero(n, t);
  p.xiSum.setZero(n, n);
  Eigen::VectorXd u(n), w(n), back(n);
  for (Index c = t - 2; c >= 0; --c) {
    const double logScale = p.fwd.logScale(c + 1);
    u = logB.col(c + 1) + logBeta.col(c + 1);
    const double m = u.maxCoeff();
    if (!(m > -kInf)) {  // cannot happen after a finite forward pass; keeps the column sane
      logBeta.col(c).setConstant(-kInf);
      continue;
    }
    w = (u.array() - m).exp().matrix();
    back.noalias() = A * w;
    for (Index i = 0; i < n; ++i) {
      const double l = back(i) > kTiny ? std::log(back(i)) + m
                                       : logSumExp(tr.rowTarget, tr.rowLogA,
                                                   tr.rowStart[static_cast<std::size_t>(i)],
                                                   tr.rowStart[static_cast<std::size_t>(i) + 1], u);
      logBeta(i, c) = l - logScale;
    }
    // xi_t(i, j) = alpha_t(i) A(i, j) b_j(o_{t+1}) beta_{t+1}(j) / c_{t+1}, each in [0, 1],
    // exponentiated from its log so no factor over- or underflows on its own.
    for (Index i = 0; i < n; ++i) {
      const double la = logAlpha(i, c);
      if (!(la > -kInf)) continue;
      for (Index e = tr.rowStart[static_cast<std::size_t>(i)];
           e < tr.rowStart[static_cast<std::size_t>(i) + 1]; ++e) {
        const auto k = static_cast<std::size_t>(e);
        const Index j = tr.rowTarget[k];
        p.xiSum(i, j) += std::exp(la + tr.rowLogA[k] + u(j) - logScale);
      }
    }
  }
  p.gamma.setZero(n, t);
  for (Index c = 0; c < t; ++c) {
    const Eigen::VectorXd g = logAlpha.col(c) + logBeta.col(c);
    const double s = logSumExp(g);  // 0 up to rounding; renormalized for safety
    if (std::isfinite(s)) p.gamma.col(c) = (g.array() - s).exp().matrix();
  }
  p.beta = logBeta.array().exp().matrix();
  return p;
}

ViterbiResult viterbi(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& logB) {
  const Index n = pi.size(), t = logB.cols();
  ViterbiResult r;
  if (t == 0) return r;
  const Eigen::MatrixXd logA = logOrMinusInf(A);
  Eigen::VectorXd delta = logOrMinusInf(pi) + logB.col(0);
  Eigen::VectorXd next(n);
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic> psi(n, t);
  psi.col(0).setConstant(-1);
  for (Index c = 1; c < t; ++c) {
    for (Index j = 0; j < n; ++j) {
      Index arg = 0;
      const double best = (delta + logA.col(j)).maxCoeff(&arg);
      next(j) = best + logB(j, c);
      psi(j, c) = static_cast<int>(arg);
    }
    delta.swap(next);
  }
  Index last = 0;
  r.logProbability = delta.maxCoeff(&last);
  r.path.assign(static_cast<std::size_t>(t), 0);
  r.path.back() = static_cast<int>(last);
  for (Index c = t - 1; c > 0; --c) {
    r.path[static_cast<std::size_t>(c - 1)] = psi(r.path[static_cast<std::size_t>(c)], c);
  }
  return r;
}

bool recordIteration(TrainReport& report, int iter, double total, double tolerance, bool& isBest) {
  isBest = iter == 0 || total > report.logLikelihood[static_cast<std::size_t>(report.best)];
  if (isBest) report.best = iter;
  report.logLikelihood.push_back(total);
  if (iter == 0) return false;
  const double previous = report.logLikelihood[report.logLikelihood.size() - 2];
  if (total < previous) {
    report.decreased = true;
    report.largestDecrease = std::max(report.largestDecrease, previous - total);
  }
  if (total - previous < tolerance * std::abs(previous)) {
    report.converged = true;
    return true;
  }
  return false;
}

}  // namespace mimetic::hmm::chain
