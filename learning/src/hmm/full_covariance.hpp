#pragma once
// Full-covariance Gaussian emissions: log-densities with missing dimensions marginalized (the
// observed sub-vector under the observed sub-covariance, Lee & Nakamura 2005) and the M-step's
// second moments. Private to mimetic::learning; the diagonal case stays in gaussian_hmm.cpp.

#include <Eigen/Core>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm::full {

/// log b_j(o_t), N x T, for a model with Covariance::Full. Frames sharing an observation pattern
/// share the factorization of their sub-covariances.
Eigen::MatrixXd emissionLogDensities(const GaussianHmm& model, const Sequence& seq);

/// Second moments per state over the fully observed frames: sum_t g_jt (x_t - c)(x_t - c)^T and
/// sum_t g_jt (x_t - c), sum_t g_jt, with c a centre that keeps the subtraction well conditioned.
struct SecondMoments {
  std::vector<Eigen::MatrixXd> outer;  ///< N matrices d x d
  Eigen::MatrixXd first;               ///< d x N
  Eigen::VectorXd weight;              ///< N
  void reset(Eigen::Index d, Eigen::Index n);
  /// Adds the frames of `seq` where every dimension is observed, weighted by gamma (N x T).
  void add(const Sequence& seq, const Eigen::VectorXd& centre, const Eigen::MatrixXd& gamma);
};

/// The covariances of the M-step: outer / w - mean mean^T per state (the mean of the fully
/// observed frames), the diagonal raised to `floor` where below it, then symmetrized and made
/// positive definite (a growing ridge if Cholesky still fails). A state without fully observed
/// weight takes diag(fallbackVariances.col(j)).
std::vector<Eigen::MatrixXd> covarianceMStep(const SecondMoments& m, const Eigen::VectorXd& floor,
                                             const Eigen::MatrixXd& fallbackVariances);

/// Throws std::invalid_argument naming the state when a covariance is not d x d, not finite, not
/// symmetric, not positive definite or its diagonal is not `variances`.
void validateCovariances(const GaussianHmm& model);

}  // namespace mimetic::hmm::full
