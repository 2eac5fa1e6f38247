// One marker-control tick's kinematics on the default robot: FK + the 20 marker Jacobians +
// the COG Jacobian, against the same work done with Orocos KDL in the same binary.
#include <benchmark/benchmark.h>

#include <random>

#include "kdl_compare.hpp"
#include "kdl_oracle.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/control/standing_base.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "robots.hpp"

namespace {

using namespace mimetic;

const RobotModel& defaultRobot() {
  static const RobotModel model = loadRobot(test::defaultRobotYaml());
  return model;
}

void BM_Mimetic_FkMarkerJacobiansCogJacobian(benchmark::State& state) {
  const RobotModel& m = defaultRobot();
  KinematicsData data(m);
  std::mt19937 rng(1);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng);
  const Pose base = test::randomBasePose(rng);
  for (auto _ : state) {
    forwardKinematics(m, data, base, q);
    computeMarkerJacobians(m, data);
    computeCenterOfMass(m, data, true);
    benchmark::DoNotOptimize(data.markerJacobian.data());
    benchmark::DoNotOptimize(data.comJacobian.data());
  }
}
BENCHMARK(BM_Mimetic_FkMarkerJacobiansCogJacobian);

void BM_Mimetic_ForwardKinematicsOnly(benchmark::State& state) {
  const RobotModel& m = defaultRobot();
  KinematicsData data(m);
  std::mt19937 rng(1);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng);
  for (auto _ : state) {
    forwardKinematics(m, data, Pose::identity(), q);
    benchmark::DoNotOptimize(data.linkPose.data());
  }
}
BENCHMARK(BM_Mimetic_ForwardKinematicsOnly);

// The legs' odometry the loop runs every tick of a primitive: FK of the chains to the soles
// and palms, then the base from both soles (sec. 3.2's standing robot).
void BM_StandingBase_Update(benchmark::State& state) {
  const RobotModel& m = defaultRobot();
  const Eigen::VectorXd stance = Eigen::VectorXd::Zero(m.nq());
  StandingBase standing(m, stance);
  std::mt19937 rng(1);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng);
  for (auto _ : state) {
    standing.update(q);
    benchmark::DoNotOptimize(standing.pose().p.data());
  }
}
BENCHMARK(BM_StandingBase_Update);

// KDL has no tree COG Jacobian; the marker work alone (tree FK + tree Jacobian per marker
// link, reference point moved to the marker) is what it costs to replace ours.
void BM_Kdl_FkMarkerJacobians(benchmark::State& state) {
  const RobotModel& m = defaultRobot();
  // KDL only through the plain-data oracle (kdl_oracle.hpp: libkdl's Eigen ABI is not ours).
  test::KdlOracle kdl(m.urdfFile);
  std::mt19937 rng(1);
  kdl.setJoints(test::toKdlJoints(m, kdl, test::randomConfiguration(m, rng)));
  for (auto _ : state) {
    for (const MarkerPoint& mk : m.markers) {
      const std::string& link = m.links[static_cast<std::size_t>(mk.link)].name;
      const auto J = kdl.pointJacobian(link, {mk.offset.x(), mk.offset.y(), mk.offset.z()});
      benchmark::DoNotOptimize(J.data());
    }
  }
}
BENCHMARK(BM_Kdl_FkMarkerJacobians);

}  // namespace

BENCHMARK_MAIN();
