// Contact establishment (sec. 5.2, sec. 6.4, Figs. 20-22) against a simulated partner: where the
// motion was learned the hands meet; a partner standing 0.4 m away is never reached by plain
// following (Fig. 20); over 200 randomized partners reshaping makes contact in >= 99 % of them
// (following rarely does), below the contact-force limit in every one, with delta ramping
// smoothly and the joint rates within limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "mimetic/learning/contact/high_five.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "robots.hpp"

namespace mimetic {
namespace {

const mocap::MarkerSet& markerSet() {
  static const mocap::MarkerSet s = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  return s;
}

const HighFiveSession& session() {
  static const HighFiveSession s(test::defaultRobot(), markerSet());
  return s;
}

TEST(HighFive, NominalPartnerIsTouchedEvenWithoutReshaping) {
  HighFiveTrial t;
  t.reshape = false;
  const HighFiveResult r = session().run(t);
  std::printf(
      "nominal partner, no reshaping: closest palms %.3f m, wrists %.3f m, peak force "
      "%.1f N\n",
      r.closestPalmDistance, r.closestWristDistance, r.peakForce);
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.closestPalmDistance, 0.06);  // where it was learned, the motion meets the hand
}

// Fig. 20: the partner stands 0.42 m from where the motion was learned.
TEST(HighFive, FarPartnerIsMissedWithoutReshaping) {
  HighFiveTrial t;
  t.partnerOffset = Eigen::Vector3d(0.30, -0.20, 0.20);  // 0.41 m
  t.reshape = false;
  const HighFiveResult plain = session().run(t);
  t.reshape = true;
  const HighFiveResult reshaped = session().run(t);
  std::printf(
      "partner %.2f m away: closest wrists %.3f m without reshaping, %.3f m with "
      "(touched %s, peak force %.1f N)\n",
      t.partnerOffset.norm(), plain.closestWristDistance, reshaped.closestWristDistance,
      reshaped.touched ? "yes" : "no", reshaped.peakForce);
  EXPECT_GT(plain.closestWristDistance, 0.4);
  EXPECT_FALSE(plain.touched);
}

// The partner comes 11 cm closer and 11 cm lower than where the motion was learned and pulls its
// hand away fast after the high five (trial 144 of the 200 below): its palm sweeps through the
// robot's on the way down. Without the approach guard the palms collide at about 2 m/s; with it
// the robot's hand gives way and the contact force stays below the limit.
TEST(HighFive, ApproachGuardKeepsAPartnerSweepingThroughBelowTheForceLimit) {
  HighFiveTrial t;
  t.partnerOffset = Eigen::Vector3d(-0.110, 0.095, -0.114);
  t.partnerSpeed = 1.117;
  HighFiveSetup unguarded;
  unguarded.approachGuard = false;
  const HighFiveSession without(test::defaultRobot(), markerSet(), unguarded);
  const HighFiveResult off = without.run(t);
  const HighFiveResult on = session().run(t);
  std::printf(
      "partner sweeping through: peak force %.1f N without the guard, %.1f N with it "
      "(limit %.0f N); touched %s\n",
      off.peakForce, on.peakForce, session().setup().forceLimit, on.touched ? "yes" : "no");
  EXPECT_FALSE(off.withinForceLimit);
  EXPECT_TRUE(on.withinForceLimit);
  EXPECT_TRUE(on.touched);
}

// The partner 15 cm farther and 13 cm higher than where the motion was learned (trial 2 of the
// 200 below): the stretched arm brings the palm points together but, with the hand spring
// alone, meets the partner's hand at an angle, the wrist markers (on the forearm, behind the
// palm) 0.184 m apart. The wrist spring turns the hand to meet the partner's palm to palm.
TEST(HighFive, WristSpringBringsTheWristsTogetherWhenTheArmIsStretched) {
  HighFiveTrial t;
  t.partnerOffset = Eigen::Vector3d(0.135, -0.115, 0.133);
  t.partnerSpeed = 0.9;
  HighFiveSetup palmOnly;
  palmOnly.wristSpring = false;
  // and the hand spring's pull unbounded: bounded at 1.5 cm without the wrist spring, the
  // stretched arm stops 7 cm short of this partner (the wrist spring is what reaches it)
  palmOnly.control.handSpringMaxExtension = 0.5;
  const HighFiveSession without(test::defaultRobot(), markerSet(), palmOnly);
  const HighFiveResult off = without.run(t);
  const HighFiveResult on = session().run(t);
  std::printf(
      "partner 15 cm farther: closest wrists %.3f m without the wrist spring, %.3f m with it "
      "(palms %.3f / %.3f m, peak force %.1f / %.1f N)\n",
      off.closestWristDistance, on.closestWristDistance, off.closestPalmDistance,
      on.closestPalmDistance, off.peakForce, on.peakForce);
  EXPECT_TRUE(off.touched);
  EXPECT_GT(off.closestWristDistance, 0.16);  // palms touch, wrists apart: at an angle
  EXPECT_TRUE(on.touched);
  EXPECT_LE(on.closestWristDistance, 0.16);  // the paper's 0.155 m
  EXPECT_TRUE(on.withinForceLimit);
}

// 200 trials, the partner moved by +-15 cm per axis and its timing changed by +-20 %: the same
// trials with and without reshaping. The bars: with reshaping the palms touch in >= 99 %
// of the trials (closest wrist-marker distance <= 0.16 m, the paper's 0.155 m, in >= 99 % too),
// the peak contact force stays below the configured limit (50 N) in every trial, delta ramps
// without switching and the commanded joint rates stay within their limits.
// Measured: palms touched 200 with reshaping, 15 without; wrist markers <= 0.16 m apart in 200
// (min 0.007 / median 0.071 / max 0.140 m; without the wrist spring 172, up to 0.184 m, the
// stretched arm meeting the partner's hand at an angle); peak force 3.8 to 20.7 N (median 8.0,
// p95 16.7 N).
TEST(HighFive, ReshapingMakesContactFarMoreOftenThanFollowing) {
#if defined(__SANITIZE_ADDRESS__)
  // 400 whole sessions take minutes unoptimized under ASan; the tests above run the same code
  // under it, and the dev build runs this one.
  GTEST_SKIP() << "400 contact simulations are left to the optimized build";
#endif
  std::mt19937 rng(2010);
  std::uniform_real_distribution<double> offset(-0.15, 0.15), speed(0.8, 1.2);
  int touched = 0, touchedPlain = 0, closeWrists = 0, gentle = 0;
  std::vector<double> forces, wrists, palms;
  double worstVelocity = 0.0, worstDeltaStep = 0.0;
  const double limit = session().setup().forceLimit;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    HighFiveTrial t;
    t.partnerOffset = Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    t.partnerSpeed = speed(rng);
    const HighFiveResult r = session().run(t);
    t.reshape = false;
    const HighFiveResult plain = session().run(t);
    ASSERT_TRUE(r.finite) << "trial " << k;
    EXPECT_TRUE(r.touched) << "trial " << k << ": closest palms " << r.closestPalmDistance << " m";
    EXPECT_TRUE(r.withinForceLimit) << "trial " << k << ": peak force " << r.peakForce << " N";
    EXPECT_EQ(r.withinForceLimit, r.peakForce < limit);
    touched += r.touched ? 1 : 0;
    touchedPlain += plain.touched ? 1 : 0;
    closeWrists += r.closestWristDistance <= 0.16 ? 1 : 0;
    gentle += r.peakForce < limit ? 1 : 0;
    forces.push_back(r.peakForce);
    wrists.push_back(r.closestWristDistance);
    palms.push_back(r.closestPalmDistance);
    worstVelocity = std::max(worstVelocity, r.worstVelocityRatio);
    worstDeltaStep = std::max(worstDeltaStep, r.maxDeltaStep);
  }
  std::sort(forces.begin(), forces.end());
  std::sort(wrists.begin(), wrists.end());
  std::sort(palms.begin(), palms.end());
  const auto at = [](const std::vector<double>& v, double f) {
    return v[static_cast<std::size_t>(f * static_cast<double>(v.size() - 1))];
  };
  std::printf(
      "200 trials (+-15 cm, +-20 %% timing): palms touched %d with reshaping, %d without; "
      "closest palms max %.3f m; closest wrists min %.3f / median %.3f / max %.3f m, <= 0.16 m "
      "in %d; peak force < %.0f N in %d (min %.1f, median %.1f, p95 %.1f, max %.1f N); worst "
      "|qc_dot|/limit %.2f; largest delta step per tick %.4f\n",
      touched, touchedPlain, palms.back(), wrists.front(), at(wrists, 0.5), wrists.back(),
      closeWrists, limit, gentle, forces.front(), at(forces, 0.5), at(forces, 0.95), forces.back(),
      worstVelocity, worstDeltaStep);
  EXPECT_GE(touched, trials * 99 / 100);      // the issue: >= 99 %
  EXPECT_GE(closeWrists, trials * 99 / 100);  // and by the paper's measure, the wrist markers
  EXPECT_EQ(gentle, trials);                  // below the limit in every trial
  EXPECT_GE(touched, touchedPlain + trials / 2);
  EXPECT_LE(worstVelocity, 1.0 + 1e-9);
  EXPECT_LT(worstDeltaStep, 0.05);  // delta ramps over several ticks: no switch
}

}  // namespace
}  // namespace mimetic
