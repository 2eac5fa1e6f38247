#pragma once
// The Markov-chain half of every HMM in the library, shared by the Gaussian and the discrete
// emissions: given pi, A and the emission log-densities log b_j(o_t) (N x T), the scaled forward
// and backward passes and Viterbi (Rabiner 1989, sec. III). Private to mimetic::learning.
// The forward and backward variables are carried in log space (linear products where they are
// exact, log-sum-exp where a sum underflows): a path that falls far behind (thousands of nats on
// well-separated Gaussians) and later wins is kept, which linear scaled variables cannot do.

#include <Eigen/Core>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"

namespace mimetic::hmm::chain {

/// Scaled forward pass (in log space; `alpha` is its exponential); stops with log-likelihood
/// -inf at the first impossible frame.
ForwardResult forward(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& logB);

/// Forward-backward in log space over logB: fills fwd, beta, gamma, xiSum. Throws
/// std::domain_error when the sequence is impossible (log P = -inf).
Posteriors posteriors(const Eigen::VectorXd& pi, const Eigen::MatrixXd& A,
                      const Eigen::MatrixXd& logB);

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

/// The bookkeeping of one Baum-Welch iteration, shared by both emission kinds: records the
/// E-step's summed log-likelihood `total` of iteration `iter` in `report` (the best iteration,
/// a decrease and its size, convergence at the relative gain `tolerance`). `isBest` says whether
/// the current model is the best seen (the caller keeps it: a step that loses must never be what
/// is returned). Returns true when EM has converged and must stop.
bool recordIteration(TrainReport& report, int iter, double total, double tolerance, bool& isBest);

}  // namespace mimetic::hmm::chain
