// The human base frame (Horn, sec. 4.3) and the 67-D feature with its visibility mask.
#include <gtest/gtest.h>

#include <cmath>

#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::mocap {
namespace {

const MarkerSet& set() {
  static const MarkerSet s = loadMarkerSet(defaultMarkerSetPath());
  return s;
}

MarkerSequence clip(Motion m, const Pose& placement = Pose::identity()) {
  SynthesisOptions o;
  o.motion = m;
  o.variation.placement = placement;
  return synthesize(o, set());
}

TEST(Features, HasSixtySevenDimensionsAndStartsAtTheIdentity) {
  const FeatureSequence f = extractFeatures(clip(Motion::ByeBye), set());
  EXPECT_EQ(f.dims, 67);
  EXPECT_FALSE(f.baseModel.fallback);
  EXPECT_EQ(f.baseModel.referenceFrame, 0);
  EXPECT_LT(f.values.col(0).head<3>().norm(), 1e-9);
  EXPECT_LT((f.values.col(0).segment<4>(3) - Eigen::Vector4d(1, 0, 0, 0)).norm(), 1e-9);
  for (int d = 0; d < 67; ++d) EXPECT_TRUE(f.observed(d, 0));
}

TEST(Features, AreInvariantToWhereThePersonStands) {
  Vector6d xi;
  xi << 1.2, -0.7, 0.0, 0.0, 0.0, 2.1;
  const FeatureSequence a = extractFeatures(clip(Motion::LeaningLeft), set());
  const FeatureSequence b = extractFeatures(clip(Motion::LeaningLeft, expSE3(xi)), set());
  ASSERT_EQ(a.frames(), b.frames());
  EXPECT_LT((a.values - b.values).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Features, SquatLowersTheBaseRelativeToItsInitialPose) {
  const FeatureSequence f = extractFeatures(clip(Motion::Squat), set());
  EXPECT_LT(f.values.row(2).minCoeff(), -0.30);  // pelvis 35 cm down at the bottom
  EXPECT_NEAR(f.values(2, f.frames() - 1), 0.0, 0.01);
}

TEST(Features, MarkersAreInTheCurrentBaseFrame) {
  // In a forward bow the pelvis pitches, yet the hanging hands stay below it in its frame.
  const MarkerSequence seq = clip(Motion::ForwardBow);
  const FeatureSequence f = extractFeatures(seq, set());
  const int mid = f.frames() / 2;
  const int rh = 18;  // r_hand is upper-body marker 18
  const Eigen::Vector3d world = seq.position(mid, set().index("r_hand"));
  const Eigen::Vector3d expected = f.basePose[static_cast<std::size_t>(mid)].inverse() * world;
  EXPECT_LT((f.values.col(mid).segment<3>(7 + 3 * rh) - expected).norm(), 1e-12);
}

TEST(Features, MissingMarkersStayMissing) {
  MarkerSequence seq = clip(Motion::RightHandHighFive);
  const int k = set().index("r_elbow");
  for (int fr = 10; fr < 20; ++fr) {
    seq.visible[static_cast<std::size_t>(fr * seq.markerCount() + k)] = 0;
    seq.positions.col(fr * seq.markerCount() + k).setConstant(std::nan(""));
  }
  const FeatureSequence f = extractFeatures(seq, set());
  const int dim = 7 + 3 * 10;  // r_elbow is upper-body marker 10
  EXPECT_FALSE(f.observed(dim, 15));
  EXPECT_TRUE(std::isnan(f.values(dim, 15)));
  EXPECT_TRUE(f.observed(dim, 25));
  EXPECT_TRUE(f.observed(dim + 3, 15));
  EXPECT_TRUE(f.observed(0, 15));
}

TEST(Features, BaseFitsWithThreeOfFourPelvisMarkersAndFailsWithFewer) {
  MarkerSequence seq = clip(Motion::ByeBye);
  auto hide = [&](const char* id, int fr) {
    const int k = set().index(id);
    seq.visible[static_cast<std::size_t>(fr * seq.markerCount() + k)] = 0;
  };
  hide("pelvis_lf", 30);
  hide("pelvis_lf", 40);
  hide("pelvis_rf", 40);
  const FeatureSequence f = extractFeatures(seq, set());
  EXPECT_TRUE(f.baseValid[30]);
  EXPECT_FALSE(f.baseValid[40]);
  for (int d = 0; d < 67; ++d) EXPECT_FALSE(f.observed(d, 40));
}

TEST(Features, FallsBackToTheTrunkWithoutPelvisMarkers) {
  MarkerSequence seq = clip(Motion::ByeBye);
  for (const char* id : {"pelvis_lf", "pelvis_rf", "pelvis_lb", "pelvis_rb"}) {
    const int k = set().index(id);
    for (int fr = 0; fr < seq.frameCount(); ++fr)
      seq.visible[static_cast<std::size_t>(fr * seq.markerCount() + k)] = 0;
  }
  const FeatureSequence f = extractFeatures(seq, set());
  EXPECT_TRUE(f.baseModel.fallback);
  EXPECT_TRUE(f.baseValid.back());
}

TEST(Features, QuaternionSignIsContinuousThroughAFullTurn) {
  // Turn the person once about the vertical: w changes sign half-way, q must not jump.
  MarkerSequence seq = clip(Motion::HomePositioning);
  const int n = seq.frameCount();
  for (int fr = 0; fr < n; ++fr) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(2.0 * M_PI * fr / (n - 1), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (int k = 0; k < seq.markerCount(); ++k) {
      const auto c = static_cast<Eigen::Index>(fr) * seq.markerCount() + k;
      seq.positions.col(c) = R * seq.positions.col(c);
    }
  }
  const FeatureSequence f = extractFeatures(seq, set());
  for (int fr = 1; fr < n; ++fr) {
    EXPECT_GT(f.values.col(fr).segment<4>(3).dot(f.values.col(fr - 1).segment<4>(3)), 0.9) << fr;
  }
  EXPECT_LT(f.values(3, n - 1), -0.99);  // a full turn: q = -identity, continuous with the start
}

TEST(Features, ContinuousQuaternionFlipsIntoTheHemisphere) {
  EXPECT_EQ(continuousQuaternion({-1, 0, 0, 0}, {1, 0, 0, 0}), Eigen::Vector4d(1, 0, 0, 0));
  EXPECT_EQ(continuousQuaternion({0.5, 0.5, 0.5, 0.5}, {1, 0, 0, 0}),
            Eigen::Vector4d(0.5, 0.5, 0.5, 0.5));
}

}  // namespace
}  // namespace mimetic::mocap

