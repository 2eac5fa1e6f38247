#pragma once
// Position-based joint impedance with bounded stiffness torque (sec. 5.1): the marker controller's
// q is the virtual equilibrium, q_c is what the joints are commanded, and
//   (eq. 6)  M_I ddq_dd + D_I(dq) dq_d + tau_k(dq) = tau_ext
// Sign: the paper names the deviation dq = q - q_c; integrated literally with that dq, eq. 6 would
// move the commanded joint against the external torque and press harder into a contact. The
// impedance a person feels yields along the torque, so eq. 6 is integrated for dq = q_c - q
// (the same equation for the deviation of q_c from q, measured the other way).
//   (eq. 7)  tau_k,i = tau_i,max tanh(s_i,0 dq_i / tau_i,max)
//   (eq. 8)  D_I = diag(2 xi_I sqrt(m_i s_i(dq_i))),  s_i = d tau_k,i / d dq_i (or the secant)
// so a contact force deflects the arm by at most what tau_max allows against it, and the
// stiffness (hence the force a person feels) never grows beyond tau_max. Beyond the paper:
// |dq| and the commanded joint rates are bounded by configuration, and a non-finite external
// torque is rejected.
//
// Lifecycle: construct (configure; allocates), reset (activate at rest), update (real-time:
// noexcept, allocation-free, returns a status).

#include <cstdint>
#include <vector>

#include "mimetic/control/control_types.hpp"
#include "mimetic/control/robot_model.hpp"

namespace mimetic {

/// The bounded spring of eq. 7 at one deviation.
struct BoundedSpring {
  double torque = 0.0;  ///< tau_k(dq) [Nm]
  double local = 0.0;   ///< s(dq) = d tau_k / d dq [Nm/rad], s0 at 0, -> 0 for large dq
  double secant = 0.0;  ///< tau_k(dq) / dq [Nm/rad], s0 at 0
};
BoundedSpring boundedSpring(double s0, double tauMax, double dq) noexcept;

enum class ImpedanceStatus : std::uint8_t {
  Ok,
  DeviationLimited,  ///< |q - q_c| reached max_deviation_rad on a joint
  VelocityLimited,   ///< a commanded rate reached its bound
  BadTorque,         ///< tau_ext was not finite: ignored this tick (treated as zero)
};
const char* toString(ImpedanceStatus s) noexcept;

class JointImpedanceController {
 public:
  /// Configure for `joints` (coordinate indices, e.g. model.upperBody), with the model's
  /// ImpedanceConfig (defaults where it has none). Throws std::invalid_argument if there are
  /// more than kMaxControlDofs joints or an index is out of range.
  JointImpedanceController(const RobotModel& model, std::vector<int> joints);

  /// Activate: no deviation, at rest.
  void reset() noexcept;

  /// One step over dt [s]: `q`, `qdot` the virtual equilibrium and its rate (all nq
  /// coordinates), `tauExt` the external joint torques (nq, only `joints` read) [Nm]. Writes
  /// q_c (and its rate) for `joints` into `qc`, `qcdot` (nq; others copied from q). Real-time
  /// safe.
  ImpedanceStatus update(const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qdot,
                         const Eigen::Ref<const Eigen::VectorXd>& tauExt, double dt,
                         Eigen::Ref<Eigen::VectorXd> qc,
                         Eigen::Ref<Eigen::VectorXd> qcdot) noexcept;

  /// dq = q_c - q per controlled joint (see the sign note above), its rate, the last stiffness
  /// torque and damping.
  const ControlVector& deviation() const noexcept { return dq_; }
  const ControlVector& deviationRate() const noexcept { return dqd_; }
  const ControlVector& stiffnessTorque() const noexcept { return tauK_; }
  const ControlVector& damping() const noexcept { return damping_; }
  const std::vector<int>& joints() const noexcept { return joints_; }

 private:
  const RobotModel& model_;
  std::vector<int> joints_;
  std::vector<JointImpedance> gains_;
  std::vector<double> velocityLimit_;
  ImpedanceConfig config_;
  ControlVector dq_, dqd_, tauK_, damping_;
};

}  // namespace mimetic
