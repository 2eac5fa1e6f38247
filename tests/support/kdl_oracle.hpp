#pragma once
// Orocos KDL as a kinematics oracle for tests and benchmarks, behind a plain-data interface:
// only std::string, std::vector<double>, std::array<double, N> and spans of doubles cross it,
// never an Eigen or KDL type. kdl_oracle.cpp is the one translation unit that includes KDL.
//
// Why the wall: Debian's liborocos-kdl is compiled for baseline x86-64, where Eigen aligns to
// 16 bytes (EIGEN_MAX_ALIGN_BYTES 16, storage from plain malloc/free), and KDL's headers hold
// Eigen objects whose storage libkdl allocates (KDL::Jacobian::data, KDL::JntArray::data). Our
// release build (-march=native, AVX-512) assumes 64 bytes (handmade aligned malloc/free), so an
// Eigen expression compiled there on KDL's storage does aligned 64-byte loads from 16-byte-aligned
// memory (SIGSEGV), and storage may be freed by the other side's allocator. kdl_oracle.cpp is
// compiled with libkdl's Eigen alignment into its own shared library with hidden symbols
// (tests/CMakeLists.txt, mimetic_kdl_oracle), so its Eigen code agrees with libkdl's and is never
// merged with the differently configured instantiations of the rest of the program.
#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#if defined(MIMETIC_KDL_ORACLE_BUILD)
#define MIMETIC_KDL_ORACLE_API __attribute__((visibility("default")))
#else
#define MIMETIC_KDL_ORACLE_API
#endif

namespace mimetic::test {

/// A frame in KDL's root (base link) frame.
struct KdlFrame {
  std::array<double, 9> R{};  ///< rotation, row-major
  std::array<double, 3> p{};  ///< origin [m]
};

/// The KDL tree of one URDF (built from urdfdom's model, as kdl_parser does it: Debian ships
/// no kdl_parser) with TreeFkSolverPos_recursive and TreeJntToJacSolver.
class MIMETIC_KDL_ORACLE_API KdlOracle {
 public:
  explicit KdlOracle(const std::string& urdfPath);
  ~KdlOracle();
  KdlOracle(const KdlOracle&) = delete;
  KdlOracle& operator=(const KdlOracle&) = delete;

  /// Number of KDL joints (movable URDF joints, mimic joints included).
  unsigned joints() const;
  /// KDL's q_nr of a movable joint; throws std::out_of_range for an unknown name.
  unsigned jointIndex(const std::string& jointName) const;

  /// Sets the joint values (KDL order, joints() of them) used by the calls below.
  void setJoints(const std::vector<double>& q);

  /// Pose of a segment (URDF link) in the root frame; throws std::runtime_error on failure.
  KdlFrame pose(const std::string& segment);

  /// 6 x joints() Jacobian of a segment, column-major, rows (v, w) in the root frame, reference
  /// point at the segment origin. The span points into the oracle and stays valid until the next
  /// call; throws std::runtime_error on failure.
  std::span<const double> jacobian(const std::string& segment);

  /// The same with the reference point at `offset` (segment frame) from the segment origin: the
  /// Jacobian of a point fixed on the segment (FK, Jacobian, changeRefPoint).
  std::span<const double> pointJacobian(const std::string& segment,
                                        const std::array<double, 3>& offset);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mimetic::test
