#pragma once
// Which of the partner's hands the robot's hands meet (sec. 4.4, Fig. 8): the positional
// correspondence of eq. 4,
//
//   corr_ij(t) = p_1i(t)^T p_2j(t) - p_1i(1)^T p_2j(1),      i, j in {R, L}
//
// with p_1 the robot's ("self") hands and p_2 the partner's, both in one frame (we use the
// robot's base frame, where sec. 5.2 measures the partner's hands online), and the heuristic
// measures
//
//   chi_1 = int_0^T (corr_RR + corr_LL) dt      (same hands: right-right, left-left)
//   chi_2 = int_0^T (corr_RL + corr_LR) dt      (opposite hands: right-left, left-right)
//
// chi_1 > chi_2 means the same hands correspond (a right-hand high five), else the opposite
// ones (a high ten). Not real-time code.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace mimetic::interaction {

/// The hand-correspondence type of an interaction primitive (its third symbol stream).
enum class Correspondence : std::uint8_t {
  None = 0,      ///< no hand contact expected (e.g. Home Positioning)
  Same = 1,      ///< right-right / left-left (Fig. 8a)
  Opposite = 2,  ///< right-left / left-right (Fig. 8b)
};
inline constexpr int kCorrespondenceSymbols = 3;
const char* toString(Correspondence c) noexcept;

/// Hand positions over one primitive, sampled at a fixed period, one common frame [m]. A
/// non-finite entry (an occluded marker) holds the last finite one (the first finite one
/// before it).
struct HandPaths {
  std::vector<Eigen::Vector3d> selfRight, selfLeft, partnerRight, partnerLeft;
};

struct CorrespondenceScores {
  std::vector<double> rr, ll, rl, lr;  ///< corr_ij(t) per frame (eq. 4) [m^2]
  double chi1 = 0.0;                   ///< same hands [m^2 s]
  double chi2 = 0.0;                   ///< opposite hands [m^2 s]
};

/// eq. 4 and its integrals (trapezoidal rule, sample period `dt` [s]). Throws
/// std::invalid_argument when the four paths differ in length, are empty, a hand has no finite
/// sample at all, or dt is not > 0.
CorrespondenceScores correspondenceScores(const HandPaths& paths, double dt);

/// Same when chi_1 > chi_2, else Opposite (the paper's rule).
Correspondence classify(const CorrespondenceScores& scores) noexcept;

/// Beyond the paper: eq. 4 subtracts the first frame's products, which cancels the hands'
/// lateral offsets, so for motions whose hands move mostly up and forward (a high ten) chi_1
/// and chi_2 differ little: on 20 random pairs of synthetic people the paper's rule gets the
/// high ten right in 16 (tests/learning/test_hand_correspondence.cpp). The closest approach of
/// each hand pair decides robustly: the pair that comes nearest is the contact pair.
struct ClosestApproach {
  double rr = 0.0, ll = 0.0, rl = 0.0, lr = 0.0;  ///< min over t of the pair's distance [m]
};
ClosestApproach closestApproach(const HandPaths& paths);
/// None when no pair comes within `range` [m]; Same when the nearest pair is right-right or
/// left-left; else Opposite. Throws as correspondenceScores.
Correspondence correspondenceType(const HandPaths& paths, double range = 0.25);

}  // namespace mimetic::interaction
