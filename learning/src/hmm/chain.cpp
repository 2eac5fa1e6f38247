#include "chain.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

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

ForwardResult forward(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& logB) {
  const Index n = pi.size(), t = logB.cols();
  ForwardResult r;
  r.alpha.setZero(n, t);
  r.logScale.setZero(t);
  const Eigen::MatrixXd at = A.transpose();
  Eigen::VectorXd b(n);
  for (Index c = 0; c < t; ++c) {
    // b_j(o_t) / exp(m_t) with m_t = max_j log b_j(o_t): the largest is 1, none overflows.
    const double m = logB.col(c).maxCoeff();
    b = (logB.col(c).array() - m).exp().matrix();
    if (c == 0) {
      r.alpha.col(0) = pi.cwiseProduct(b);
    } else {
      r.alpha.col(c).noalias() = at * r.alpha.col(c - 1);
      r.alpha.col(c).array() *= b.array();
    }
    const double scale = r.alpha.col(c).sum();  // (Rabiner eq. 91)
    if (!(scale > 0.0) || !std::isfinite(m)) {
      r.logScale(c) = -kInf;
      r.logLikelihood = -kInf;
      return r;
    }
    r.alpha.col(c) /= scale;
    r.logScale(c) = std::log(scale) + m;
  }
  r.logLikelihood = r.logScale.sum();  // (eq. 5) log P(O|λ) = sum_t log c_t
  return r;
}

Posteriors posteriors(const Eigen::MatrixXd& A, const Eigen::MatrixXd& logB, ForwardResult fwd) {
  if (!std::isfinite(fwd.logLikelihood)) {
    throw std::domain_error("hmm: the sequence is impossible under the model (log P = -inf)");
  }
  Posteriors p;
  p.fwd = std::move(fwd);
  const Index n = A.rows(), t = logB.cols();
  p.beta.setOnes(n, t);
  p.xiSum.setZero(n, n);
  Eigen::VectorXd bb(n);
  for (Index c = t - 2; c >= 0; --c) {
    // b_j(o_{t+1}) beta_{t+1}(j) / c_{t+1}, with the scale of the forward pass.
    bb = ((logB.col(c + 1).array() - p.fwd.logScale(c + 1)).exp() * p.beta.col(c + 1).array())
             .matrix();
    p.beta.col(c).noalias() = A * bb;
    p.xiSum.noalias() += (p.fwd.alpha.col(c) * bb.transpose()).cwiseProduct(A);
  }
  p.gamma = p.fwd.alpha.cwiseProduct(p.beta);
  for (Index c = 0; c < t; ++c) {
    const double s = p.gamma.col(c).sum();
    if (s > 0.0) p.gamma.col(c) /= s;  // 1 up to rounding; renormalized for safety
  }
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

}  // namespace mimetic::hmm::chain
