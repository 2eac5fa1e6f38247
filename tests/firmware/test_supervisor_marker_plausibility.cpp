// The marker software safety layer on synthetic rigid bodies: a detached marker, a swapped
// pair, a jump, a missing marker, re-admission after K frames, learned references, the
// ambiguous two-marker body, bad input and configuration, and allocation-freedom.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "alloc_guard.hpp"
#include "mimetic/firmware/supervisor/marker_plausibility.hpp"

namespace sv = mimetic::firmware::supervisor;
using Eigen::Vector3d;

namespace {

constexpr std::size_t kMarkers = 13;
constexpr std::uint64_t bit(std::size_t i) {
  return 1ULL << i;
}

// Four rigid bodies moving independently (a few mm and mrad per 10 ms frame) and one free
// marker: torso 0-3, right arm 4-6, left arm 7-9, head 10 (no body), a two-marker body 11-12.
struct Scene {
  struct Body {
    Vector3d base;
    Vector3d velocity;  // [m/frame]
    Vector3d axis;
    double rate;  // [rad/frame]
  };
  std::array<Body, 5> bodies{{
      {{0.0, 0.0, 1.2}, {0.002, 0.0, 0.0}, Vector3d::UnitZ(), 0.004},
      {{0.3, -0.2, 1.3}, {0.0, 0.003, -0.001}, Vector3d(1, 1, 0).normalized(), 0.01},
      {{0.3, 0.2, 1.3}, {-0.001, 0.002, 0.001}, Vector3d(0, 1, 1).normalized(), -0.008},
      {{0.0, 0.0, 1.6}, {0.001, 0.001, 0.0}, Vector3d::UnitX(), 0.0},
      {{-0.3, 0.0, 1.0}, {0.0, -0.002, 0.0}, Vector3d::UnitY(), 0.006},
  }};
  std::array<std::size_t, kMarkers> bodyOf{0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 4, 4};
  std::array<Vector3d, kMarkers> offset{{{0, 0, 0},
                                         {0.20, 0, 0},
                                         {0, 0.25, 0},
                                         {0.10, 0.10, 0.15},
                                         {0, 0, 0},
                                         {0.15, 0.02, 0},
                                         {0.05, 0.12, 0.03},
                                         {0, 0, 0},
                                         {0.14, -0.03, 0.01},
                                         {0.04, -0.11, 0.05},
                                         {0, 0, 0},
                                         {0, 0, 0},
                                         {0.10, 0, 0}}};

  std::array<Vector3d, kMarkers> frame(int t) const {
    std::array<Vector3d, kMarkers> p;
    for (std::size_t i = 0; i < kMarkers; ++i) {
      const Body& b = bodies[bodyOf[i]];
      const Eigen::AngleAxisd r(b.rate * t, b.axis);
      p[i] = b.base + b.velocity * t + r * offset[i];
    }
    return p;
  }
};

sv::MarkerPlausibilityConfig sceneConfig() {
  sv::MarkerPlausibilityConfig c;
  c.markerCount = kMarkers;
  const std::array<std::uint8_t, kMarkers> body{0, 0, 0, 0, 1, 1, 1, 2, 2, 2, sv::kNoBody, 3, 3};
  std::copy(body.begin(), body.end(), c.body.begin());
  c.distanceToleranceM = 0.02;
  c.jumpLimitM = 0.10;
  c.readmitFrames = 10;
  return c;
}

std::unique_ptr<sv::MarkerPlausibility> givenReferences(const Scene& scene,
                                                        sv::MarkerPlausibilityConfig c) {
  auto checker = std::make_unique<sv::MarkerPlausibility>(c);
  const auto pose = scene.frame(0);
  EXPECT_TRUE(checker->setReferencePose(pose.data(), kMarkers));
  return checker;
}

using Modifier = std::function<void(int t, std::array<Vector3d, kMarkers>&, bool* visible)>;

// Runs frames [from, to) through the checker; `modify` may corrupt a frame; `expect` sees each.
void run(sv::MarkerPlausibility& checker, const Scene& scene, int from, int to,
         const Modifier& modify,
         const std::function<void(int t, const sv::ExclusionMask&)>& expect) {
  for (int t = from; t < to; ++t) {
    auto p = scene.frame(t);
    std::array<bool, kMarkers> visible;
    visible.fill(true);
    if (modify) modify(t, p, visible.data());
    sv::ExclusionMask out;
    const auto status = checker.check(p.data(), visible.data(), kMarkers, out);
    EXPECT_NE(status, sv::PlausibilityStatus::BadInput);
    SCOPED_TRACE(testing::Message() << "frame " << t);
    expect(t, out);
  }
}

}  // namespace

