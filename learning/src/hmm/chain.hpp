#pragma once
// The Markov-chain half of every HMM in the library, shared by the Gaussian and the discrete
// emissions: given pi, A and the emission log-densities log b_j(o_t) (N x T), the scaled forward
// and backward passes and Viterbi (Rabiner 1989, sec. III). Private to mimetic::learning.

#include <Eigen/Core>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm::chain {

/// Scaled forward pass; stops with log-likelihood -inf at the first impossible frame.
ForwardResult forward(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& logB);

/// Forward-backward from the forward pass `fwd` over the same logB: fills beta, gamma, xiSum.
/// Throws std::domain_error when the sequence is impossible (fwd.logLikelihood = -inf).
Posteriors posteriors(const Eigen::MatrixXd& A, const Eigen::MatrixXd& logB, ForwardResult fwd);

/// Viterbi in log space.
ViterbiResult viterbi(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& logB);

/// The M-step of A (and of any row-stochastic matrix under a topology mask): `counts`
/// normalized over the allowed entries of each row, exactly 0 outside them; a row with no mass
/// keeps `fallback`'s row.
Eigen::MatrixXd normalizeRows(const Eigen::MatrixXd& counts,
                              const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& allowed,
                              const Eigen::MatrixXd& fallback);

/// log(p) elementwise, -inf where p <= 0.
Eigen::MatrixXd logOrMinusInf(const Eigen::MatrixXd& p);

}  // namespace mimetic::hmm::chain
