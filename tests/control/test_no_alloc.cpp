// The kinematics and Horn's method allocate nothing after setup: the 2 ms loop may call them.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <new>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "mimetic/control/horn.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

TEST(NoAlloc, GuardDetectsAnAllocation) {
  test::AllocGuard guard;
  auto p = std::make_unique<std::vector<int>>(100);
  EXPECT_GT(guard.allocations(), 0u) << "the detector must see a heap allocation";
}

// The nothrow operator new is replaced along with the throwing one: counted, and (under ASan)
// std::stable_sort's nothrow buffer no longer mixes our allocator with the sanitizer's.
TEST(NoAlloc, GuardCountsNothrowNewAndStableSortWorks) {
  std::vector<int> v(1000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>((i * 7919) % 1000);
  std::size_t counted = 0;
  {
    test::AllocGuard g;
    std::unique_ptr<int> p(new (std::nothrow) int(3));
    counted = g.allocations();
  }
  EXPECT_GE(counted, 1u);
  std::stable_sort(v.begin(), v.end());
  EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
}

TEST(NoAlloc, KinematicsAfterConstructionAllocateNothing) {
  for (const std::string& yaml : {test::miniRobotYaml(), test::defaultRobotYaml()}) {
    const RobotModel m = loadRobot(yaml);
    KinematicsData data(m);
    Eigen::MatrixXd J(6, m.nv());
    std::mt19937 rng(51);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const Pose base = test::randomBasePose(rng);
    test::AllocGuard guard;
    for (int tick = 0; tick < 100; ++tick) {
      forwardKinematics(m, data, base, q);
      computeMarkerJacobians(m, data);
      computeCenterOfMass(m, data, true);
      frameJacobian(m, data, m.hands[0].link, J);
      frameJacobian(m, data, m.hands[1].link, J);
    }
    EXPECT_EQ(guard.allocations(), 0u) << yaml;
  }
}

TEST(NoAlloc, HornAllocatesNothing) {
  std::array<Eigen::Vector3d, 4> a{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 0, 0),
                                   Eigen::Vector3d(0, 0.3, 0), Eigen::Vector3d(0, 0, 0.1)};
  std::array<Eigen::Vector3d, 4> b = a;
  for (auto& x : b) x += Eigen::Vector3d(1, 2, 3);
  const std::array<double, 4> w{1, 1, 1, 1};
  test::AllocGuard guard;
  const HornResult r = absoluteOrientation(a, b, w);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(r.status, HornStatus::Ok);
}

}  // namespace
}  // namespace mimetic
