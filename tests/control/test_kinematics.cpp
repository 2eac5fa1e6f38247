// Every Jacobian matches central finite differences of the forward kinematics, for joint
// columns (incl. prismatic, continuous and mimic joints) and for the base body twist (eq. 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

#include "mimetic/control/kinematics.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

constexpr double kStep = 1e-6;
constexpr double kTol = 1e-7;  // central differences: O(step^2) truncation + O(eps/step) noise

// Perturbation of generalized coordinate k (q first, then the base body twist).
struct Perturbed {
  Pose base;
  Eigen::VectorXd q;
};
Perturbed perturb(const RobotModel& m, const Pose& base, const Eigen::VectorXd& q, int k,
                  double e) {
  Perturbed p{base, q};
  if (k < m.nq()) {
    p.q[k] += e;
  } else {
    Vector6d xi = Vector6d::Zero();
    xi[k - m.nq()] = e;
    p.base = base * expSE3(xi);
  }
  return p;
}

class KinematicsFd : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const std::string path =
        GetParam() == "mini" ? test::miniRobotYaml() : test::defaultRobotYaml();
    model_ = std::make_unique<RobotModel>(loadRobot(path));
  }
  std::unique_ptr<RobotModel> model_;
};

TEST_P(KinematicsFd, MarkerJacobiansMatchFiniteDifferences) {
  const RobotModel& m = *model_;
  KinematicsData data(m), plus(m), minus(m);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Pose base = test::randomBasePose(rng);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    forwardKinematics(m, data, base, q);
    computeMarkerJacobians(m, data);
    for (int k = 0; k < m.nv(); ++k) {
      const Perturbed a = perturb(m, base, q, k, kStep);
      const Perturbed b = perturb(m, base, q, k, -kStep);
      forwardKinematics(m, plus, a.base, a.q);
      computeMarkerPositions(m, plus);
      forwardKinematics(m, minus, b.base, b.q);
      computeMarkerPositions(m, minus);
      for (std::size_t i = 0; i < m.markers.size(); ++i) {
        const auto c = static_cast<Eigen::Index>(i);
        const Eigen::Vector3d fd =
            (plus.markerPosition.col(c) - minus.markerPosition.col(c)) / (2 * kStep);
        const Eigen::Vector3d an = data.markerJacobian.block<3, 1>(3 * c, k);
        EXPECT_LT((fd - an).norm(), kTol) << "marker " << m.markers[i].name << " column " << k;
      }
    }
  }
}

TEST_P(KinematicsFd, FrameJacobiansMatchFiniteDifferences) {
  const RobotModel& m = *model_;
  KinematicsData data(m), plus(m), minus(m);
  Eigen::MatrixXd J(6, m.nv());
  std::mt19937 rng(12);
  const int frames[] = {m.hands[0].link, m.hands[1].link, m.hands[0].sensorLink, m.legs[0].soleLink,
                        static_cast<int>(m.links.size()) - 1};
  for (int trial = 0; trial < 5; ++trial) {
    const Pose base = test::randomBasePose(rng);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    forwardKinematics(m, data, base, q);
    for (int link : frames) {
      frameJacobian(m, data, link, J);
      for (int k = 0; k < m.nv(); ++k) {
        const Perturbed a = perturb(m, base, q, k, kStep);
        const Perturbed b = perturb(m, base, q, k, -kStep);
        forwardKinematics(m, plus, a.base, a.q);
        forwardKinematics(m, minus, b.base, b.q);
        const Pose& pp = plus.linkPose[static_cast<std::size_t>(link)];
        const Pose& pm = minus.linkPose[static_cast<std::size_t>(link)];
        const Eigen::Vector3d v = (pp.p - pm.p) / (2 * kStep);
        const Eigen::Vector3d w = logSO3(pp.R * pm.R.transpose()) / (2 * kStep);
        EXPECT_LT((v - J.block<3, 1>(0, k)).norm(), kTol) << "link " << link << " col " << k;
        EXPECT_LT((w - J.block<3, 1>(3, k)).norm(), kTol) << "link " << link << " col " << k;
      }
    }
  }
}

// The wrench pass gives sum J_i^T f_i without forming J: against the marker Jacobians (checked
// above by finite differences) and point Jacobians of points on every link, twice in a row
// (the pass consumes its wrenches, so the second needs its own clear).
TEST_P(KinematicsFd, LinkWrenchPassIsTheJacobianTransposeOfTheForces) {
  const RobotModel& m = *model_;
  KinematicsData data(m);
  Eigen::MatrixXd Jp(3, m.nv());
  Eigen::VectorXd pass(m.nv());
  std::mt19937 rng(13);
  std::normal_distribution<double> normal(0.0, 10.0);
  const auto randomForce = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  for (int trial = 0; trial < 6; ++trial) {
    const Pose base = test::randomBasePose(rng);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    forwardKinematics(m, data, base, q);
    computeMarkerJacobians(m, data);
    clearLinkWrenches(data);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(m.nv());
    for (std::size_t i = 0; i < m.markers.size(); ++i) {
      const Eigen::Vector3d f = randomForce();
      addPointForce(data, m.markers[i].link, data.markerPosition.col(static_cast<Eigen::Index>(i)),
                    f);
      expected +=
          data.markerJacobian.middleRows<3>(3 * static_cast<Eigen::Index>(i)).transpose() * f;
    }
    for (int link = 0; link < static_cast<int>(m.links.size()); ++link) {
      const Eigen::Vector3d r =
          data.linkPose[static_cast<std::size_t>(link)] * Eigen::Vector3d(0.05 * trial, -0.1, 0.2);
      const Eigen::Vector3d f = randomForce();
      addPointForce(data, link, r, f);
      pointJacobian(m, data, link, r, Jp);
      expected += Jp.transpose() * f;
    }
    linkWrenchesToGeneralized(m, data, pass);
    EXPECT_LT((pass - expected).lpNorm<Eigen::Infinity>(),
              1e-9 * expected.lpNorm<Eigen::Infinity>())
        << "trial " << trial;
    EXPECT_GT(expected.lpNorm<Eigen::Infinity>(), 1.0);  // the forces did reach the columns
  }
}

