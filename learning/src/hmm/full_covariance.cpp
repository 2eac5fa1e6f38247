#include "full_covariance.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mimetic::hmm::full {
namespace {

using Index = Eigen::Index;
const double kLog2Pi = std::log(2.0 * std::numbers::pi);

bool fullyObserved(const Sequence& seq, Index c) {
  if (seq.mask.empty()) return true;
  const auto d = static_cast<std::size_t>(seq.dims());
  const std::uint8_t* m = &seq.mask[static_cast<std::size_t>(c) * d];
  for (std::size_t k = 0; k < d; ++k) {
    if (m[k] == 0) return false;
  }
  return true;
}

/// Observed dimensions of frame c.
std::vector<Index> observedDims(const Sequence& seq, Index c) {
  std::vector<Index> dims;
  for (Index k = 0; k < seq.dims(); ++k) {
    if (seq.observed(static_cast<int>(k), static_cast<int>(c))) dims.push_back(k);
  }
  return dims;
}

/// -1/2 [d log 2 pi + log det S + (x - mu)^T S^-1 (x - mu)] for the columns of x (d x m).
void addLogDensities(const Eigen::MatrixXd& cov, const Eigen::VectorXd& mean,
                     const Eigen::MatrixXd& x, Eigen::Ref<Eigen::RowVectorXd> out) {
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  const Eigen::MatrixXd z = llt.matrixL().solve(x.colwise() - mean);
  const double logDet = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  out = -0.5 *
        (z.colwise().squaredNorm().array() + (static_cast<double>(cov.rows()) * kLog2Pi + logDet));
}

}  // namespace

Eigen::MatrixXd emissionLogDensities(const GaussianHmm& model, const Sequence& seq) {
  const Index n = model.states(), t = seq.frames();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, t);
  // Group the frames by observation pattern; the complete pattern is the common case.
  std::map<std::vector<Index>, std::vector<Index>> groups;
  for (Index c = 0; c < t; ++c) {
    if (fullyObserved(seq, c)) {
      groups[{}].push_back(c);  // key {} stands for "all dimensions"
    } else {
      std::vector<Index> dims = observedDims(seq, c);
      if (!dims.empty()) groups[std::move(dims)].push_back(c);  // nothing observed: log b = 0
    }
  }
  for (const auto& [pattern, frames] : groups) {
    const bool all = pattern.empty();
    const Index m = static_cast<Index>(frames.size());
    const Index k = all ? model.dims() : static_cast<Index>(pattern.size());
    Eigen::MatrixXd x(k, m);
    for (Index f = 0; f < m; ++f) {
      const auto col = seq.values.col(frames[static_cast<std::size_t>(f)]);
      x.col(f) = all ? Eigen::VectorXd(col) : Eigen::VectorXd(col(pattern));
    }
    Eigen::RowVectorXd row(m);
    for (Index j = 0; j < n; ++j) {
      const Eigen::MatrixXd& cov = model.covariances[static_cast<std::size_t>(j)];
      if (all) {
        addLogDensities(cov, model.means.col(j), x, row);
      } else {
        // Marginalizing a Gaussian keeps the observed sub-vector and sub-covariance.
        addLogDensities(cov(pattern, pattern), model.means.col(j)(pattern), x, row);
      }
      for (Index f = 0; f < m; ++f) out(j, frames[static_cast<std::size_t>(f)]) = row(f);
    }
  }
  return out;
}

void SecondMoments::reset(Index d, Index n) {
  outer.assign(static_cast<std::size_t>(n), Eigen::MatrixXd::Zero(d, d));
  first.setZero(d, n);
  weight.setZero(n);
}

void SecondMoments::add(const Sequence& seq, const Eigen::VectorXd& centre,
                        const Eigen::MatrixXd& gamma) {
  std::vector<Index> frames;
  for (Index c = 0; c < seq.frames(); ++c) {
    if (fullyObserved(seq, c)) frames.push_back(c);
  }
  if (frames.empty()) return;
  const Eigen::MatrixXd x = seq.values(Eigen::all, frames).colwise() - centre;
  const Eigen::MatrixXd g = gamma(Eigen::all, frames);  // N x m
  for (Index j = 0; j < g.rows(); ++j) {
    const Eigen::MatrixXd xw = x * g.row(j).asDiagonal();
    outer[static_cast<std::size_t>(j)].noalias() += xw * x.transpose();
    first.col(j) += xw.rowwise().sum();
    weight(j) += g.row(j).sum();
  }
}

std::vector<Eigen::MatrixXd> covarianceMStep(const SecondMoments& m, const Eigen::VectorXd& floor,
                                             const Eigen::MatrixXd& fallbackVariances) {
  const Index n = m.weight.size(), d = m.first.rows();
  std::vector<Eigen::MatrixXd> cov(static_cast<std::size_t>(n));
  for (Index j = 0; j < n; ++j) {
    Eigen::MatrixXd& s = cov[static_cast<std::size_t>(j)];
    const double w = m.weight(j);
    if (!(w > 1e-300)) {
      s = fallbackVariances.col(j).cwiseMax(floor).asDiagonal();
      continue;
    }
    const Eigen::VectorXd mu = m.first.col(j) / w;
    s = m.outer[static_cast<std::size_t>(j)] / w - mu * mu.transpose();
    s = 0.5 * (s + s.transpose()).eval();
    for (Index k = 0; k < d; ++k) s(k, k) = std::max(s(k, k), floor(k));
    // A covariance from fewer frames than dimensions is singular: the floor on the diagonal
    // alone may not make it definite; a ridge proportional to the floor does.
    for (double ridge = 1.0; Eigen::LLT<Eigen::MatrixXd>(s).info() != Eigen::Success;
         ridge *= 2.0) {
      s.diagonal() += ridge * floor;
    }
  }
  return cov;
}

void validateCovariances(const GaussianHmm& model) {
  const Index n = model.states(), d = model.dims();
  auto fail = [](Index j, const std::string& what) {
    throw std::invalid_argument("hmm: covariance of state " + std::to_string(j) + " " + what);
  };
  if (static_cast<Index>(model.covariances.size()) != n) {
    throw std::invalid_argument("hmm: a full-covariance model needs one covariance per state (" +
                                std::to_string(n) + "), it has " +
                                std::to_string(model.covariances.size()));
  }
  for (Index j = 0; j < n; ++j) {
    const Eigen::MatrixXd& s = model.covariances[static_cast<std::size_t>(j)];
    if (s.rows() != d || s.cols() != d) fail(j, "is not d x d");
    if (!s.allFinite()) fail(j, "is not finite");
    const double scale = s.cwiseAbs().maxCoeff();
    if ((s - s.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) fail(j, "is not symmetric");
    if (Eigen::LLT<Eigen::MatrixXd>(s).info() != Eigen::Success) {
      fail(j, "is not positive definite");
    }
    if (s.diagonal() != model.variances.col(j)) fail(j, "has a diagonal other than `variances`");
  }
}

}  // namespace mimetic::hmm::full
