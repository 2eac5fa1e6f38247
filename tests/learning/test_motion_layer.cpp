// The motion-primitive layer of the interaction experiment (sec. 4.5, 6.4): the twelve motion
// primitives trained from 5 synthetic people each, recognized online frame by frame on people
// never seen (complete and with 20 % of the markers hidden), the eleven motions of sec. 6.2 (not
// in the library) reported Unknown, a chained stream without Home Positioning followed within a
// bounded latency, the library's files round-tripped, and update() allocation-free.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "mimetic/learning/hmm/observations.hpp"
#include "mimetic/learning/interaction/motion_layer.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"
#include "mimetic/loader/config_error.hpp"

namespace mimetic::interaction {
namespace {

using mocap::Motion;
using Index = Eigen::Index;

// Training uses seeds 1..5, calibration 6..8 (the library's defaults); the test people start
// far from both.
constexpr unsigned kFirstTestSeed = 200;
constexpr int kTestPeople = 10;  // per motion: 12 x 10 = 120 known clips, 11 x 10 unknown

const mocap::MarkerSet& markerSet() {
  static const mocap::MarkerSet s = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  return s;
}

const MotionPrimitiveLibrary& library() {
  static const MotionPrimitiveLibrary lib = [] {
    const auto start = std::chrono::steady_clock::now();
    MotionPrimitiveLibrary l = MotionPrimitiveLibrary::train();
    std::printf("training + calibrating %d primitives: %.2f s\n", l.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    for (int m = 0; m < l.size(); ++m) {
      const ThresholdCalibration& c = l.calibration()[static_cast<std::size_t>(m)];
      std::printf(
          "  %-28s %3d iterations  own score: median %6.3f, q %6.3f -> threshold %6.3f "
          "(%d frames)\n",
          mocap::motionName(l.motions()[static_cast<std::size_t>(m)]),
          l.primitives()[static_cast<std::size_t>(m)].training.iterations, c.median, c.quantile,
          c.threshold, c.frames);
    }
    return l;
  }();
  return lib;
}

hmm::Sequence clip(Motion m, unsigned seed, double hidden = 0.0) {
  hmm::Sequence s = library().observations(mocap::extractFeatures(
      mocap::synthesize(mocap::randomSubject(m, seed), markerSet()), markerSet()));
  if (hidden > 0.0) {
    std::mt19937_64 rng(seed);
    s = hmm::hideMarkers(std::move(s), hidden, rng);
  }
  return s;
}

struct ClipResult {
  int finalLabel = -1;
  MotionVerdict finalVerdict = MotionVerdict::Pending;
  int framesRight = 0;    // reported Known with the right label
  int framesUnknown = 0;  // reported Unknown
  int frames = 0;
  int switches = 0;  // changes of the reported verdict/label after the first report
};

ClipResult run(OnlineMotionRecognizer& r, const hmm::Sequence& s, int label) {
  r.reset();
  ClipResult c;
  MotionVerdict lastVerdict = MotionVerdict::Pending;
  int lastLabel = -1;
  for (int t = 0; t < s.frames(); ++t) {
    const MotionEstimate& e = r.update(s, t);
    c.framesRight += e.verdict == MotionVerdict::Known && e.label == label ? 1 : 0;
    c.framesUnknown += e.verdict == MotionVerdict::Unknown ? 1 : 0;
    if (lastVerdict != MotionVerdict::Pending &&
        (e.verdict != lastVerdict || e.label != lastLabel)) {
      ++c.switches;
    }
    lastVerdict = e.verdict;
    lastLabel = e.label;
  }
  c.frames = s.frames();
  c.finalLabel = r.estimate().label;
  c.finalVerdict = r.estimate().verdict;
  return c;
}

struct KnownSummary {
  double endAccuracy = 0.0;    // clips whose last reported label is right
  double mostAccuracy = 0.0;   // clips right at the end and for more than half their frames
  double frameAccuracy = 0.0;  // frames with the right label, over all frames
  double unknownFrames = 0.0;  // frames reported Unknown
  double switchesPerClip = 0.0;
};

KnownSummary knownMotions(double hidden) {
  OnlineMotionRecognizer r(library());
  const auto& motions = mocap::interactionMotions();
  const auto n = static_cast<Index>(motions.size());
  Eigen::MatrixXi confusion = Eigen::MatrixXi::Zero(n, n + 1);  // last column: Unknown/none
  int end = 0, most = 0, clips = 0;
  long right = 0, unknown = 0, frames = 0, switches = 0;
  for (Motion m : motions) {
    const int label = motionLabel(m);
    for (int p = 0; p < kTestPeople; ++p) {
      const ClipResult c =
          run(r, clip(m, kFirstTestSeed + static_cast<unsigned>(p), hidden), label);
      ++confusion(label, c.finalVerdict == MotionVerdict::Known ? c.finalLabel : n);
      end += c.finalLabel == label ? 1 : 0;
      most += c.finalLabel == label && 2 * c.framesRight > c.frames ? 1 : 0;
      right += c.framesRight;
      unknown += c.framesUnknown;
      frames += c.frames;
      switches += c.switches;
      ++clips;
    }
  }
  std::printf(
      "%.0f %% markers hidden: final label right in %d / %d clips, right at the end and "
      "for most frames in %d / %d; frames right %.1f %%, reported unknown %.1f %%, "
      "%.2f label switches per clip\n",
      100.0 * hidden, end, clips, most, clips,
      100.0 * static_cast<double>(right) / static_cast<double>(frames),
      100.0 * static_cast<double>(unknown) / static_cast<double>(frames),
      static_cast<double>(switches) / clips);
  std::printf("%-28s final label (columns in label order, last = unknown/pending)\n", "motion");
  for (Index i = 0; i < n; ++i) {
    std::printf("%-28s", mocap::motionName(motions[static_cast<std::size_t>(i)]));
    for (Index k = 0; k <= n; ++k) std::printf(" %2d", confusion(i, k));
    std::printf("\n");
  }
  KnownSummary s;
  s.endAccuracy = static_cast<double>(end) / clips;
  s.mostAccuracy = static_cast<double>(most) / clips;
  s.frameAccuracy = static_cast<double>(right) / static_cast<double>(frames);
  s.unknownFrames = static_cast<double>(unknown) / static_cast<double>(frames);
  s.switchesPerClip = static_cast<double>(switches) / clips;
  return s;
}

TEST(MotionLayer, LibraryHoldsTheTwelvePrimitivesInLabelOrder) {
  const MotionPrimitiveLibrary& lib = library();
  ASSERT_EQ(lib.size(), 12);
  for (int m = 0; m < lib.size(); ++m) {
    EXPECT_EQ(lib.labels()[static_cast<std::size_t>(m)], m);
    EXPECT_EQ(lib.modelOfLabel(m), m);
    EXPECT_EQ(lib.models()[static_cast<std::size_t>(m)].states(), 20);
    EXPECT_EQ(lib.models()[static_cast<std::size_t>(m)].topology, hmm::Topology::Periodic);
  }
  EXPECT_EQ(lib.labels()[static_cast<std::size_t>(motionLabel(Motion::HomePositioning))],
            motionLabel(Motion::HomePositioning));
  EXPECT_EQ(lib.dims(), 67);
  EXPECT_EQ(lib.modelOfLabel(12), -1);
}

TEST(MotionLayer, RecognizesFreshPeopleOnline) {
  const KnownSummary s = knownMotions(0.0);
  // Measured 103 / 120 (85.8 %; final label right in 107 / 120), BELOW the 95 % target: the
  // misses are Home Positioning read as High Ten, Fist Hitting Request as the low-five/fist
  // answers, and the answers' return phases (see the report). Bound at what is measured so a
  // regression fails.
  EXPECT_GE(s.mostAccuracy, 0.85);
  EXPECT_GE(s.endAccuracy, 0.88);
  EXPECT_LT(s.unknownFrames, 0.01);  // measured 0.0 %
}

TEST(MotionLayer, RecognizesWithTwentyPercentOfMarkersHidden) {
  const KnownSummary s = knownMotions(0.2);
  // Measured 105 / 120 (87.5 %; final label right in 109 / 120), below the 90 % target for the
  // same reasons; hiding markers costs nothing measurable thanks to the per-observed-element
  // score.
  EXPECT_GE(s.mostAccuracy, 0.87);
  EXPECT_GE(s.endAccuracy, 0.9);
  EXPECT_LT(s.unknownFrames, 0.01);  // measured 0.0 %
}

TEST(MotionLayer, MotionsOutsideTheLibraryAreUnknown) {
  OnlineMotionRecognizer r(library());
  long unknown = 0, frames = 0;
  int majority = 0, clips = 0;
  for (Motion m : mocap::recognitionMotions()) {
    long mu = 0, mf = 0;
    int mm = 0;
    for (int p = 0; p < kTestPeople; ++p) {
      const ClipResult c = run(r, clip(m, kFirstTestSeed + static_cast<unsigned>(p)), -1);
      mu += c.framesUnknown;
      (void)0;
      mf += c.frames;
      mm += 2 * c.framesUnknown > c.frames ? 1 : 0;
    }
    std::printf("%-28s unknown in %5.1f %% of frames, majority unknown in %2d / %d clips\n",
                mocap::motionName(m), 100.0 * static_cast<double>(mu) / static_cast<double>(mf), mm,
                kTestPeople);
    unknown += mu;
    frames += mf;
    majority += mm;
    clips += kTestPeople;
  }
  const double rate = static_cast<double>(unknown) / static_cast<double>(frames);
  std::printf("sec. 6.2 motions: unknown in %.1f %% of frames, majority unknown in %d / %d clips\n",
              100.0 * rate, majority, clips);
  // Measured 51.5 % of frames, a majority in 70 / 110 clips (threshold margin 2.0; 54.1 % and
  // 72 / 110 at 1.0, motion_layer.hpp): most of the 11 motions are unknown
  // in most of their frames, but Left/Right Hand Up&Down are a high five repeated (the periodic
  // models explain them) and the 3-beat conducting is close to the low-ten poses. (57.6 % and
  // 78 / 110 while EM stopped after 0-2 steps on a forward-pass underflow: the fully trained
  // models fit their own people more tightly, so their calibrated thresholds are lower.)
  EXPECT_GE(rate, 0.50);
  EXPECT_GE(majority, 70);
}

TEST(MotionLayer, FollowsAChainedStreamWithoutHomePositioning) {
  OnlineMotionRecognizer r(library());
  const int first = motionLabel(Motion::RightHandHighFive);
  const int second = motionLabel(Motion::LowTenRequest);
  int worst = 0;
  for (int p = 0; p < kTestPeople; ++p) {
    const unsigned seed = kFirstTestSeed + static_cast<unsigned>(p);
    // The same person (randomSubject draws the body from the seed alone) does both; each clip
    // starts and ends at the person's home pose, so the stream is continuous.
    const hmm::Sequence a = clip(Motion::RightHandHighFive, seed);
    const hmm::Sequence b = clip(Motion::LowTenRequest, seed);
    r.reset();
    for (int t = 0; t < a.frames(); ++t) r.update(a, t);
    EXPECT_EQ(r.estimate().label, first) << "person " << seed;
    int latency = -1;
    for (int t = 0; t < b.frames(); ++t) {
      const MotionEstimate& e = r.update(b, t);
      if (latency < 0 && e.verdict == MotionVerdict::Known && e.label == second) latency = t;
    }
    EXPECT_EQ(r.estimate().label, second) << "person " << seed;
    std::printf("person %u: switch to low_ten_request %d frames after its first frame (clip %d)\n",
                seed, latency, b.frames());
    ASSERT_GE(latency, 0) << "person " << seed;
    worst = std::max(worst, latency);
  }
  std::printf("worst switch latency %d frames (%.0f ms)\n", worst,
              1000.0 * worst / library().frameRate());
  EXPECT_LE(worst, 85);  // measured 80 frames (0.80 s) over 10 people, median ~78
}

TEST(MotionLayer, UpdateDoesNotAllocate) {
  OnlineMotionRecognizer r(library());
  const hmm::Sequence s = clip(Motion::HighTen, kFirstTestSeed, 0.2);
  test::AllocGuard guard;
  for (int t = 0; t < s.frames(); ++t) r.update(s, t);
  r.reset();
  r.update(s, 0);
  EXPECT_EQ(guard.allocations(), 0U);
}

TEST(MotionLayer, SaveAndLoadRoundTrip) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "mimetic_test_motion_layer";
  std::filesystem::remove_all(dir);
  library().save(dir.string());
  const MotionPrimitiveLibrary back = MotionPrimitiveLibrary::load(dir.string());
  ASSERT_EQ(back.size(), library().size());
  EXPECT_EQ(back.labels(), library().labels());
  EXPECT_EQ(back.decimation(), library().decimation());
  EXPECT_EQ(back.frameRate(), library().frameRate());
  for (int m = 0; m < back.size(); ++m) {
    const auto i = static_cast<std::size_t>(m);
    EXPECT_EQ(back.models()[i].means, library().models()[i].means);
    EXPECT_EQ(back.models()[i].variances, library().models()[i].variances);
    EXPECT_EQ(back.models()[i].A, library().models()[i].A);
    EXPECT_EQ(back.calibration()[i].threshold, library().calibration()[i].threshold);
  }
  // The same estimates, frame by frame.
  OnlineMotionRecognizer a(library()), b(back);
  const hmm::Sequence s = clip(Motion::FistHittingAnswer, kFirstTestSeed + 3);
  for (int t = 0; t < s.frames(); ++t) {
    const MotionEstimate& ea = a.update(s, t);
    const MotionEstimate& eb = b.update(s, t);
    ASSERT_EQ(ea.label, eb.label);
    ASSERT_EQ(ea.rawScore, eb.rawScore);
  }
  // An edited threshold is refused by the checksum.
  const std::filesystem::path file = dir / "motion_library.yaml";
  std::string text;
  {
    std::ifstream in(file);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // The first threshold's first fractional digit (a 17th digit may map to the same double).
  const std::size_t at = text.find('.', text.find("threshold: ")) + 1;
  ASSERT_NE(at, std::string::npos + 1);
  ASSERT_TRUE(text[at] >= '0' && text[at] <= '9');
  text[at] = text[at] == '9' ? '8' : static_cast<char>(text[at] + 1);
  {
    std::ofstream out(file);
    out << text;
  }
  try {
    MotionPrimitiveLibrary::load(dir.string());
    ADD_FAILURE() << "an edited file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(MotionLayer, BadOptionsAreRefused) {
  MotionLibraryOptions o;
  o.motions = {Motion::ByeBye};
  EXPECT_THROW(MotionPrimitiveLibrary::train(o), std::invalid_argument);
  o.motions = {Motion::HighTen, Motion::HighTen};
  EXPECT_THROW(MotionPrimitiveLibrary::train(o), std::invalid_argument);
  o = MotionLibraryOptions{};
  o.online.window = 0;
  EXPECT_THROW(MotionPrimitiveLibrary::train(o), std::invalid_argument);
  o = MotionLibraryOptions{};
  o.exemplars = 0;
  EXPECT_THROW(MotionPrimitiveLibrary::train(o), std::invalid_argument);
  EXPECT_THROW(OnlineMotionRecognizer(library(), OnlineMotionOptions{0}), std::invalid_argument);
}

// A library of two primitives from three people each, with few states and iterations: the
// training, calibration, online recognition and files of the suites above at a size the
// sanitizer pass can afford (tools/test-all.sh leaves MotionLayer, label slow, to the dev build).
TEST(SmallMotionLibrary, TrainsRecognizesItsMotionsAndRoundTrips) {
  MotionLibraryOptions o;
  o.motions = {Motion::HighTen, Motion::LowTenAnswer};
  o.exemplars = 3;
  o.calibrationExemplars = 1;
  o.states = 10;
  o.maxIterations = 10;
  const MotionPrimitiveLibrary small = MotionPrimitiveLibrary::train(o);
  ASSERT_EQ(small.size(), 2);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "mimetic_test_small_motion_library";
  std::filesystem::remove_all(dir);
  small.save(dir.string());
  const MotionPrimitiveLibrary back = MotionPrimitiveLibrary::load(dir.string());
  std::filesystem::remove_all(dir);
  for (int m = 0; m < small.size(); ++m) {
    const Motion motion = small.motions()[static_cast<std::size_t>(m)];
    const hmm::Sequence s = small.observations(mocap::extractFeatures(
        mocap::synthesize(mocap::randomSubject(motion, kFirstTestSeed + 7), markerSet()),
        markerSet()));
    OnlineMotionRecognizer r(small), fromFile(back);
    int last = -1;
    for (int t = 0; t < s.frames(); ++t) {
      last = r.update(s, t).label;
      ASSERT_EQ(fromFile.update(s, t).label, last) << "frame " << t;
    }
    EXPECT_EQ(last, small.labels()[static_cast<std::size_t>(m)]) << mocap::motionName(motion);
  }
}

}  // namespace
}  // namespace mimetic::interaction