TEST(MarkerPlausibility, RigidMotionExcludesNothing) {
  const Scene scene;
  auto checker = givenReferences(scene, sceneConfig());
  EXPECT_EQ(checker->pairCount(), 6U + 3U + 3U + 1U);
  run(*checker, scene, 0, 100, nullptr, [](int, const sv::ExclusionMask& m) {
    EXPECT_EQ(m.implausible, 0U);
    EXPECT_EQ(m.excluded, 0U);
    EXPECT_EQ(m.missing, 0U);
    EXPECT_EQ(m.usableCount(), kMarkers);
  });
}

TEST(MarkerPlausibility, DetachedMarkerIsExcludedAndOnlyIt) {
  const Scene scene;
  for (const std::size_t detached : {std::size_t{2}, std::size_t{5}}) {  // torso, arm
    SCOPED_TRACE(detached);
    auto checker = givenReferences(scene, sceneConfig());
    const Modifier detach = [detached](int t, auto& p, bool*) {
      if (t >= 10) p[detached] += Vector3d(0.0, 0.0, -0.05);  // slipped 5 cm
    };
    run(*checker, scene, 0, 40, detach, [detached](int t, const sv::ExclusionMask& m) {
      const std::uint64_t expected = t >= 10 ? bit(detached) : 0U;
      EXPECT_EQ(m.inconsistent, expected);
      EXPECT_EQ(m.jumped, 0U);  // 5 cm is below the jump limit: the distance test caught it
      EXPECT_EQ(m.excluded, expected);
      EXPECT_FALSE(m.isUsable(detached) && t >= 10);
    });
  }
}

TEST(MarkerPlausibility, SwappedPairIsExcludedByDistancesAlone) {
  const Scene scene;
  auto config = sceneConfig();
  config.jumpLimitM = 10.0;  // take the jump test out: the distances must find the swap
  auto checker = givenReferences(scene, config);
  const Modifier swap = [](int t, auto& p, bool*) {
    if (t >= 10) std::swap(p[4], p[7]);  // right and left arm markers mislabeled
  };
  run(*checker, scene, 0, 30, swap, [](int t, const sv::ExclusionMask& m) {
    const std::uint64_t expected = t >= 10 ? bit(4) | bit(7) : 0U;
    EXPECT_EQ(m.inconsistent, expected);
    EXPECT_EQ(m.excluded, expected);
  });
}

TEST(MarkerPlausibility, SwappedPairAlsoJumps) {
  const Scene scene;
  auto checker = givenReferences(scene, sceneConfig());
  const Modifier swap = [](int t, auto& p, bool*) {
    if (t >= 10) std::swap(p[4], p[7]);
  };
  run(*checker, scene, 0, 12, swap, [](int t, const sv::ExclusionMask& m) {
    EXPECT_EQ(m.jumped, t == 10 ? bit(4) | bit(7) : 0U);
    EXPECT_EQ(m.excluded, t >= 10 ? bit(4) | bit(7) : 0U);
  });
}

TEST(MarkerPlausibility, JumpIsExcluded) {
  const Scene scene;
  auto checker = givenReferences(scene, sceneConfig());
  // The free head marker (no distance test) jumps 30 cm at frame 10 and stays there.
  const Modifier jump = [](int t, auto& p, bool*) {
    if (t >= 10) p[10] += Vector3d(0.3, 0.0, 0.0);
  };
  run(*checker, scene, 0, 30, jump, [](int t, const sv::ExclusionMask& m) {
    EXPECT_EQ(m.jumped, t == 10 ? bit(10) : 0U);
    EXPECT_EQ(m.inconsistent, 0U);
    // Excluded from the jump until it has been plausible for K = 10 frames (11..20).
    EXPECT_EQ(m.isExcluded(10), t >= 10 && t < 20);
  });
}

TEST(MarkerPlausibility, AMoveOverSeveralFrameIntervalsIsNoJump) {
  // The free head marker moves 25 cm between two checked frames: a jump if they are one
  // interval (10 ms) apart, a plausible 10 m/s if three lay between them (40 ms: the loop
  // stalled and took only the newest); not if they were 20 ms apart.
  const Scene scene;
  for (const auto& [seconds, jumps] : {std::pair{0.0, true}, std::pair{0.01, true},
                                       std::pair{0.02, true}, std::pair{0.04, false}}) {
    SCOPED_TRACE(testing::Message() << seconds << " s apart");
    auto checker = givenReferences(scene, sceneConfig());
    std::array<bool, kMarkers> visible;
    visible.fill(true);
    sv::ExclusionMask out;
    auto p = scene.frame(0);
    checker->check(p.data(), visible.data(), kMarkers, out);
    p[10] += Vector3d(0.25, 0.0, 0.0);
    checker->check(p.data(), visible.data(), kMarkers, out, seconds);
    EXPECT_EQ(out.jumped, jumps ? bit(10) : 0U);
  }
}

