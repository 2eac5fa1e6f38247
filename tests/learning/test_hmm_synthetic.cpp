// Motion primitives from synthetic people (sec. 6.2): the 11 motions trained from 5 exemplars
// each (subjects 1..5), 20 states, periodic topology, over the 67-D feature; held-out
// performances by other subjects (seeds 100+) recognized as the argmax of log P(O|λ) (eq. 5),
// complete and with 20 % of the markers missing per frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"
#include "mimetic/learning/hmm/observations.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/synthetic_human.hpp"

namespace mimetic::hmm {
namespace {

// Keep every kDecimation-th feature frame. Training at the full 100 Hz takes about 1 s for the 11
// models, so nothing is dropped; 4 (25 Hz) also recognizes 209 / 209 (measured) in a quarter of
// the time.
constexpr int kDecimation = 1;
constexpr int kTrainingExemplars = 5;
constexpr unsigned kFirstHeldOutSeed = 100;
constexpr int kHeldOutPerMotion = 19;  // 11 x 19 = 209 held-out performances

const mocap::MarkerSet& markerSet() {
  static const mocap::MarkerSet s = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  return s;
}

Sequence features(mocap::Motion motion, unsigned seed) {
  return observationsFromFeatures(
      mocap::extractFeatures(mocap::synthesize(mocap::randomSubject(motion, seed), markerSet()),
                             markerSet()),
      kDecimation);
}

struct Trained {
  std::vector<GaussianHmm> models;
  double seconds = 0.0;
};

const Trained& trained() {
  static const Trained t = [] {
    Trained r;
    TrainOptions o;
    o.states = 20;
    o.topology = Topology::Periodic;
    o.maxIterations = 30;
    o.tolerance = 1e-4;
    const auto start = std::chrono::steady_clock::now();
    for (mocap::Motion m : mocap::recognitionMotions()) {
      std::vector<Sequence> data;
      for (int e = 1; e <= kTrainingExemplars; ++e) {
        data.push_back(features(m, static_cast<unsigned>(e)));
      }
      TrainReport rep;
      r.models.push_back(train(data, o, &rep));
      std::printf("%-28s %3d frames, %2d iterations, log P %.1f\n", mocap::motionName(m),
                  data[0].frames(), rep.iterations, rep.logLikelihood.back());
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("training 11 models (incl. synthesis): %.2f s\n", r.seconds);
    return r;
  }();
  return t;
}

double heldOutAccuracy(double missingMarkers) {
  const auto& motions = mocap::recognitionMotions();
  const std::size_t n = motions.size();
  Eigen::MatrixXi confusion =
      Eigen::MatrixXi::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  int correct = 0, total = 0;
  for (std::size_t m = 0; m < n; ++m) {
    for (int i = 0; i < kHeldOutPerMotion; ++i) {
      const unsigned seed = kFirstHeldOutSeed + static_cast<unsigned>(i);
      Sequence s = features(motions[m], seed);
      if (missingMarkers > 0.0) {
        std::mt19937_64 rng(seed);
        s = hideMarkers(std::move(s), missingMarkers, rng);
      }
      const Recognition r = recognize(trained().models, s);
      ++confusion(static_cast<Eigen::Index>(m), r.best);
      correct += r.best == static_cast<int>(m) ? 1 : 0;
      ++total;
    }
  }
  std::printf("held-out, %.0f %% markers missing: %d / %d correct\n", 100.0 * missingMarkers,
              correct, total);
  for (std::size_t m = 0; m < n; ++m) {
    std::printf("%-28s", mocap::motionName(motions[m]));
    for (std::size_t k = 0; k < n; ++k)
      std::printf(" %3d", confusion(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(k)));
    std::printf("\n");
  }
  return static_cast<double>(correct) / static_cast<double>(total);
}

// Table 1 of the paper: log P(O|λ) of three held-out observations (columns) under every model
// (rows), the best of each column marked; the correct model must be the best.
TEST(HmmSynthetic, TableOneForThreeObservations) {
  const auto& motions = mocap::recognitionMotions();
  const std::vector<mocap::Motion> observed = {
      mocap::Motion::DualArmCircle, mocap::Motion::LeftHandUpDown, mocap::Motion::ByeBye};
  std::vector<Recognition> columns;
  for (mocap::Motion m : observed) {
    columns.push_back(recognize(trained().models, features(m, kFirstHeldOutSeed + 7)));
  }
  std::printf("%-28s", "HMM \\ observed motion");
  for (mocap::Motion m : observed) std::printf(" %18s", mocap::motionName(m));
  std::printf("\n");
  for (std::size_t row = 0; row < motions.size(); ++row) {
    std::printf("%-28s", mocap::motionName(motions[row]));
    for (const Recognition& r : columns) {
      std::printf(" %17.1f%s", r.logLikelihoods(static_cast<Eigen::Index>(row)),
                  r.best == static_cast<int>(row) ? "*" : " ");
    }
    std::printf("\n");
  }
  for (std::size_t c = 0; c < observed.size(); ++c) {
    const auto expected = std::find(motions.begin(), motions.end(), observed[c]) - motions.begin();
    EXPECT_EQ(columns[c].best, expected) << mocap::motionName(observed[c]);
  }
}

TEST(HmmSynthetic, RecognizesHeldOutPerformances) {
  EXPECT_GE(heldOutAccuracy(0.0), 0.99);
}

TEST(HmmSynthetic, RecognizesWithTwentyPercentOfMarkersMissing) {
  EXPECT_GE(heldOutAccuracy(0.2), 0.97);
}

}  // namespace
}  // namespace mimetic::hmm
