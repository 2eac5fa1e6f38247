// The per-tick contact controller (contact_motion.hpp) on the default robot: it holds still on
// its own home markers, reaches a partner's palm with the hand spring when contact is expected
// (and not when it is not), where the palm is relative to the real base, turns a wrist force into a
// compliant deviation of q_c (none without the soft impedance), and neither the tick nor the
// damping design allocates.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "alloc_guard.hpp"
#include "mimetic/control/balancer.hpp"
#include "mimetic/control/contact_motion.hpp"
#include "mimetic/control/marker_damping.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

struct Rig {
  const RobotModel& robot = test::defaultRobot();
  ContactMotionController controller;
  MarkerDampingDesign damping{controller.markerController()};
  KinematicsData kin{robot};
  Eigen::Matrix3Xd home;
  std::vector<std::uint8_t> visible;
  Pose base;
  explicit Rig(const ContactMotionParams& params = {}) : controller(robot, params) {
    base = standingBasePose(robot, robot.home);
    controller.reset(robot.home, base);
    forwardKinematics(robot, kin, base, robot.home);
    computeMarkerPositions(robot, kin);
    home = kin.markerPosition;
    visible.assign(robot.markers.size(), 1);
  }
  // Tare at home with the hands' weight only, as the firmware does before contact: `in` then
  // reads what the unloaded sensors read.
  void tare(ContactInputs& in) {
    for (int side = 0; side < 2; ++side) {
      const auto s = static_cast<Side>(side);
      const WristWrench load = controller.externalTorque().gravityLoad(s, robot.home, base);
      in.measured[static_cast<std::size_t>(side)] = load;
      controller.externalTorque().setBias(s, load, robot.home, base);
    }
  }
  Eigen::Vector3d palm(Side side) {
    forwardKinematics(robot, kin, controller.equilibrium().base, controller.commanded());
    return kin.linkPose[static_cast<std::size_t>(robot.hands[static_cast<std::size_t>(side)].link)]
        .p;
  }
  void run(const ContactInputs& in, int ticks) {
    for (int k = 0; k < ticks; ++k) {
      if (k % 25 == 0) {
        DampingMatrix d;
        const MarkerControlState& s = controller.equilibrium();
        if (damping.design(s.q, s.base, visible, 0.7, 3.0, static_cast<std::uint64_t>(k), d)) {
          controller.markerController().setDamping(d);
        }
      }
      controller.step(home, visible, in, 0.002);
    }
  }
};