TEST(MarkerPlausibility, MissingMarkerIsNotImplausible) {
  const Scene scene;
  auto checker = givenReferences(scene, sceneConfig());
  const Modifier hide = [](int t, auto& p, bool* visible) {
    if (t >= 10 && t < 20) {
      visible[1] = false;
      visible[10] = false;
      p[1] = Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // must not be read
      p[10] = Vector3d::Constant(1e6);
    }
  };
  run(*checker, scene, 0, 40, hide, [](int t, const sv::ExclusionMask& m) {
    const bool hidden = t >= 10 && t < 20;
    EXPECT_EQ(m.missing, hidden ? bit(1) | bit(10) : 0U);
    EXPECT_EQ(m.implausible, 0U);
    EXPECT_EQ(m.excluded, 0U);
    EXPECT_EQ(m.usableCount(), hidden ? kMarkers - 2 : kMarkers);
  });
}

TEST(MarkerPlausibility, ReadmittedAfterKPlausibleFrames) {
  const Scene scene;
  auto config = sceneConfig();
  config.readmitFrames = 7;
  auto checker = givenReferences(scene, config);
  // Marker 5 detached during frames 10..14, back in place from 15; invisible at 17 and 18.
  const Modifier loose = [](int t, auto& p, bool* visible) {
    if (t >= 10 && t < 15) p[5] += Vector3d(0.04, 0.0, 0.0);
    if (t == 17 || t == 18) visible[5] = false;
  };
  run(*checker, scene, 0, 40, loose, [](int t, const sv::ExclusionMask& m) {
    EXPECT_EQ(m.inconsistent, (t >= 10 && t < 15) ? bit(5) : 0U);
    // Plausible at 15 and 16; invisible 17-18 restarts the run; 19..25 are the K = 7 frames.
    EXPECT_EQ(m.isExcluded(5), t >= 10 && t < 25) << t;
    EXPECT_EQ(m.excluded & ~bit(5), 0U);
  });
}

TEST(MarkerPlausibility, LearnedReferencesMatchTheBodiesAndDetectDetachment) {
  Scene scene;
  for (auto& b : scene.bodies) b.velocity.setZero();  // calibration pose held still...
  auto config = sceneConfig();
  config.learnFrames = 20;
  sv::MarkerPlausibility checker(config);
  EXPECT_TRUE(checker.learning());
  EXPECT_LT(checker.referenceDistance(0, 1), 0.0);
  int learningFrames = 0;
  for (int t = 0; t < 20; ++t) {
    auto p = scene.frame(t);  // ...apart from the slow rotation, which keeps distances
    std::array<bool, kMarkers> visible;
    visible.fill(true);
    if (t < 5) visible[3] = false;  // seen in 15 of the 20 frames
    sv::ExclusionMask m;
    if (checker.check(p.data(), visible.data(), kMarkers, m) == sv::PlausibilityStatus::Learning) {
      ++learningFrames;
    }
  }
  EXPECT_EQ(learningFrames, 20);
  EXPECT_FALSE(checker.learning());
  EXPECT_EQ(checker.unsteadyLearnedPairs(), 0U);
  EXPECT_NEAR(checker.referenceDistance(0, 1), 0.20, 1e-9);
  EXPECT_NEAR(checker.referenceDistance(3, 0), std::sqrt(0.01 + 0.01 + 0.0225), 1e-9);
  EXPECT_LT(checker.referenceDistance(0, 4), 0.0);  // different bodies: not a pair
  run(
      checker, scene, 20, 40,
      [](int t, auto& p, bool*) {
        if (t >= 30) p[8] += Vector3d(0.0, 0.06, 0.0);
      },
      [](int t, const sv::ExclusionMask& m) { EXPECT_EQ(m.inconsistent, t >= 30 ? bit(8) : 0U); });
}

