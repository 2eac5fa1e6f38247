// Synthetic people: every primitive of the paper, with the shape its name promises, seeded
// variability in the issue's ranges, and the imperfections of real capture.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::mocap {
namespace {

const MarkerSet& set() {
  static const MarkerSet s = loadMarkerSet(defaultMarkerSetPath());
  return s;
}

// Extremes of one marker over a clip, in the person's own frame (placement removed).
struct Range {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e9), max = Eigen::Vector3d::Constant(-1e9),
                  first;
};
Range range(const MarkerSequence& seq, const char* id, const Pose& placement) {
  Range r;
  const int k = set().index(id);
  const Pose inv = placement.inverse();
  for (int f = 0; f < seq.frameCount(); ++f) {
    if (!seq.isVisible(f, k)) continue;
    const Eigen::Vector3d p = inv * seq.position(f, k);
    if (f == 0) r.first = p;
    r.min = r.min.cwiseMin(p);
    r.max = r.max.cwiseMax(p);
  }
  return r;
}

TEST(SyntheticHuman, NamesRoundTripAndAcceptThePapersTitles) {
  EXPECT_EQ(allMotions().size(), 23u);
  EXPECT_EQ(recognitionMotions().size(), 11u);
  EXPECT_EQ(interactionMotions().size(), 12u);
  for (Motion m : allMotions()) {
    EXPECT_EQ(motionFromName(motionName(m)), m);
    EXPECT_EQ(motionFromName(motionTitle(m)), m);
  }
  EXPECT_EQ(motionFromName("Left Hand Up&Down"), Motion::LeftHandUpDown);
  EXPECT_EQ(motionFromName("dual-arm 3 beat conducting"), Motion::DualArm3BeatConducting);
  EXPECT_FALSE(motionFromName("moonwalk").has_value());
}

TEST(SyntheticHuman, EveryMotionIsWellFormed) {
  for (Motion m : allMotions()) {
    SynthesisOptions o;
    o.motion = m;
    const MarkerSequence seq = synthesize(o, set());
    EXPECT_EQ(seq.frameCount(), static_cast<int>(std::lround(nominalDuration(m) * 100)) + 1)
        << motionName(m);
    EXPECT_EQ(seq.labels.front(), "head_lf");
    EXPECT_DOUBLE_EQ(seq.validFraction(), 1.0);
    EXPECT_TRUE(seq.positions.allFinite());
  }
}

