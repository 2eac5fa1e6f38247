// Motion primitives from real people (sec. 4.1, 4.3, 6.2): one HMM per gesture class, trained on
// repetitions cut from the shared motion-capture takes (tests/data/realdata_segments.yaml; the
// labels are ours) and recognizing held-out repetitions as the argmax of log P(O|λ) (eq. 5).
//
// Protocol: leave one out. For each segment of an evaluated class, its own class's model is
// trained on the other repetitions of that class, every other model on all of its class; the
// held-out segment is seen by none of them. Classes need at least kMinExemplars segments to be
// evaluated (the single S2M reach is validated but cannot be held out). Neighbouring repetitions
// of one take are in the training set, so this measures recognition of a person's repetitions,
// not of a new person; and the punches come from another subject (CMU) than the rest (HDM05), so
// their class is also separable by body shape. Both caveats are printed with the result.
//
// A control that can fail: the same protocol with the class labels shuffled over the segments
// must do much worse; a pipeline that recognized by something other than the motion (segment
// length, an indexing error leaking the answer) would not show the gap. The held-out segments are
// also recognized with 20 % of their markers hidden, and each must be more likely under its own
// model in its real frame order than with its frames permuted (the classes differ in posture
// already, so this is what shows the chains learned the motion).
//
// Frames are decimated to ~40 Hz (every 3rd frame at 120 Hz): one chest clap is then ~11
// frames, enough for the 10-state models, and the whole test runs in about a second.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mimetic/learning/hmm/gaussian_hmm.hpp"
#include "mimetic/learning/hmm/observations.hpp"
#include "mimetic/learning/mocap/c3d.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "mimetic/loader/yaml_node.hpp"
#include "paths.hpp"

