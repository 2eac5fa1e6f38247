// The simulated partner's arms reaching for the robot's hands at the hold
// (partner_arm_reach.hpp): towards the nearest reaching robot palm, no faster than reachSpeed and
// no farther than maxReach, until touched; the arm's markers move by their share of the reach;
// out of the hold the reach goes back at reachSpeed, or at once in a short-cut.
#include <gtest/gtest.h>

#include <array>
#include <optional>

#include "marker_sets.hpp"
#include "mimetic/firmware/daemon/partner_arm_reach.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::firmware::daemon {
namespace {

constexpr double kDt = 0.01;
using RobotPalms = std::array<std::optional<Eigen::Vector3d>, 2>;

// Holds the right palm at `held` (plus its reach) for `periods` periods towards `robot`.
void hold(PartnerArmReach& arms, const Eigen::Vector3d& held, const RobotPalms& robot, int periods,
          std::array<bool, 2> meets = {true, false}) {
  for (int i = 0; i < periods; ++i) {
    arms.reachTowards({held + arms.reach(0), Eigen::Vector3d(0.0, 0.5, 0.0) + arms.reach(1)}, meets,
                      robot, kDt);
  }
}

TEST(PartnerArmReach, ReachesTheNearestRobotPalmBoundedInSpeedUntilTouched) {
  ArmReachOptions o;
  PartnerArmReach arms(test::defaultMarkerSet(), o);
  const Eigen::Vector3d held(0.0, 0.0, 1.2);
  const RobotPalms robot = {Eigen::Vector3d(0.20, 0.0, 1.2), Eigen::Vector3d(0.0, 0.0, 1.5)};
  hold(arms, held, robot, 1);
  EXPECT_NEAR(arms.reach(0).norm(), o.reachSpeed * kDt, 1e-12) << "20 cm away: at the bound";
  EXPECT_GT(arms.reach(0).x(), 0.0) << "towards the nearer robot palm (x), not the other (z)";
  EXPECT_NEAR(arms.reach(0).z(), 0.0, 1e-12);
  double last = arms.reach(0).norm();
  for (int i = 0; i < 300 && !arms.touched(0); ++i) {
    hold(arms, held, robot, 1);
    EXPECT_LE(arms.reach(0).norm() - last, o.reachSpeed * kDt + 1e-12);
    last = arms.reach(0).norm();
  }
  ASSERT_TRUE(arms.touched(0));
  const double gap = (held + arms.reach(0) - *robot[0]).norm();
  EXPECT_LT(gap, o.touchDistance);
  EXPECT_GT(gap, 0.5 * o.meetDistance - 1e-9) << "aims at the palms half the meet distance apart";
  // Touched: the arm stays for the rest of the hold; the other, not meeting, never moved.
  const Eigen::Vector3d touchedAt = arms.reach(0);
  hold(arms, held, robot, 50);
  EXPECT_EQ(arms.reach(0), touchedAt);
  EXPECT_EQ(arms.reach(1), Eigen::Vector3d::Zero());
  arms.beginHold();
  EXPECT_FALSE(arms.touched(0));
}

TEST(PartnerArmReach, NoFartherThanMaxReachAndNotForFarOrNoRobotPalms) {
  ArmReachOptions o;
  PartnerArmReach arms(test::defaultMarkerSet(), o);
  const Eigen::Vector3d held(0.0, 0.0, 1.2);
  // 0.33 m away (inside reachRange), but the palm may not come more than maxReach out: it
  // stops 8 cm short and never touches.
  hold(arms, held, {Eigen::Vector3d(0.33, 0.0, 1.2), std::nullopt}, 500);
  EXPECT_NEAR(arms.reach(0).norm(), o.maxReach, 1e-12);
  EXPECT_FALSE(arms.touched(0));
  PartnerArmReach far(test::defaultMarkerSet(), o);
  hold(far, held, {Eigen::Vector3d(0.40, 0.0, 1.2), std::nullopt}, 50);  // beyond reachRange
  hold(far, held, {std::nullopt, std::nullopt}, 50);                     // none reaching out
  EXPECT_EQ(far.reach(0), Eigen::Vector3d::Zero());
}

TEST(PartnerArmReach, TheArmsMarkersMoveByTheirShareAndGoBackAtReachSpeed) {
  const mocap::MarkerSet& set = test::defaultMarkerSet();
  ArmReachOptions o;
  PartnerArmReach arms(set, o);
  hold(arms, Eigen::Vector3d(0.0, 0.0, 1.2), {Eigen::Vector3d(0.30, 0.0, 1.2), std::nullopt}, 100);
  const Eigen::Vector3d r = arms.reach(0);
  ASSERT_GT(r.norm(), 0.1);
  EXPECT_EQ(arms.offset(set.index("r_hand")), r);
  EXPECT_EQ(arms.offset(set.index("r_wrist_a")), r);
  EXPECT_EQ(arms.offset(set.index("r_elbow")), Eigen::Vector3d(0.5 * r));
  EXPECT_EQ(arms.offset(set.index("r_upper_arm")), Eigen::Vector3d(0.25 * r));
  EXPECT_EQ(arms.offset(set.index("l_hand")), Eigen::Vector3d::Zero());
  EXPECT_EQ(arms.offset(set.index("chest")), Eigen::Vector3d::Zero());
  // Out of the hold: back along the same line at reachSpeed, to zero and no further.
  arms.withdraw(kDt);
  EXPECT_NEAR(r.norm() - arms.reach(0).norm(), o.reachSpeed * kDt, 1e-12);
  EXPECT_LT((arms.reach(0).normalized() - r.normalized()).norm(), 1e-12);
  for (int i = 0; i < 200; ++i) arms.withdraw(kDt);
  EXPECT_EQ(arms.reach(0), Eigen::Vector3d::Zero());
  // A short-cut releases the reach at once (the blend into the next performance draws it back).
  hold(arms, Eigen::Vector3d(0.0, 0.0, 1.2), {Eigen::Vector3d(0.30, 0.0, 1.2), std::nullopt}, 100);
  ASSERT_GT(arms.reach(0).norm(), 0.1);
  arms.release();
  EXPECT_EQ(arms.reach(0), Eigen::Vector3d::Zero());
  EXPECT_EQ(arms.offset(set.index("r_hand")), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace mimetic::firmware::daemon