// What each gesture must look like, checked for the nominal performer and 10 random subjects.
TEST(SyntheticHuman, GesturesHaveTheirShape) {
  for (unsigned seed = 0; seed <= 10; ++seed) {
    auto perform = [&](Motion m) {
      SynthesisOptions o = seed == 0 ? SynthesisOptions{} : randomSubject(m, seed);
      o.motion = m;
      o.variation.occlusionRate = 0;
      o.variation.labelSwapProbability = 0;
      return std::pair{synthesize(o, set()), o};
    };
    auto [hf, hfo] = perform(Motion::RightHandHighFive);
    const double top = hfo.body.height;
    EXPECT_GT(range(hf, "r_hand", hfo.variation.placement).max.z(), top)
        << "high five above the head";
    EXPECT_LT(range(hf, "l_hand", hfo.variation.placement).max.z(), 0.6 * top) << "other hand down";

    auto [ht, hto] = perform(Motion::HighTen);
    EXPECT_GT(range(ht, "l_hand", hto.variation.placement).max.z(), hto.body.height);
    EXPECT_GT(range(ht, "r_hand", hto.variation.placement).max.z(), hto.body.height);

    auto [bb, bbo] = perform(Motion::ByeBye);
    const Range wave = range(bb, "r_hand", bbo.variation.placement);
    EXPECT_GT(wave.max.z(), 0.9 * bbo.body.height) << "waving hand up by the head";
    EXPECT_GT(wave.max.y() - wave.min.y(), 0.2) << "side-to-side sweep";

    auto [sq, sqo] = perform(Motion::Squat);
    const Range pelvis = range(sq, "pelvis_lf", sqo.variation.placement);
    EXPECT_GT(pelvis.first.z() - pelvis.min.z(), 0.2) << "squat goes down";

    auto [bow, bowo] = perform(Motion::ForwardBow);
    const Range head = range(bow, "head_lf", bowo.variation.placement);
    EXPECT_GT(head.max.x() - head.first.x(), 0.25) << "bow moves the head forward";

    auto [ll, llo] = perform(Motion::LeaningLeft);
    EXPECT_GT(range(ll, "head_lf", llo.variation.placement).max.y() -
                  range(ll, "head_lf", llo.variation.placement).first.y(),
              0.12);
    auto [lr, lro] = perform(Motion::LeaningRight);
    EXPECT_LT(range(lr, "head_rf", lro.variation.placement).min.y() -
                  range(lr, "head_rf", lro.variation.placement).first.y(),
              -0.12);
    auto [lb, lbo] = perform(Motion::LeaningBackward);
    EXPECT_LT(range(lb, "head_lf", lbo.variation.placement).min.x() -
                  range(lb, "head_lf", lbo.variation.placement).first.x(),
              -0.15);

    auto [pu, puo] = perform(Motion::RightHandPunch);
    const Range fist = range(pu, "r_hand", puo.variation.placement);
    EXPECT_GT(fist.max.x() - fist.first.x(), 0.4) << "punch reaches forward";

    auto [lt, lto] = perform(Motion::LowTenRequest);
    const Range low = range(lt, "r_hand", lto.variation.placement);
    EXPECT_GT(low.max.x() - low.first.x(), 0.2) << "hands offered forward";
    EXPECT_LT(low.max.z(), 0.8 * lto.body.height) << "and kept low";

    auto [home, homeo] = perform(Motion::HomePositioning);
    const Pose inv = homeo.variation.placement.inverse();
    const int rh = set().index("r_hand");
    EXPECT_GT(
        (inv * home.position(0, rh)).z() - (inv * home.position(home.frameCount() - 1, rh)).z(),
        0.3)
        << "home positioning brings the hands down";
  }
}

TEST(SyntheticHuman, UpAndDownRepeatsTwice) {
  SynthesisOptions o;
  o.motion = Motion::LeftHandUpDown;
  const MarkerSequence seq = synthesize(o, set());
  const int k = set().index("l_hand");
  int peaks = 0;
  bool above = false;
  for (int f = 0; f < seq.frameCount(); ++f) {
    const bool now = seq.position(f, k).z() > o.body.height;
    if (now && !above) ++peaks;
    above = now;
  }
  EXPECT_EQ(peaks, 2);
}

TEST(SyntheticHuman, SameSeedSameClipOtherSeedOtherClip) {
  const MarkerSequence a = synthesize(randomSubject(Motion::ByeBye, 7), set());
  const MarkerSequence b = synthesize(randomSubject(Motion::ByeBye, 7), set());
  const MarkerSequence c = synthesize(randomSubject(Motion::ByeBye, 8), set());
  EXPECT_EQ(a.visible, b.visible);
  EXPECT_TRUE(a.positions.cwiseEqual(b.positions).count() + (a.positions.array().isNaN()).count() ==
              a.positions.size());
  EXPECT_TRUE(a.frameCount() != c.frameCount() || a.positions.col(0) != c.positions.col(0));
}

TEST(SyntheticHuman, VariationStaysInTheIssuesRanges) {
  std::set<int> lengths;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const Variation v = Variation::sample(seed);
    EXPECT_GE(v.speed, 0.8);
    EXPECT_LE(v.speed, 1.2);
    EXPECT_GE(v.amplitude, 0.85);
    EXPECT_LE(v.amplitude, 1.15);
    const SynthesisOptions o = randomSubject(Motion::HighTen, seed);
    EXPECT_GE(o.body.height, 1.55);
    EXPECT_LE(o.body.height, 1.90);
    lengths.insert(
        static_cast<int>(std::lround(nominalDuration(Motion::HighTen) / o.variation.speed * 100)));
  }
  EXPECT_GT(lengths.size(), 50u) << "durations really vary";
}