TEST(ContactMotion, HoldsStillOnItsHomeMarkers) {
  Rig r;
  ContactInputs in;
  r.tare(in);
  r.run(in, 500);
  EXPECT_LT((r.controller.commanded() - r.robot.home).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(ContactMotion, TheHandSpringReachesThePartnersPalmOnlyWhenContactIsExpected) {
  Rig far, none;
  const Eigen::Vector3d start = far.palm(Side::Right);
  ContactInputs in;
  PartnerHand& p = in.partner[0];
  p.valid = true;
  p.palm = start + Eigen::Vector3d(0.15, 0.0, 0.05);  // in front of the hand, within reach
  p.wristA = p.palm + Eigen::Vector3d(0.0, 0.03, -0.08);
  p.wristB = p.palm + Eigen::Vector3d(0.0, -0.03, -0.08);
  in.expectedDistance[0] = 0.0;  // the primitive expects contact: delta = 1
  far.run(in, 1500);
  const double reached = (far.palm(Side::Right) - p.palm).norm();
  EXPECT_DOUBLE_EQ(far.controller.delta(Side::Right), 1.0);
  EXPECT_LT(reached, 0.06);      // at the palm (contact radius 0.04 m, preload 0.01 m)
  in.expectedDistance[0] = 1.0;  // no contact expected: delta = 0, the hand stays home
  none.run(in, 1500);
  EXPECT_DOUBLE_EQ(none.controller.delta(Side::Right), 0.0);
  EXPECT_LT((none.palm(Side::Right) - start).norm(), 0.01);
}

// The marker controller's floating base turns and rises to reach; the legs realize only part
// of that. The joints put the hand where it is relative to the real base, so that is where the
// partner's palm must be met.
TEST(ContactMotion, ThePartnersPalmIsMetRelativeToTheRealBase) {
  Rig told, untold;
  Pose real = told.base;  // the real base: turned 0.25 rad and 2 cm lower than the virtual one
  real.R = Eigen::AngleAxisd(-0.25, Eigen::Vector3d::UnitZ()).toRotationMatrix() * real.R;
  real.p.z() -= 0.02;
  const Pose virtualToReal = real * told.base.inverse();
  ContactInputs in;
  PartnerHand& p = in.partner[0];
  p.valid = true;
  p.palm = virtualToReal * (told.palm(Side::Right) + Eigen::Vector3d(0.15, 0.0, 0.05));
  p.wristA = p.palm + Eigen::Vector3d(0.0, 0.03, -0.08);
  p.wristB = p.palm + Eigen::Vector3d(0.0, -0.03, -0.08);
  in.expectedDistance[0] = 0.0;
  const auto realPalm = [&](Rig& r) {
    forwardKinematics(r.robot, r.kin, real, r.controller.commanded());
    return r.kin.linkPose[static_cast<std::size_t>(r.robot.hands[0].link)].p;
  };
  untold.run(in, 1500);
  const double missed = (realPalm(untold) - p.palm).norm();
  in.haveRealBase = true;
  in.realBase = real;
  told.run(in, 1500);
  const double met = (realPalm(told) - p.palm).norm();
  std::printf("  real palm from the partner's: %.3f m told the real base, %.3f m not\n", met,
              missed);
  EXPECT_LT(met, 0.06);  // at the palm (contact radius 0.04 m, preload 0.01 m)
  EXPECT_GT(missed, 0.075);
}

// The simulated base stays near the real one: reaching for a palm out of reach it would rise
// after it (the target, seen from the simulated base, rises with it: 0.6 m in the firmware's
// trace of a high ten with a tall partner). A real base 0.2 m lower and 0.5 m behind pulls it
// to the bound on the first tick, and keeps it there.
TEST(ContactMotion, TheSimulatedBaseStaysNearTheRealOne) {
  Rig kept, free;
  ContactInputs in;
  kept.tare(in);
  free.tare(in);
  in.realBase = kept.base;
  in.realBase.p += Eigen::Vector3d(-0.5, 0.0, -0.2);
  ContactInputs told = in;
  told.haveRealBase = true;
  const ContactMotionParams& p = kept.controller.params();
  const double tickMotion = p.control.maxBaseLinearVelocity * 0.002;  // the base's speed bound
  for (int tick = 0; tick < 200; ++tick) {
    kept.run(told, 1);
    const Eigen::Vector3d off = kept.controller.equilibrium().base.p - in.realBase.p;
    ASSERT_LE(std::abs(off.z()), p.baseReachVertical + tickMotion + 1e-9) << tick;
    ASSERT_LE(std::abs(off.x()), p.baseReachHorizontal + tickMotion + 1e-9) << tick;
  }
  free.run(in, 200);  // not told where the real base is: it holds its own
  EXPECT_LT((free.controller.equilibrium().base.p - free.base.p).norm(), 0.01);
  EXPECT_TRUE(kept.controller.commanded().allFinite());
}

TEST(ContactMotion, AWristForceMakesQcGiveWay) {
  Rig pushed, free;
  ContactInputs in;
  pushed.tare(in);
  free.tare(in);
  ContactInputs push = in;
  push.measured[0].force += Eigen::Vector3d(20.0, 0.0, 0.0);  // 20 N on the right wrist sensor
  pushed.run(push, 500);
  free.run(in, 500);
  const double moved = (pushed.controller.commanded() - free.controller.commanded()).norm();
  EXPECT_GT(moved, 0.01);  // rad: the arm yields to the force
  EXPECT_TRUE(pushed.controller.commanded().allFinite());
}

TEST(ContactMotion, WithoutTheSoftImpedanceQcFollowsTheMarkersAgainstAWristForce) {
  Rig stiff, free;
  ContactInputs in;
  stiff.tare(in);
  free.tare(in);
  ContactInputs push = in;
  push.measured[0].force += Eigen::Vector3d(20.0, 0.0, 0.0);
  push.compliant = false;
  stiff.run(push, 500);
  free.run(in, 500);
  EXPECT_LT((stiff.controller.commanded() - free.controller.commanded()).norm(), 1e-9);
  EXPECT_EQ(stiff.controller.commanded(), stiff.controller.equilibrium().q);
  // The estimator still sees the push (the loop reports the contact force from it).
  EXPECT_GT(stiff.controller.externalTorque().externalWrench(Side::Right).head<3>().norm(), 10.0);
}

TEST(ContactMotion, TheTickAndTheDampingDesignAllocateNothing) {
  Rig r;
  ContactInputs in;
  in.partner[0].valid = true;
  in.partner[0].palm = r.palm(Side::Right) + Eigen::Vector3d(0.15, 0.0, 0.0);
  in.partner[0].wristA = in.partner[0].palm + Eigen::Vector3d(0.0, 0.03, -0.08);
  in.partner[0].wristB = in.partner[0].palm + Eigen::Vector3d(0.0, -0.03, -0.08);
  in.expectedDistance[0] = 0.0;
  r.run(in, 10);  // first use of every workspace
  test::AllocGuard guard;
  r.run(in, 100);
  EXPECT_EQ(guard.allocations(), 0U);
}

}  // namespace
}  // namespace mimetic