TEST_P(KinematicsFd, CenterOfMassJacobianMatchesFiniteDifferences) {
  const RobotModel& m = *model_;
  KinematicsData data(m), plus(m), minus(m);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    const Pose base = test::randomBasePose(rng);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    forwardKinematics(m, data, base, q);
    computeCenterOfMass(m, data, true);
    for (int k = 0; k < m.nv(); ++k) {
      const Perturbed a = perturb(m, base, q, k, kStep);
      const Perturbed b = perturb(m, base, q, k, -kStep);
      forwardKinematics(m, plus, a.base, a.q);
      computeCenterOfMass(m, plus, false);
      forwardKinematics(m, minus, b.base, b.q);
      computeCenterOfMass(m, minus, false);
      const Eigen::Vector3d fd = (plus.com - minus.com) / (2 * kStep);
      EXPECT_LT((fd - data.comJacobian.col(k)).norm(), kTol) << "column " << k;
    }
  }
}

TEST_P(KinematicsFd, CenterOfMassIsTheMassWeightedMeanOfLinkComs) {
  const RobotModel& m = *model_;
  KinematicsData data(m);
  std::mt19937 rng(14);
  const Pose base = test::randomBasePose(rng);
  forwardKinematics(m, data, base, test::randomConfiguration(m, rng));
  computeCenterOfMass(m, data, false);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    sum += m.links[i].mass * (data.linkPose[i] * m.links[i].com);
    mass += m.links[i].mass;
  }
  EXPECT_NEAR(mass, m.totalMass, 1e-12);
  EXPECT_LT((sum / mass - data.com).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicsFd, ::testing::Values("mini", "default"));

TEST(Kinematics, MimicJointFollowsItsMaster) {
  const RobotModel m = loadRobot(test::miniRobotYaml());
  const int mimicLink = m.linkIndex("finger2");
  ASSERT_GE(mimicLink, 0);
  const Link& link = m.links[static_cast<std::size_t>(mimicLink)];
  EXPECT_EQ(link.coordinate, m.coordinateIndex("grip"));
  EXPECT_DOUBLE_EQ(link.multiplier, -0.5);
  EXPECT_DOUBLE_EQ(link.offset, 0.1);
  EXPECT_LT(m.coordinateIndex("grip_mimic"), 0) << "a mimic joint is not a coordinate";
}

TEST(Kinematics, PrismaticJointTranslatesAlongItsAxis) {
  const RobotModel m = loadRobot(test::miniRobotYaml());
  KinematicsData data(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  const int c = m.coordinateIndex("extend");
  const auto slider = static_cast<std::size_t>(m.linkIndex("slider"));
  forwardKinematics(m, data, Pose::identity(), q);
  const Eigen::Vector3d p0 = data.linkPose[slider].p;
  q[c] = 0.07;
  forwardKinematics(m, data, Pose::identity(), q);
  EXPECT_NEAR((data.linkPose[slider].p - p0).norm(), 0.07, 1e-12);
  EXPECT_LT((data.linkPose[slider].p - p0 - 0.07 * data.jointAxisWorld[slider]).norm(), 1e-12);
}

TEST(Kinematics, LinksToTipsAreTheTipsAndTheirAncestorsParentFirst) {
  const RobotModel m = loadRobot(test::defaultRobotYaml());
  const std::array<int, 2> palms = {m.hands[0].link, m.hands[1].link};
  const std::vector<int> links = linksToTips(m, palms);
  ASSERT_FALSE(links.empty());
  EXPECT_TRUE(std::is_sorted(links.begin(), links.end())) << "parent-first, once each";
  EXPECT_EQ(std::adjacent_find(links.begin(), links.end()), links.end());
  EXPECT_EQ(std::find(links.begin(), links.end(), 0), links.end()) << "the base is not updated";
  for (const int palm : palms) {
    for (int l = palm; l > 0; l = m.links[static_cast<std::size_t>(l)].parent) {
      EXPECT_NE(std::find(links.begin(), links.end(), l), links.end()) << m.links[l].name;
    }
  }
  // Nothing beyond the chains: no leg link is on a palm's path.
  const int sole = m.legs[0].soleLink;
  ASSERT_GT(sole, 0);
  EXPECT_EQ(std::find(links.begin(), links.end(), sole), links.end());
  EXPECT_LT(links.size(), m.links.size() / 2);

  // The chains' update puts the palms and their Jacobians where the whole robot's does.
  std::mt19937 rng(5);
  KinematicsData whole(m), chains(m);
  Eigen::MatrixXd Jwhole(6, m.nv()), Jchains(6, m.nv());
  for (int trial = 0; trial < 5; ++trial) {
    const Pose base = test::randomBasePose(rng);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    forwardKinematics(m, whole, base, q);
    forwardKinematicsLinks(m, chains, base, q, links);
    for (const int palm : palms) {
      const auto i = static_cast<std::size_t>(palm);
      EXPECT_LT((whole.linkPose[i].p - chains.linkPose[i].p).norm(), 1e-12);
      EXPECT_LT((whole.linkPose[i].R - chains.linkPose[i].R).norm(), 1e-12);
      frameJacobian(m, whole, palm, Jwhole);
      frameJacobian(m, chains, palm, Jchains);
      EXPECT_LT((Jwhole - Jchains).norm(), 1e-12);
    }
  }
}

}  // namespace
}  // namespace mimetic