TEST(SyntheticHuman, MarkerNoiseHasTheConfiguredSpread) {
  SynthesisOptions clean;
  clean.motion = Motion::DualArmCircle;
  SynthesisOptions noisy = clean;
  noisy.variation.noise = 0.002;
  const MarkerSequence a = synthesize(clean, set());
  const MarkerSequence b = synthesize(noisy, set());
  const double sd = std::sqrt((a.positions - b.positions).squaredNorm() /
                              static_cast<double>(a.positions.size()));
  EXPECT_NEAR(sd, 0.002, 0.0002);
}

TEST(SyntheticHuman, OcclusionsAreMissingNotZeroAndSwapsAreReported) {
  int occluded = 0;
  int swaps = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    SynthesisOptions o = randomSubject(Motion::RightHandHighFive, seed);
    o.variation.occlusionRate = 0.5;
    o.variation.labelSwapProbability = 0.3;
    const MarkerSequence seq = synthesize(o, set());
    for (std::size_t i = 0; i < seq.visible.size(); ++i) {
      if (seq.visible[i] != 0) continue;
      ++occluded;
      EXPECT_TRUE(std::isnan(seq.positions(0, static_cast<Eigen::Index>(i))));
    }
    if (seq.note.find("label swap") != std::string::npos) ++swaps;
  }
  EXPECT_GT(occluded, 100);
  EXPECT_GT(swaps, 5);
  EXPECT_LT(swaps, 40);
}

TEST(SyntheticHuman, BodyDiffersFromTheRobotAndScalesWithHeight) {
  const HumanBody tall = HumanBody::ofHeight(1.90);
  const HumanBody small = HumanBody::ofHeight(1.55);
  EXPECT_NEAR(tall.upperArm / small.upperArm, 1.90 / 1.55, 1e-12);
  const RobotModel human = humanModel(tall, set());
  EXPECT_EQ(human.nq(), 15);
  EXPECT_EQ(human.markers.size(), 24u);
}

// A body moves between the samples: the simulated partner plays its clips slowed down near the
// robot's palm, and a clip held at one frame then jumped to the next would push its palm 2.5 cm
// at once into the robot's.
TEST(MarkerSequence, PositionBetweenFramesIsLinearAndClampedAndSkipsHiddenSamples) {
  MarkerSequence s;
  s.rateHz = 100.0;
  s.resize(3, 2);
  s.set(0, 0, Eigen::Vector3d(0.0, 0.0, 0.0));
  s.set(1, 0, Eigen::Vector3d(0.02, 0.0, 0.04));
  s.set(2, 0, Eigen::Vector3d(0.02, 0.0, 0.04));
  s.set(0, 1, Eigen::Vector3d(1.0, 1.0, 1.0));  // marker 1 hidden at frame 1
  s.set(2, 1, Eigen::Vector3d(2.0, 2.0, 2.0));
  EXPECT_TRUE(s.positionBetween(0.25, 0).isApprox(Eigen::Vector3d(0.005, 0.0, 0.01)));
  EXPECT_TRUE(s.positionBetween(1.0, 0).isApprox(s.position(1, 0)));
  EXPECT_TRUE(s.positionBetween(-3.0, 0).isApprox(s.position(0, 0)));
  EXPECT_TRUE(s.positionBetween(7.5, 0).isApprox(s.position(2, 0)));
  EXPECT_TRUE(s.positionBetween(0.5, 1).isApprox(s.position(0, 1)));  // the next one is hidden
  EXPECT_TRUE(s.positionBetween(1.5, 1).hasNaN());                    // and so is this one
}

}  // namespace
}  // namespace mimetic::mocap
