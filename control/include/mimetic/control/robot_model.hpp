#pragma once
// The immutable robot model: the kinematic tree, masses, limits, markers, hands and the
// settings the controllers need. Built once by the loader (mimetic::model_loader) or by a test;
// every algorithm takes `const RobotModel&` plus a workspace sized from it (Pinocchio's
// Model/Data split), so nothing on the 2 ms path allocates.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mimetic/control/se3.hpp"

namespace mimetic {

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

/// One link and the joint that attaches it to its parent (the root link has none).
/// Links are stored in topological order: parent index < own index.
struct Link {
  std::string name;
  int parent = -1;        ///< index of the parent link; -1 for the root (the base h_b)
  std::string jointName;  ///< joint from the parent; empty for the root
  JointType jointType = JointType::Fixed;
  Pose origin;  ///< joint frame in the parent link frame (URDF <origin>)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit joint axis in the joint frame
  int coordinate = -1;      ///< index into q driving this joint; -1 if fixed
  double multiplier = 1.0;  ///< joint value = multiplier * q[coordinate] + offset
  double offset = 0.0;      ///< (mimic joints: URDF <mimic>; others 1 and 0) [rad or m]
  double mass = 0.0;        ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass in the link frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the COM, link axes [kg m^2]
};

/// One independent coordinate q_j: a movable joint that is not a mimic joint.
struct Coordinate {
  std::string name;  ///< the joint's name
  int link = -1;     ///< link whose parent joint this is
  JointType type = JointType::Revolute;
  double lower = 0.0;  ///< position limits [rad or m]; +-inf for continuous joints
  double upper = 0.0;
  double velocity = 0.0;  ///< velocity limit [rad/s or m/s]
  double effort = 0.0;    ///< effort limit [Nm or N]
};

/// A marker point r_i(q, h_b) on the robot and the stiffness k_i of its spring (eq. 3).
struct MarkerPoint {
  std::string name;
  int link = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< in the link frame [m]
  double stiffness = 1000.0;                         ///< k_i [N/m]
};

/// A hand: the frame of J_h,k (sec. 5.2) and its wrist force/torque sensor (sec. 5.1).
struct Hand {
  int link = -1;  ///< hand frame (palm centre); hinge point of the hand spring
  /// Markers "connected to the hand" (the set H of sec. 5.2): their springs are summed into the
  /// wrench about the hinge point that the hand spring takes over during contact.
  std::vector<int> handMarkers;
  int wristMarker = -1;           ///< index into markers; contact distance is measured here
  int sensorLink = -1;            ///< F/T sensor frame; wrenches are measured in it
  double massBeyondSensor = 0.0;  ///< [kg]
  Eigen::Vector3d cogBeyondSensor = Eigen::Vector3d::Zero();  ///< in the sensor frame [m]
};

struct Leg {
  std::vector<int> coordinates;  ///< hip to ankle
  int soleLink = -1;
};

struct JointGroup {
  std::string name;
  std::vector<int> coordinates;
};

/// Diagonal constant inertia M of the simulated dynamics (eq. 2, sec. 6.1). With a bandwidth,
/// the marker controller sets M_ii = K_ii / bandwidth^2 (K at home, all markers visible), so
/// every coordinate follows its springs equally fast; the values below are then lower bounds.
struct SimulatedInertia {
  Eigen::VectorXd joint;     ///< per coordinate [kg m^2 or kg]; indexed like q
  double baseLinear = 20.0;  ///< [kg]
  double baseAngular = 3.0;  ///< [kg m^2]
  double bandwidth = 0.0;    ///< [rad/s]; 0: use the values as they are
};

/// Joint impedance of sec. 5.1 (eqs. 6-8), per coordinate.
struct JointImpedance {
  double stiffness = 100.0;  ///< s_i,0 [Nm/rad], stiffness at the free equilibrium
  double maxTorque = 10.0;   ///< tau_i,max [Nm], the bound of the stiffness torque (eq. 7)
  double inertia = 1.0;      ///< m_i [Nm s^2/rad] (M_I = diag(m_i))
};

enum class ImpedanceDamping {
  Local,   ///< eq. 8 with the local stiffness d tau_k / d dq: vanishes for large deviations
  Secant,  ///< the paper's alternative tau_k(dq) / dq: stays positive
};

struct ImpedanceConfig {
  std::vector<JointImpedance> joint;  ///< indexed like q
  double dampingRatio = 0.7;          ///< xi_I
  ImpedanceDamping damping = ImpedanceDamping::Local;
  double maxDeviation = 0.5;        ///< [rad] bound on |q - q_c| per joint
  double velocityLimitScale = 1.0;  ///< commanded q_c rates within this fraction of the URDF's
};

enum class Side { Right = 0, Left = 1 };

struct RobotModel {
  std::string name;
  std::string sourceFile;               ///< the YAML (or URDF) it was built from, for messages
  std::string urdfFile;                 ///< the URDF of the kinematic tree
  std::vector<Link> links;              ///< topological order; links[0] is the base
  std::vector<Coordinate> coordinates;  ///< q, in link order
  std::vector<MarkerPoint> markers;
  std::vector<JointGroup> groups;
  std::vector<int> controlled;            ///< coordinates commanded by the firmware
  std::vector<int> upperBody;             ///< coordinates driven by marker control (sec. 3.1)
  std::array<Leg, 2> legs;                ///< indexed by Side
  std::array<Hand, 2> hands;              ///< indexed by Side
  double jointLimitSafetyDistance = 0.1;  ///< delta of sec. 3.1 [rad]
  Eigen::VectorXd home;                   ///< home posture, indexed like q (knees bent) [rad]
  SimulatedInertia inertia;
  ImpedanceConfig impedance;
  double totalMass = 0.0;  ///< [kg]

  int nq() const noexcept { return static_cast<int>(coordinates.size()); }
  /// Columns of a Jacobian: q first, then the base body twist (v, w) (eq. 2 ordering).
  int nv() const noexcept { return nq() + 6; }
  /// True for a movable joint that follows another coordinate (URDF <mimic>).
  bool isMimic(const Link& link) const noexcept {
    return link.coordinate >= 0 &&
           coordinates[static_cast<std::size_t>(link.coordinate)].name != link.jointName;
  }
  /// `home` where it is given for every coordinate, else all zeros (a model built in code).
  /// Allocates: for configuration, not for the 2 ms path.
  Eigen::VectorXd homePosture() const {
    return home.size() == nq() ? home : Eigen::VectorXd(Eigen::VectorXd::Zero(nq()));
  }
  int linkIndex(const std::string& name) const noexcept;
  int coordinateIndex(const std::string& name) const noexcept;
  int markerIndex(const std::string& name) const noexcept;
  const JointGroup* group(const std::string& name) const noexcept;
};

}  // namespace mimetic