namespace mimetic {
namespace {

constexpr const char* kSegmentFile = "tests/data/realdata_segments.yaml";
constexpr double kTargetRateHz = 40.0;  // decimate to about this rate
constexpr int kMinExemplars = 3;        // 2 to train on, 1 to hold out
constexpr int kMinSegmentFrames = 10;   // at the file's rate; a cycle is never shorter

// ---------------------------------------------------------------------------------------------
// The segment list

struct Segment {
  std::string file;  // relative to the data folder
  std::string label;
  int first = 0, last = 0;  // 0-based, inclusive, at the file's rate
  std::string note;
};

struct SegmentList {
  std::vector<std::string> classes;
  std::vector<Segment> segments;
};

int asFrame(const YamlNode& n) {
  const double v = n.asNumber(0.0, 1e9);
  if (v != std::floor(v)) n.fail("expected a whole frame number");
  return static_cast<int>(v);
}

SegmentList loadSegments(const std::string& path) {
  const YamlNode root = YamlNode::loadFile(path);
  root.expectOnly({"schema", "classes", "segments"});
  if (root.at("schema").asString() != "mimetic-realdata-segments/1")
    root.at("schema").fail("expected mimetic-realdata-segments/1");
  SegmentList list;
  list.classes = root.at("classes").asStringList();
  const YamlNode segs = root.at("segments");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const YamlNode s = segs.at(i);
    s.expectOnly({"file", "class", "first", "last", "note"});
    list.segments.push_back({s.at("file").asString(), s.at("class").asString(),
                             asFrame(s.at("first")), asFrame(s.at("last")),
                             s.at("note").asString()});
  }
  return list;
}

const SegmentList& segmentList() {
  static const SegmentList list = loadSegments(test::source(kSegmentFile));
  return list;
}

/// Empty if every file the list names is in the data folder, else the reason to skip.
std::string missingRecordings() {
  std::set<std::string> files;
  for (const Segment& s : segmentList().segments) files.insert(s.file);
  for (const std::string& f : files) {
    if (std::string missing = test::missingData(f); !missing.empty()) return missing;
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Recordings and features

const mocap::MarkerSet& markerSet() {
  static const mocap::MarkerSet s = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  return s;
}

/// The recording in marker-set order, read once per file.
const mocap::MarkerSequence& recording(const std::string& file) {
  static std::map<std::string, mocap::MarkerSequence> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    const mocap::MarkerSequence raw = mocap::readC3d(test::dataDir() + "/" + file);
    it = cache
             .emplace(file, mocap::applyMapping(raw, markerSet(),
                                                mocap::mapLabels(markerSet(), raw.labels)))
             .first;
  }
  return it->second;
}

int decimationFor(double rateHz) {
  return std::max(1, static_cast<int>(std::lround(rateHz / kTargetRateHz)));
}

/// Frames first, first + step, ... <= last of `seq`, as a recording of their own.
mocap::MarkerSequence slice(const mocap::MarkerSequence& seq, int first, int last, int step) {
  mocap::MarkerSequence out;
  out.sourceFile = seq.sourceFile;
  out.format = seq.format;
  out.rateHz = seq.rateHz / step;
  out.labels = seq.labels;
  out.normalization = seq.normalization;
  const int frames = (last - first) / step + 1;
  out.resize(frames, seq.markerCount());
  for (int f = 0; f < frames; ++f) {
    for (int m = 0; m < seq.markerCount(); ++m) {
      const int src = first + f * step;
      if (seq.isVisible(src, m)) out.set(f, m, seq.position(src, m));
    }
  }
  return out;
}

/// The 67-D features of a segment (relative to its first frame's base pose), decimated.
mocap::FeatureSequence segmentFeatures(const Segment& s) {
  const mocap::MarkerSequence& rec = recording(s.file);
  return mocap::extractFeatures(slice(rec, s.first, s.last, decimationFor(rec.rateHz)),
                                markerSet());
}

hmm::Sequence toSequence(const mocap::FeatureSequence& f) {
  return hmm::observationsFromFeatures(f);
}

// ---------------------------------------------------------------------------------------------
// The segment file itself

TEST(RealdataSegments, ListIsWellFormed) {
  const SegmentList& list = segmentList();
  ASSERT_FALSE(list.segments.empty());
  const std::set<std::string> classes(list.classes.begin(), list.classes.end());
  EXPECT_EQ(classes.size(), list.classes.size()) << "a class is listed twice";
  std::map<std::string, int> count;
  for (const Segment& s : list.segments) {
    SCOPED_TRACE(s.file + " " + s.label + " " + std::to_string(s.first));
    EXPECT_EQ(classes.count(s.label), 1u) << "unknown class";
    EXPECT_LT(s.first, s.last);
    EXPECT_GE(s.last - s.first + 1, kMinSegmentFrames);
    EXPECT_FALSE(s.note.empty()) << "say how the bounds were found";
    EXPECT_FALSE(s.file.empty());
    EXPECT_NE(s.file.front(), '/') << "files are relative to the data folder";
    EXPECT_EQ(s.file.find(".."), std::string::npos);
    ++count[s.label];
  }
  for (const std::string& c : list.classes) EXPECT_GT(count[c], 0) << c << " has no segment";
  // Segments of one file never overlap (each frame has at most one label).
  for (std::size_t i = 0; i < list.segments.size(); ++i) {
    for (std::size_t j = i + 1; j < list.segments.size(); ++j) {
      const Segment &a = list.segments[i], &b = list.segments[j];
      if (a.file != b.file) continue;
      EXPECT_TRUE(a.last < b.first || b.last < a.first)
          << a.label << " " << a.first << "-" << a.last << " overlaps " << b.label << " " << b.first
          << "-" << b.last << " in " << a.file;
    }
  }
}

TEST(RealdataSegments, RangesLieInsideTheirFiles) {
  if (const std::string missing = missingRecordings(); !missing.empty()) GTEST_SKIP() << missing;
  for (const Segment& s : segmentList().segments) {
    SCOPED_TRACE(s.file + " " + s.label + " " + std::to_string(s.first));
    const mocap::MarkerSequence& rec = recording(s.file);
    EXPECT_GE(s.first, 0);
    EXPECT_LT(s.last, rec.frameCount());
  }
}

// The single S2M reach: its features exist, but the file has no head or left-arm markers, so a
// 67-D model cannot be trained from it (the reason the YAML gives for not making it a class).
TEST(RealdataSegments, SingleTakeReachHasFeaturesButUnobservedDimensions) {
  if (const std::string missing = missingRecordings(); !missing.empty()) GTEST_SKIP() << missing;
  int checked = 0;
  for (const Segment& s : segmentList().segments) {
    if (s.label != "reach_lift") continue;
    const mocap::FeatureSequence f = segmentFeatures(s);
    ASSERT_GT(f.frames(), 0);
    int baseFrames = 0;
    for (std::uint8_t v : f.baseValid) baseFrames += v != 0 ? 1 : 0;
    int neverObserved = 0;
    for (int k = 0; k < f.dims; ++k) {
      bool seen = false;
      for (int t = 0; t < f.frames() && !seen; ++t) seen = f.observed(k, t);
      if (seen) continue;
      ++neverObserved;
      // Only head and left-arm markers are absent (the YAML's claim).
      ASSERT_GE(k, mocap::kBaseFeatureDims) << "a base element is never observed";
      const std::size_t marker = static_cast<std::size_t>((k - mocap::kBaseFeatureDims) / 3);
      const std::string& id =
          markerSet().markers[static_cast<std::size_t>(markerSet().upperBody[marker])].id;
      EXPECT_TRUE(id.starts_with("head_") || id.starts_with("l_")) << id << " never observed";
    }
    std::printf(
        "%s %d-%d: %d frames, base fitted in %d (%s markers), %d of %d dims never "
        "observed\n",
        s.file.c_str(), s.first, s.last, f.frames(), baseFrames,
        f.baseModel.fallback ? "trunk" : "pelvis", neverObserved, f.dims);
    EXPECT_GE(baseFrames, f.frames() * 9 / 10);
    EXPECT_GT(neverObserved, 0);
    EXPECT_THROW(hmm::train({toSequence(f)}, hmm::TrainOptions{}), std::invalid_argument);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// ---------------------------------------------------------------------------------------------
// Recognition

struct Evaluation {
  Eigen::MatrixXi confusion;  // true class x recognized class
  std::vector<int> recognized;
  std::vector<Eigen::VectorXd> logLikelihoods;  // per segment, one per model
  double accuracy = 0.0;
  double balancedAccuracy = 0.0;  // mean per-class recall (the classes differ in size)
  /// Held-out segments whose own class's model finds them more likely in their real frame order
  /// than with their frames randomly permuted (a model of posture alone cannot tell).
  int orderPreferred = 0;
};

/// The frames of `s` in a random order (each frame's values and mask move together).
hmm::Sequence permuteFrames(const hmm::Sequence& s, unsigned seed) {
  std::vector<int> order(static_cast<std::size_t>(s.frames()));
  for (std::size_t t = 0; t < order.size(); ++t) order[t] = static_cast<int>(t);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  hmm::Sequence out = s;
  const std::size_t d = static_cast<std::size_t>(s.dims());
  for (std::size_t t = 0; t < order.size(); ++t) {
    const std::size_t src = static_cast<std::size_t>(order[t]);
    out.values.col(static_cast<Eigen::Index>(t)) = s.values.col(static_cast<Eigen::Index>(src));
    if (!s.mask.empty()) {
      std::copy_n(s.mask.begin() + static_cast<std::ptrdiff_t>(src * d), d,
                  out.mask.begin() + static_cast<std::ptrdiff_t>(t * d));
    }
  }
  return out;
}

hmm::TrainOptions trainOptions() {
  hmm::TrainOptions o;
  // One segment is one cycle starting at a defined phase (see the YAML), so a left-to-right
  // chain starting in state 0 fits it; 10 states because the shortest cycle (a chest clap) has
  // ~11 frames at 40 Hz. Measured: periodic or 5 / 20 states recognize as well (53 / 53), but the
  // periodic chains prefer the real frame order less often (51 of 53 against 53).
  o.states = 10;
  o.topology = hmm::Topology::LeftToRight;
  o.maxIterations = 30;
  o.tolerance = 1e-4;
  // Markers sit on skin and clothing: a centimetre is within the noise of one person's
  // repetitions, so no state may claim a tighter spread (features in metres; for the quaternion
  // elements 1e-4 is ~1 deg).
  o.varianceFloor = 1e-4;
  return o;
}

hmm::Sequence withoutMarkers(hmm::Sequence s, double fraction, unsigned seed) {
  std::mt19937_64 rng(seed);
  return hmm::hideMarkers(std::move(s), fraction, rng);
}

/// `missingMarkers`: the fraction of upper-body markers hidden in each held-out frame (the
/// models are trained on complete data), marginalized by the HMM (Lee & Nakamura 2005).
Evaluation leaveOneOut(const std::vector<hmm::Sequence>& data, const std::vector<int>& label,
                       int classes, double missingMarkers = 0.0) {
  const hmm::TrainOptions options = trainOptions();
  auto trainClass = [&](int c, std::size_t without) {
    std::vector<hmm::Sequence> train;
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (label[i] == c && i != without) train.push_back(data[i]);
    }
    return hmm::train(train, options);
  };
  std::vector<hmm::GaussianHmm> all;
  for (int c = 0; c < classes; ++c) all.push_back(trainClass(c, data.size()));

  Evaluation e;
  e.confusion = Eigen::MatrixXi::Zero(classes, classes);
  for (std::size_t i = 0; i < data.size(); ++i) {
    std::vector<hmm::GaussianHmm> models = all;
    models[static_cast<std::size_t>(label[i])] = trainClass(label[i], i);
    const hmm::Recognition r =
        missingMarkers > 0.0
            ? hmm::recognize(
                  models, withoutMarkers(data[i], missingMarkers, static_cast<unsigned>(1000 + i)))
            : hmm::recognize(models, data[i]);
    const hmm::GaussianHmm& own = models[static_cast<std::size_t>(label[i])];
    if (hmm::logLikelihood(own, data[i]) >
        hmm::logLikelihood(own, permuteFrames(data[i], static_cast<unsigned>(2000 + i)))) {
      ++e.orderPreferred;
    }
    e.recognized.push_back(r.best);
    e.logLikelihoods.push_back(r.logLikelihoods);
    ++e.confusion(label[i], r.best);
  }
  int correct = 0;
  double recall = 0.0;
  for (int c = 0; c < classes; ++c) {
    correct += e.confusion(c, c);
    recall += static_cast<double>(e.confusion(c, c)) / e.confusion.row(c).sum();
  }
  e.accuracy = static_cast<double>(correct) / static_cast<double>(data.size());
  e.balancedAccuracy = recall / classes;
  return e;
}

void printConfusion(const Evaluation& e, const std::vector<std::string>& names) {
  std::printf("%-17s", "true \\ recognized");
  for (std::size_t k = 0; k < names.size(); ++k) std::printf(" %4zu", k);
  std::printf("\n");
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::printf("%zu %-15s", c, names[c].c_str());
    for (std::size_t k = 0; k < names.size(); ++k)
      std::printf(" %4d", e.confusion(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(k)));
    std::printf("\n");
  }
}

TEST(RealdataHmm, RecognizesHeldOutRepetitions) {
  if (const std::string missing = missingRecordings(); !missing.empty()) GTEST_SKIP() << missing;
  const SegmentList& list = segmentList();

  std::map<std::string, int> count;
  for (const Segment& s : list.segments) ++count[s.label];
  std::vector<std::string> names;  // evaluated classes, in the file's order
  for (const std::string& c : list.classes) {
    if (count[c] >= kMinExemplars) {
      names.push_back(c);
    } else {
      std::printf("class %s: %d segment(s), fewer than %d: validated, not evaluated\n", c.c_str(),
                  count[c], kMinExemplars);
    }
  }
  ASSERT_GE(names.size(), 2u);
  const int classes = static_cast<int>(names.size());

  std::vector<hmm::Sequence> data;
  std::vector<int> label;
  std::vector<const Segment*> source;
  for (const Segment& s : list.segments) {
    const auto it = std::find(names.begin(), names.end(), s.label);
    if (it == names.end()) continue;
    data.push_back(toSequence(segmentFeatures(s)));
    label.push_back(static_cast<int>(it - names.begin()));
    source.push_back(&s);
  }
  for (int c = 0; c < classes; ++c) {
    int n = 0, frames = 0;
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (label[i] != c) continue;
      ++n;
      frames += data[i].frames();
    }
    std::printf("%d %-15s %2d segments, %5.1f frames each on average (~%.0f Hz)\n", c,
                names[static_cast<std::size_t>(c)].c_str(), n, static_cast<double>(frames) / n,
                kTargetRateHz);
  }

  const Evaluation e = leaveOneOut(data, label, classes);
  const hmm::TrainOptions o = trainOptions();
  std::printf(
      "\nleave-one-out, %d states %s, %zu held-out segments: %.1f %% correct, balanced "
      "%.1f %%\n",
      o.states, hmm::topologyName(o.topology), data.size(), 100 * e.accuracy,
      100 * e.balancedAccuracy);
  printConfusion(e, names);
  std::printf("own model prefers the real frame order to a random one: %d of %zu\n",
              e.orderPreferred, data.size());

  // Table 1 of the paper: log P(O|λ) of observations (rows) under each model (columns), here the
  // first held-out repetition of each class; * marks the recognized model.
  std::printf("\nlog P(O|model), first held-out repetition of each class (* = recognized):\n");
  std::printf("%-26s", "observation \\ model");
  for (int k = 0; k < classes; ++k) std::printf(" %9d", k);
  std::printf("\n");
  for (int c = 0; c < classes; ++c) {
    const auto it = std::find(label.begin(), label.end(), c);
    const std::size_t i = static_cast<std::size_t>(it - label.begin());
    const std::string row =
        std::to_string(c) + " " + source[i]->label + " " + std::to_string(source[i]->first);
    std::printf("%-26s", row.c_str());
    for (int k = 0; k < classes; ++k) {
      std::printf(" %8.0f%c", e.logLikelihoods[i](k), e.recognized[i] == k ? '*' : ' ');
    }
    std::printf("\n");
  }
  std::printf(
      "(neighbouring repetitions of the same take were trained on; punch_right is another "
      "subject than the rest)\n");

  const Evaluation partial = leaveOneOut(data, label, classes, 0.2);
  std::printf(
      "\nthe same, 20 %% of the upper-body markers hidden in each held-out frame: %.1f %% "
      "correct, balanced %.1f %%\n",
      100 * partial.accuracy, 100 * partial.balancedAccuracy);
  printConfusion(partial, names);

  // The control: labels shuffled over the segments (class sizes kept), same protocol.
  std::vector<int> shuffled = label;
  std::mt19937_64 rng(20100501);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  int kept = 0;
  for (std::size_t i = 0; i < label.size(); ++i) kept += shuffled[i] == label[i] ? 1 : 0;
  const Evaluation control = leaveOneOut(data, shuffled, classes);
  std::printf(
      "\ncontrol, labels shuffled (%d of %zu unchanged): %.1f %% correct, balanced %.1f %% "
      "(chance %.1f %%)\n",
      kept, label.size(), 100 * control.accuracy, 100 * control.balancedAccuracy, 100.0 / classes);

  // Chance is 1 / classes (12.5 % for 8). The bound allows about one miss in each of the
  // 4-exemplar classes; confusions are expected between the small and large wave of one hand, the
  // only classes that share the arm and the motion direction.
  EXPECT_GE(e.balancedAccuracy, 0.9);
  EXPECT_GE(e.accuracy, 0.9);
  EXPECT_GE(partial.balancedAccuracy, 0.75);
  // The shuffled control must stay near chance and far below the real labels.
  EXPECT_LT(control.balancedAccuracy, 0.5);
  EXPECT_LT(control.balancedAccuracy, e.balancedAccuracy - 0.3);
  // These classes already differ in posture (a 1-state model, a static Gaussian pose, also
  // recognizes all 53: measured), so recognition alone does not show that the chains learned the
  // motion; the frame order does. A 1-state model scores both orders alike up to rounding
  // (measured: 9 of 53 "preferred"); allow a few segments whose motion is nearly time-symmetric
  // (a clap: apart, together, apart).
  EXPECT_GE(e.orderPreferred, static_cast<int>(0.9 * static_cast<double>(data.size())));
  // Every evaluated class is recognized at least once: none is swallowed by another model.
  for (int c = 0; c < classes; ++c) EXPECT_GT(e.confusion(c, c), 0) << names[c];
}

}  // namespace
}  // namespace mimetic
