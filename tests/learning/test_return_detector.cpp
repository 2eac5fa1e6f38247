// A hand drawn back between chained interactions (return_detector.hpp): a raised hand coming
// back is a return, for at least minFrames; a raise, a hold, a wobble at the hold or a slow
// reach at it are not; the next raise after a return is measured anew.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "marker_sets.hpp"
#include "mimetic/learning/interaction/return_detector.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::interaction {
namespace {

// A feature frame with the right hand at `rightHand` (base frame), the left hanging, the
// shoulders at their place and every other upper-body marker on the trunk.
std::vector<double> frame(const Eigen::Vector3d& rightHand) {
  const mocap::MarkerSet& set = test::defaultMarkerSet();
  std::vector<double> f(
      static_cast<std::size_t>(mocap::kBaseFeatureDims + 3 * set.upperBody.size()), 0.0);
  f[3] = 1.0;
  for (std::size_t k = 0; k < set.upperBody.size(); ++k) {
    const std::string& id = set.markers[static_cast<std::size_t>(set.upperBody[k])].id;
    Eigen::Vector3d p(0.0, 0.0, 0.35);
    if (id == "r_shoulder") p = {0.0, -0.19, 0.45};
    if (id == "l_shoulder") p = {0.0, 0.19, 0.45};
    if (id == "r_hand") p = rightHand;
    if (id == "l_hand") p = {0.0, 0.19, -0.10};
    for (int a = 0; a < 3; ++a) f[mocap::kBaseFeatureDims + 3 * k + a] = p[a];
  }
  return f;
}

const Eigen::Vector3d kHanging(0.0, -0.19, -0.10);
const Eigen::Vector3d kHighFive(0.35, -0.20, 0.75);

// Moves the right hand from `a` to `b` over `frames` frames (100 Hz); returns the frames that
// were a return.
int move(ReturnDetector& d, const Eigen::Vector3d& a, const Eigen::Vector3d& b, int frames) {
  int returning = 0;
  for (int i = 1; i <= frames; ++i) {
    const double s = static_cast<double>(i) / frames;
    returning += d.update(frame(a + s * (b - a)).data(), nullptr) ? 1 : 0;
  }
  return returning;
}

TEST(ReturnDetector, ARaiseAndAHoldAreNoReturn) {
  ReturnDetector d(test::defaultMarkerSet());
  EXPECT_EQ(move(d, kHanging, kHanging, 20), 0);
  EXPECT_EQ(move(d, kHanging, kHighFive, 60), 0);    // up in 0.6 s
  EXPECT_EQ(move(d, kHighFive, kHighFive, 200), 0);  // held 2 s
}

TEST(ReturnDetector, DrawingTheRaisedHandBackIsAReturnForAtLeastMinFrames) {
  ReturnOptions o;
  ReturnDetector d(test::defaultMarkerSet(), o);
  move(d, kHanging, kHanging, 20);
  move(d, kHanging, kHighFive, 60);
  move(d, kHighFive, kHighFive, 50);
  // Half-way back in 0.2 s, then up again: a repeat of the high five without going home.
  const Eigen::Vector3d halfway = 0.5 * (kHanging + kHighFive);
  const int back = move(d, kHighFive, halfway, 20);
  EXPECT_GT(back, 0);
  const int after = move(d, halfway, kHighFive, 60) + move(d, kHighFive, kHighFive, 60);
  EXPECT_GE(back + after, o.minFrames) << "long enough for the tracker's 3 Home frames at 10 Hz";
  EXPECT_LE(back + after, 20 + o.speedFrames + o.minFrames);  // the drop, its window, minFrames
  EXPECT_FALSE(d.returning());
  // The second raise is measured anew: its return is seen too.
  move(d, kHighFive, kHighFive, 50);
  EXPECT_GT(move(d, kHighFive, kHanging, 40), 0);
}

TEST(ReturnDetector, AWobbleOrASlowReachAtTheHoldIsNoReturn) {
  ReturnDetector d(test::defaultMarkerSet());
  move(d, kHanging, kHanging, 20);
  move(d, kHanging, kHighFive, 60);
  // 8 cm back quickly (under minDrop), and 20 cm at 0.15 m/s (under minSpeed): both part of a
  // hold, the second like the simulated partner reaching down to a lower robot hand.
  const Eigen::Vector3d wobble = kHighFive + Eigen::Vector3d(-0.08, 0.0, 0.0);
  EXPECT_EQ(move(d, kHighFive, wobble, 10), 0);
  EXPECT_EQ(move(d, wobble, kHighFive, 10), 0);
  const Eigen::Vector3d lower = kHighFive + Eigen::Vector3d(0.0, 0.0, -0.20);
  EXPECT_EQ(move(d, kHighFive, lower, 133), 0);
}

TEST(ReturnDetector, AHandNeverRaisedDoesNotReturnAndResetEndsAReturn) {
  ReturnDetector d(test::defaultMarkerSet());
  const Eigen::Vector3d low(0.10, -0.19, 0.0);  // 0.14 m out: under minPeak
  move(d, kHanging, kHanging, 20);
  move(d, kHanging, low, 20);
  EXPECT_EQ(move(d, low, kHanging, 10), 0);
  move(d, kHanging, kHighFive, 60);
  EXPECT_GT(move(d, kHighFive, kHanging, 20), 0);
  d.reset();  // at rest (the rest detector): the return and the raise are over
  EXPECT_FALSE(d.returning());
  EXPECT_EQ(move(d, kHanging, kHanging, 10), 0);
}

TEST(ReturnDetector, UnseenHandsAreNoReturnAndBadOptionsAndSetsAreRefused) {
  ReturnDetector d(test::defaultMarkerSet());
  move(d, kHanging, kHanging, 20);
  move(d, kHanging, kHighFive, 60);
  std::vector<std::uint8_t> mask(frame(kHanging).size(), 0);
  EXPECT_FALSE(d.update(frame(kHanging).data(), mask.data()));
  ReturnOptions bad;
  bad.minDrop = 0.0;
  EXPECT_THROW(ReturnDetector(test::defaultMarkerSet(), bad), std::invalid_argument);
  bad = {};
  bad.speedFrames = 0;
  EXPECT_THROW(ReturnDetector(test::defaultMarkerSet(), bad), std::invalid_argument);
  try {
    mocap::MarkerSet set = test::defaultMarkerSet();
    set.upperBody.clear();
    ReturnDetector r(set);
    FAIL() << "a set without upper-body hands is refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r_hand"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mimetic::interaction
