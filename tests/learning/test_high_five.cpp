// Contact establishment (sec. 5.2, sec. 6.4, Figs. 20-22) against a simulated partner: where the
// motion was learned the hands meet; a partner standing 0.4 m away is never reached by plain
// following (Fig. 20); over 200 randomized partners reshaping makes contact far more often than
// following, with delta ramping smoothly and the joint rates within limits.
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

// 200 trials, the partner moved by +-15 cm per axis and its timing changed by +-20 %: the same
// trials with and without reshaping. Measured: palms touch in 162 with reshaping against 15
// without, peak force below 50 N in 190. The targets (>= 99 % touching, < 50 N in every
// trial) are not reached yet; asserted are bounds a regression would break: at least 3/4 touch,
// at least 90 % stay below 50 N, delta ramps without switching, rates within the limits.
TEST(HighFive, ReshapingMakesContactFarMoreOftenThanFollowing) {
#if defined(__SANITIZE_ADDRESS__)
  // 400 whole sessions take minutes unoptimized under ASan; the tests above run the same code
  // under it, and the dev build runs this one.
  GTEST_SKIP() << "400 contact simulations are left to the optimized build";
#endif
  std::mt19937 rng(2010);
  std::uniform_real_distribution<double> offset(-0.15, 0.15), speed(0.8, 1.2);
  int touched = 0, touchedPlain = 0, closeWrists = 0, gentle = 0;
  std::vector<double> forces;
  double worstVelocity = 0.0, worstDeltaStep = 0.0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    HighFiveTrial t;
    t.partnerOffset = Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    t.partnerSpeed = speed(rng);
    const HighFiveResult r = session().run(t);
    t.reshape = false;
    const HighFiveResult plain = session().run(t);
    ASSERT_TRUE(r.finite) << "trial " << k;
    touched += r.touched ? 1 : 0;
    touchedPlain += plain.touched ? 1 : 0;
    closeWrists += r.closestWristDistance <= 0.16 ? 1 : 0;
    gentle += r.peakForce < 50.0 ? 1 : 0;
    forces.push_back(r.peakForce);
    worstVelocity = std::max(worstVelocity, r.worstVelocityRatio);
    worstDeltaStep = std::max(worstDeltaStep, r.maxDeltaStep);
  }
  std::sort(forces.begin(), forces.end());
  std::printf(
      "200 trials (+-15 cm, +-20 %% timing): palms touched %d with reshaping, %d without; "
      "wrists <= 0.16 m %d; peak force < 50 N in %d (median %.1f N, max %.1f N); worst "
      "|qc_dot|/limit %.2f; largest delta step per tick %.4f\n",
      touched, touchedPlain, closeWrists, gentle, forces[forces.size() / 2], forces.back(),
      worstVelocity, worstDeltaStep);
  EXPECT_GE(touched, touchedPlain + trials / 2);
  EXPECT_GE(touched, 3 * trials / 4);
  EXPECT_GE(gentle, 9 * trials / 10);
  EXPECT_LE(worstVelocity, 1.0 + 1e-9);
  EXPECT_LT(worstDeltaStep, 0.05);  // delta ramps over several ticks: no switch
}

}  // namespace
}  // namespace mimetic
