#pragma once
// Hardware-limit repellent torque (sec. 3.1): a Hunt-Crossley contact with shape parameter 1,
// active inside the safety distance delta of a limit:
//   tau_l = -k_l (q - q_M) - d_l |q - q_M| qdot   for q > q_M = q_max - delta
//   tau_l =  k_l (q_m - q) - d_l |q - q_m| qdot   for q < q_m = q_min + delta   (sign as eq.)
//   0 otherwise,  with d_l = 3/2 zeta k_l (Hunt & Crossley 1975, Marhefka & Orin 1999).
// Both the spring and the damping term vanish at the activation points, so tau_l is
// continuous in q — unlike a damper switched on at the boundary. Real-time safe.

#include <algorithm>

namespace mimetic {

struct JointLimitRepulsion {
  double lower = 0.0;      ///< q_min [rad]
  double upper = 0.0;      ///< q_max [rad]
  double delta = 0.1;      ///< safety distance [rad]
  double stiffness = 0.0;  ///< k_l [Nm/rad]
  double zeta = 0.7;       ///< damping factor of d_l = 3/2 zeta k_l

  /// Repellent torque at position q [rad] and velocity qdot [rad/s].
  double torque(double q, double qdot) const noexcept {
    const double qM = upper - delta;
    const double qm = lower + delta;
    const double dl = 1.5 * zeta * stiffness;
    if (q > qM) {
      const double x = q - qM;
      return -stiffness * x - dl * x * qdot;
    }
    if (q < qm) {
      const double x = qm - q;
      return stiffness * x - dl * x * qdot;
    }
    return 0.0;
  }

  /// The local stiffness -d tau_l/dq = k_l + d_l qdot_in (qdot_in the rate into the limit;
  /// moving out, only k_l is taken, so it never softens) and damping -d tau_l/d qdot = d_l x at
  /// (q, qdot), zero outside the zone: for a linearly implicit step. k_l is many times the
  /// marker stiffness (25 K_ii), so with M_ii = K_ii / w^2 the explicit step rings at the
  /// Nyquist rate inside the zone (measured: wrists flipping between their velocity bounds
  /// each tick while the hand spring pressed them into a limit).
  struct Local {
    double stiffness = 0.0;  ///< [Nm/rad]
    double damping = 0.0;    ///< [Nms/rad]
  };
  Local local(double q, double qdot) const noexcept {
    const double dl = 1.5 * zeta * stiffness;
    if (q > upper - delta) return {stiffness + dl * std::max(0.0, qdot), dl * (q - upper + delta)};
    if (q < lower + delta) return {stiffness + dl * std::max(0.0, -qdot), dl * (lower + delta - q)};
    return {};
  }
};

}  // namespace mimetic
