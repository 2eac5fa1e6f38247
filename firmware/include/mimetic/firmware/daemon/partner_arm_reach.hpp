#pragma once
// The simulated partner's arms reaching for the robot's hands while it holds its own out
// (SimulatedPartner, simulation.hpp): a person meets a hand where it is. Each meeting arm moves
// its palm towards touching the nearest robot palm that is reaching out, first order and
// bounded in speed and in how far from the held pose; once its palm has touched, that arm's
// reach ends for the hold. Out of the hold the arms go back into the performance. The arm alone
// moves: the hand and forearm markers all of the reach, the elbow half, the upper arm a quarter.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::firmware::daemon {

struct ArmReachOptions {
  double reachRange = 0.35;      ///< [m] robot palms farther than this are not reached for
  double reachSpeed = 0.15;      ///< [m/s] bound on the palm's reach speed (and going back)
  double reachGain = 2.0;        ///< [1/s] first order towards touching
  double maxReach = 0.25;        ///< [m] from the held pose
  double meetDistance = 0.07;    ///< [m] the reach aims at palm centres half this apart
  double touchDistance = 0.045;  ///< [m] palm centres this close have touched (reach ends)
};

class PartnerArmReach {
 public:
  /// The arm markers of `set` (r_/l_ hand, wrist_a, wrist_b, forearm, elbow, upper_arm; those
  /// it lacks are not moved).
  PartnerArmReach(const mocap::MarkerSet& set, const ArmReachOptions& options);

  /// How far the arms' reach moves marker k [m].
  Eigen::Vector3d offset(int k) const noexcept;
  /// A new hold: no palm has touched yet.
  void beginHold() noexcept { touched_ = {false, false}; }
  /// One period `dt` of the hold: arm h (0 right, 1 left) reaches when meets[h], from its held
  /// palm heldPalms[h] (its reach included), towards the nearest of the robot palms given (those
  /// reaching out).
  void reachTowards(const std::array<Eigen::Vector3d, 2>& heldPalms,
                    const std::array<bool, 2>& meets,
                    const std::array<std::optional<Eigen::Vector3d>, 2>& robotPalms, double dt);
  /// One period `dt` out of the hold: the arms back into the performance at reachSpeed.
  void withdraw(double dt) noexcept;
  /// No reach at all from now on (a short-cut blends the reached pose into the next
  /// performance instead).
  void release() noexcept { reach_ = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}; }

  bool touched(int arm) const noexcept { return touched_[static_cast<std::size_t>(arm)]; }
  const Eigen::Vector3d& reach(int arm) const noexcept {
    return reach_[static_cast<std::size_t>(arm)];
  }

 private:
  ArmReachOptions options_;
  std::array<Eigen::Vector3d, 2> reach_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::vector<std::array<double, 2>> armWeight_;  // [marker][arm]: how much of the reach
  std::array<bool, 2> touched_{false, false};     // this hold
};

}  // namespace mimetic::firmware::daemon
