#include "mimetic/firmware/daemon/partner_arm_reach.hpp"

#include <string>
#include <utility>

namespace mimetic::firmware::daemon {

PartnerArmReach::PartnerArmReach(const mocap::MarkerSet& set, const ArmReachOptions& options)
    : options_(options), armWeight_(set.markers.size(), {0.0, 0.0}) {
  for (int h = 0; h < 2; ++h) {
    const std::string side = h == 0 ? "r_" : "l_";
    for (const auto& [name, w] : {std::pair<const char*, double>{"hand", 1.0},
                                  {"wrist_a", 1.0},
                                  {"wrist_b", 1.0},
                                  {"forearm", 1.0},
                                  {"elbow", 0.5},
                                  {"upper_arm", 0.25}}) {
      const int k = set.index(side + name);
      if (k >= 0) armWeight_[static_cast<std::size_t>(k)][static_cast<std::size_t>(h)] = w;
    }
  }
}

Eigen::Vector3d PartnerArmReach::offset(int k) const noexcept {
  const auto& w = armWeight_[static_cast<std::size_t>(k)];
  return Eigen::Vector3d(w[0] * reach_[0] + w[1] * reach_[1]);
}

void PartnerArmReach::reachTowards(const std::array<Eigen::Vector3d, 2>& heldPalms,
                                   const std::array<bool, 2>& meets,
                                   const std::array<std::optional<Eigen::Vector3d>, 2>& robotPalms,
                                   double dt) {
  std::array<Eigen::Vector3d, 2> step{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (std::size_t h = 0; h < 2; ++h) {
    if (!meets[h] || touched_[h]) continue;
    const Eigen::Vector3d& palm = heldPalms[h];
    double best = options_.reachRange;
    for (const std::optional<Eigen::Vector3d>& r : robotPalms) {
      if (!r) continue;
      const double d = (palm - *r).norm();
      if (d < best && d > 1e-9) {
        best = d;
        // towards touching: the palm centres half the meet distance apart
        step[h] = options_.reachGain * dt * (*r - palm) * (1.0 - 0.5 * options_.meetDistance / d);
      }
    }
    if (best < options_.touchDistance) {
      touched_[h] = true;
      step[h].setZero();
    }
  }
  for (std::size_t h = 0; h < 2; ++h) {
    Eigen::Vector3d& st = step[h];
    if (st.norm() > options_.reachSpeed * dt) st *= options_.reachSpeed * dt / st.norm();
    Eigen::Vector3d& r = reach_[h];
    r += st;
    if (r.norm() > options_.maxReach) r *= options_.maxReach / r.norm();
  }
}

void PartnerArmReach::withdraw(double dt) noexcept {
  const double back = options_.reachSpeed * dt;
  for (Eigen::Vector3d& r : reach_) {
    r = r.norm() > back ? Eigen::Vector3d(r * (1.0 - back / r.norm())) : Eigen::Vector3d::Zero();
  }
}

}  // namespace mimetic::firmware::daemon