TEST(MarkerPlausibility, UnsteadyCalibrationIsReported) {
  const Scene scene;
  auto config = sceneConfig();
  config.learnFrames = 10;
  sv::MarkerPlausibility checker(config);
  run(
      checker, scene, 0, 10,
      [](int t, auto& p, bool*) { p[6] += Vector3d(0.005 * t, 0.0, 0.0); },  // sliding marker
      [](int, const sv::ExclusionMask& m) { EXPECT_EQ(m.implausible, 0U); });
  EXPECT_EQ(checker.unsteadyLearnedPairs(), 2U);  // 4-6 and 5-6
  checker.relearn();
  EXPECT_TRUE(checker.learning());
  EXPECT_EQ(checker.unsteadyLearnedPairs(), 0U);
}

TEST(MarkerPlausibility, TwoMarkerBodyWithAWrongDistanceExcludesBoth) {
  const Scene scene;
  auto checker = givenReferences(scene, sceneConfig());
  run(
      *checker, scene, 0, 15,
      [](int t, auto& p, bool*) {
        if (t >= 5) p[12] += Vector3d(0.05, 0.0, 0.0);
      },
      [](int t, const sv::ExclusionMask& m) {
        EXPECT_EQ(m.inconsistent, t >= 5 ? bit(11) | bit(12) : 0U);  // which one? can't tell
      });
}

// Two bad markers out of three leave no consistent pair: the whole body is excluded (no
// majority to trust), rather than guessing.
TEST(MarkerPlausibility, TwoBadMarkersOfThreeExcludeTheWholeBody) {
  const Scene scene;
  auto checker = givenReferences(scene, sceneConfig());
  run(
      *checker, scene, 0, 3,
      [](int t, auto& p, bool*) {
        if (t >= 1) {
          p[5] += Vector3d(0.08, 0.0, 0.0);  // all three pair distances off by > 3 cm
          p[6] += Vector3d(0.0, 0.0, 0.08);
        }
      },
      [](int t, const sv::ExclusionMask& m) {
        EXPECT_EQ(m.inconsistent, t >= 1 ? bit(4) | bit(5) | bit(6) : 0U);
      });
}

TEST(MarkerPlausibility, NonFiniteVisiblePositionIsImplausible) {
  const Scene scene;
  auto checker = givenReferences(scene, sceneConfig());
  run(
      *checker, scene, 0, 3,
      [](int t, auto& p, bool*) {
        if (t == 1) p[0].x() = std::numeric_limits<double>::infinity();
      },
      [](int t, const sv::ExclusionMask& m) {
        EXPECT_EQ(m.jumped, t == 1 ? bit(0) : 0U);
        EXPECT_EQ(m.inconsistent, 0U);  // the others are not blamed for it
        EXPECT_EQ(m.isExcluded(0), t >= 1);
      });
}

TEST(MarkerPlausibility, BadInputExcludesEverything) {
  const Scene scene;
  auto checker = givenReferences(scene, sceneConfig());
  auto p = scene.frame(0);
  std::array<bool, kMarkers> visible;
  visible.fill(true);
  sv::ExclusionMask m;
  EXPECT_EQ(checker->check(p.data(), visible.data(), kMarkers - 1, m),
            sv::PlausibilityStatus::BadInput);
  EXPECT_EQ(m.excluded, bit(kMarkers) - 1);
  EXPECT_EQ(m.usable, 0U);
  EXPECT_EQ(checker->check(nullptr, visible.data(), kMarkers, m), sv::PlausibilityStatus::BadInput);
  EXPECT_EQ(checker->check(p.data(), nullptr, kMarkers, m), sv::PlausibilityStatus::BadInput);
  EXPECT_EQ(checker->check(p.data(), visible.data(), kMarkers, m), sv::PlausibilityStatus::Ok);
  EXPECT_EQ(m.excluded, 0U);
}

TEST(MarkerPlausibility, ReferenceSettersRejectNonPairsAndBadValues) {
  sv::MarkerPlausibility checker(sceneConfig());
  EXPECT_TRUE(checker.setReferenceDistance(1, 0, 0.2));
  EXPECT_DOUBLE_EQ(checker.referenceDistance(0, 1), 0.2);
  EXPECT_FALSE(checker.setReferenceDistance(0, 4, 0.2));    // different bodies
  EXPECT_FALSE(checker.setReferenceDistance(2, 2, 0.0));    // same marker
  EXPECT_FALSE(checker.setReferenceDistance(10, 11, 0.1));  // kNoBody
  EXPECT_FALSE(checker.setReferenceDistance(0, 1, -0.1));
  EXPECT_FALSE(checker.setReferenceDistance(0, 1, std::nan("")));
  EXPECT_FALSE(checker.setReferenceDistance(0, 99, 0.1));
  const Scene scene;
  auto pose = scene.frame(0);
  EXPECT_FALSE(checker.setReferencePose(nullptr, kMarkers));
  EXPECT_FALSE(checker.setReferencePose(pose.data(), kMarkers + 1));
  pose[3].y() = std::nan("");
  EXPECT_FALSE(checker.setReferencePose(pose.data(), kMarkers));
}