namespace mimetic::mocap {
namespace {

// The live extractor gives the batch features frame by frame, and reanchor() restarts the base
// motion from the next frame, as a training clip starts at its own initial pose.
TEST(OnlineFeatures, EqualTheBatchFeaturesAndReanchorRestartsTheBaseMotion) {
  SynthesisOptions o = randomSubject(Motion::RightHandHighFive, 4);
  o.variation.occlusionRate = 0.1;  // hidden markers stay missing in both
  const MarkerSequence seq = synthesize(o, loadMarkerSet(defaultMarkerSetPath()));
  const MarkerSet set = loadMarkerSet(defaultMarkerSetPath());
  const FeatureSequence batch = extractFeatures(seq, set);
  ASSERT_EQ(batch.baseModel.referenceFrame, 0);
  OnlineFeatureExtractor online(set);
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(seq.markerCount()));
  std::vector<std::uint8_t> vis(p.size());
  std::vector<double> values(static_cast<std::size_t>(online.dims()));
  std::vector<std::uint8_t> mask(values.size());
  double worst = 0.0;
  for (int f = 0; f < seq.frameCount(); ++f) {
    for (int k = 0; k < seq.markerCount(); ++k) {
      p[static_cast<std::size_t>(k)] = seq.position(f, k);
      vis[static_cast<std::size_t>(k)] = seq.isVisible(f, k) ? 1 : 0;
    }
    if (f == seq.frameCount() / 2) online.reanchor();
    const bool fitted = online.update(p.data(), vis.data(), values.data(), mask.data());
    ASSERT_EQ(fitted, batch.baseValid[static_cast<std::size_t>(f)] != 0) << f;
    if (!fitted) continue;
    for (int d = 0; d < online.dims(); ++d) {
      ASSERT_EQ(mask[static_cast<std::size_t>(d)] != 0, batch.observed(d, f)) << f << " " << d;
      if (d < kBaseFeatureDims && f >= seq.frameCount() / 2) continue;  // re-anchored
      if (batch.observed(d, f)) {
        worst = std::max(worst, std::abs(values[static_cast<std::size_t>(d)] - batch.values(d, f)));
      }
    }
    if (f == seq.frameCount() / 2) {
      // The first frame after reanchor() is the new initial pose: no base motion yet.
      EXPECT_LT(Eigen::Map<const Eigen::Vector3d>(values.data()).norm(), 1e-9);
      EXPECT_NEAR(values[3], 1.0, 1e-9);
    }
  }
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace mimetic::mocap
