// The 2 ms path of marker control (issue 4 targets): one controller update for the default
// robot (24 markers, 18 upper-body joints + base), the damping design (K, then the
// eigen-decomposition), and one balancing step.
#include <benchmark/benchmark.h>

#include <random>

#include <array>

#include "mimetic/control/balancer.hpp"
#include "mimetic/control/external_torque.hpp"
#include "mimetic/control/impedance.hpp"
#include "mimetic/control/marker_controller.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "robots.hpp"

namespace {

using namespace mimetic;

const RobotModel& robot() {
  return test::defaultRobot();
}

Eigen::Matrix3Xd targetsNearHome(const RobotModel& m) {
  KinematicsData kin(m);
  Eigen::VectorXd q = m.home;
  for (int j : m.upperBody) q[j] += 0.1;
  forwardKinematics(m, kin, standingBasePose(m, m.home), q);
  computeMarkerPositions(m, kin);
  return kin.markerPosition;
}

void BM_MarkerController_Update(benchmark::State& state) {
  const RobotModel& m = robot();
  MarkerController c(m, {});
  c.reset(m.home, standingBasePose(m, m.home));
  const Eigen::Matrix3Xd targets = targetsNearHome(m);
  const std::vector<std::uint8_t> visible(m.markers.size(), 1);
  for (auto _ : state) benchmark::DoNotOptimize(c.update(targets, visible, 0.002));
}
BENCHMARK(BM_MarkerController_Update);

void BM_DampingDesign_StiffnessAndEigen(benchmark::State& state) {
  const RobotModel& m = robot();
  MarkerController c(m, {});
  KinematicsData kin(m);
  forwardKinematics(m, kin, c.state().base, c.state().q);
  computeMarkerJacobians(m, kin);
  const std::vector<std::uint8_t> visible(m.markers.size(), 1);
  ControlMatrix K;
  DampingDesigner designer;
  DampingMatrix D;
  for (auto _ : state) {
    markerStiffness(m, kin, c.columns(), visible, K);
    benchmark::DoNotOptimize(designer.design(K, c.inertia(), 0.7, 3.0, D));
  }
}
BENCHMARK(BM_DampingDesign_StiffnessAndEigen);

void BM_Balancer_Update(benchmark::State& state) {
  const RobotModel& m = robot();
  Eigen::VectorXd q = m.home;
  const Eigen::VectorXd qdot = Eigen::VectorXd::Zero(m.nq());
  Balancer b(m, {});
  b.reset(q, standingBasePose(m, q));
  BalanceRequest r;
  r.baseHeight = b.standingHeight() - 0.02;
  for (auto _ : state) benchmark::DoNotOptimize(b.update(q, qdot, r, 0.002));
}
BENCHMARK(BM_Balancer_Update);

// Issue 5: what compliant contact adds per tick: the marker update with both hand springs on
// (to compare with BM_MarkerController_Update), and the external torques from both wrist sensors
// plus the joint impedance of every upper-body joint.
void BM_MarkerController_UpdateWithHandSprings(benchmark::State& state) {
  const RobotModel& m = robot();
  MarkerController c(m, {});
  c.reset(m.home, standingBasePose(m, m.home));
  const Eigen::Matrix3Xd targets = targetsNearHome(m);
  const std::vector<std::uint8_t> visible(m.markers.size(), 1);
  std::array<HandSpringCommand, 2> hands{};
  hands[0] = {0.6, targets.col(m.hands[0].wristMarker) + Eigen::Vector3d(0.1, 0, 0),
              Eigen::Vector3d::Zero(), true};
  hands[1] = {1.0, targets.col(m.hands[1].wristMarker) + Eigen::Vector3d(0.1, 0, 0),
              Eigen::Vector3d::Zero(), true};
  for (auto _ : state) benchmark::DoNotOptimize(c.update(targets, visible, 0.002, hands));
}
BENCHMARK(BM_MarkerController_UpdateWithHandSprings);

void BM_ExternalTorqueAndImpedance(benchmark::State& state) {
  const RobotModel& m = robot();
  ExternalTorqueParams p;
  p.compensateInertia = true;
  ExternalTorqueEstimator e(m, p);
  JointImpedanceController imp(m, m.upperBody);
  const Pose base = standingBasePose(m, m.home);
  std::array<WristWrench, 2> measured{e.gravityLoad(Side::Right, m.home, base),
                                      e.gravityLoad(Side::Left, m.home, base)};
  measured[0].force.x() += 5.0;
  Eigen::VectorXd q = m.home, qdot = Eigen::VectorXd::Zero(m.nq()), tau = qdot, qc = q, qcd = q;
  for (auto _ : state) {
    e.update(measured, qc, base, 0.002, tau);
    benchmark::DoNotOptimize(imp.update(q, qdot, tau, 0.002, qc, qcd));
  }
}
BENCHMARK(BM_ExternalTorqueAndImpedance);

}  // namespace

BENCHMARK_MAIN();