TEST(MarkerPlausibility, EveryInvalidConfigurationFieldIsNamedAndThrows) {
  struct Bad {
    std::function<void(sv::MarkerPlausibilityConfig&)> mutate;
    const char* field;
  };
  const Bad cases[] = {
      {[](auto& c) { c.markerCount = 0; }, "markerCount"},
      {[](auto& c) { c.markerCount = sv::kMaxMarkers + 1; }, "markerCount"},
      {[](auto& c) { c.distanceToleranceM = 0.0; }, "distanceToleranceM"},
      {[](auto& c) { c.distanceToleranceM = INFINITY; }, "distanceToleranceM"},
      {[](auto& c) { c.jumpLimitM = -1.0; }, "jumpLimitM"},
      {[](auto& c) { c.readmitFrames = 0; }, "readmitFrames"},
      {[](auto& c) { c.framePeriodS = 0.0; }, "framePeriodS"},
      {[](auto& c) { c.framePeriodS = NAN; }, "framePeriodS"},
  };
  for (const auto& bad : cases) {
    auto c = sceneConfig();
    bad.mutate(c);
    const char* error = sv::MarkerPlausibility::validate(c);
    ASSERT_NE(error, nullptr) << bad.field;
    EXPECT_EQ(std::string(error).rfind(bad.field, 0), 0U) << error;
    EXPECT_THROW(sv::MarkerPlausibility{c}, std::invalid_argument) << bad.field;
  }
  EXPECT_EQ(sv::MarkerPlausibility::validate(sceneConfig()), nullptr);
}

TEST(MarkerPlausibility, SixtyFourMarkersOnOneBodyStillFindTheDetachedOne) {
  sv::MarkerPlausibilityConfig c;
  c.markerCount = sv::kMaxMarkers;
  c.body.fill(0);
  auto checker = std::make_unique<sv::MarkerPlausibility>(c);
  EXPECT_EQ(checker->pairCount(), sv::kMaxMarkerPairs);
  std::array<Vector3d, sv::kMaxMarkers> p;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = Vector3d(0.05 * static_cast<double>(i % 8), 0.07 * static_cast<double>(i >> 3U),
                    0.01 * static_cast<double>(i % 3));
  }
  ASSERT_TRUE(checker->setReferencePose(p.data(), p.size()));
  std::array<bool, sv::kMaxMarkers> visible;
  visible.fill(true);
  p[63] += Vector3d(0.0, 0.0, 0.08);
  sv::ExclusionMask m;
  EXPECT_EQ(checker->check(p.data(), visible.data(), p.size(), m), sv::PlausibilityStatus::Ok);
  EXPECT_EQ(m.inconsistent, bit(63));
  EXPECT_EQ(m.usableCount(), 63U);
}

TEST(MarkerPlausibility, CheckIsAllocationFree) {
  const Scene scene;
  auto config = sceneConfig();
  config.learnFrames = 5;
  sv::MarkerPlausibility checker(config);
  std::array<std::array<Vector3d, kMarkers>, 60> frames;
  for (int t = 0; t < 60; ++t) {
    frames[static_cast<std::size_t>(t)] = scene.frame(t);
    if (t >= 20) frames[static_cast<std::size_t>(t)][2] += Vector3d(0.0, 0.05, 0.0);
    if (t >= 30)
      std::swap(frames[static_cast<std::size_t>(t)][4], frames[static_cast<std::size_t>(t)][7]);
    if (t == 40) frames[static_cast<std::size_t>(t)][10] += Vector3d(1.0, 0.0, 0.0);
  }
  std::array<bool, kMarkers> visible;
  visible.fill(true);
  sv::ExclusionMask m;
  std::uint64_t flagged = 0;
  mimetic::test::AllocGuard guard;
  for (auto& f : frames) {
    visible[1] = (&f - frames.data()) % 7 != 0;
    (void)checker.check(f.data(), visible.data(), kMarkers, m);
    flagged |= m.implausible;
  }
  EXPECT_EQ(guard.allocations(), 0U);
  EXPECT_EQ(flagged, bit(2) | bit(4) | bit(7) | bit(10));
}
