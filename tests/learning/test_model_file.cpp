// Motion-primitive files: a bit-exact round trip, and one test per way a load refuses a file
// (each message names the file and the key), plus the atomic save keeping a good file when a
// save fails.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "file_size_limit.hpp"
#include "mimetic/learning/hmm/model_file.hpp"
#include "mimetic/loader/config_error.hpp"
#include "paths.hpp"

namespace mimetic::hmm {
namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A small trained model over random data (4 dims, 3 states), so its doubles have full
/// 17-digit mantissas rather than round numbers that would round-trip with any format.
MotionPrimitive trainedPrimitive(Covariance covariance, const std::string& name = "wave") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Sequence> data(2);
  for (Sequence& s : data) {
    s.values.resize(4, 60);
    for (Eigen::Index t = 0; t < 60; ++t) {
      for (Eigen::Index k = 0; k < 4; ++k)
        s.values(k, t) =
            std::sin(0.2 * static_cast<double>(t) + static_cast<double>(k)) + 0.1 * g(rng);
    }
  }
  TrainOptions o;
  o.states = 3;
  o.topology = Topology::Periodic;
  o.maxIterations = 5;
  TrainReport report;
  MotionPrimitive p;
  p.name = name;
  p.hmm = train(data, o, &report);
  if (covariance == Covariance::Full) {
    // Full covariances built from the trained variances with correlation 0.3 (positive
    // definite), so this test does not depend on the full-covariance trainer.
    p.hmm.covariance = Covariance::Full;
    for (Eigen::Index j = 0; j < p.hmm.states(); ++j) {
      const Eigen::VectorXd sd = p.hmm.variances.col(j).cwiseSqrt();
      Eigen::MatrixXd c = 0.3 * sd * sd.transpose();
      c.diagonal() = p.hmm.variances.col(j);
      p.hmm.covariances.push_back(c);
    }
  }
  p.features = {4, 100.0, "upper_body_20"};
  p.training = {2, 120, report.iterations, report.logLikelihood.back(), report.converged};
  p.baseMarkers = {
      {"l_asis", {0.13, 0.05, 0.0}}, {"r_asis", {-0.13, 0.05, 0.0}}, {"sacrum", {0.0, -0.1, 0.01}}};
  p.initialBase.p = {1.0 / 3.0, 0.2, 0.95};
  p.initialBase.R = Eigen::Matrix3d::Identity();
  p.initialBase.R.topLeftCorner<2, 2>() << std::cos(0.3), -std::sin(0.3), std::sin(0.3),
      std::cos(0.3);
  return p;
}

// Bit patterns, not values: -0 vs 0 or a last-ulp difference must count as a difference.
bool bitIdentical(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool bitIdentical(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!bitIdentical(a.data()[i], b.data()[i])) return false;
  }
  return true;
}

std::string saved(const std::string& name, const MotionPrimitive& p) {
  std::string path = test::writeScratch("models/" + name, "");
  saveMotionPrimitive(p, path);
  return path;
}

/// The message a load of `text` fails with ("(loaded)" if it does not fail).
std::string loadError(const std::string& fileName, const std::string& text) {
  const std::string path = test::writeScratch("bad/" + fileName, text);
  try {
    loadMotionPrimitive(path);
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  return "(loaded)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

TEST(ModelFile, RoundTripIsBitIdenticalForDiagonalAndFullModels) {
  for (Covariance c : {Covariance::Diagonal, Covariance::Full}) {
    const MotionPrimitive p = trainedPrimitive(c);
    const std::string path = saved(std::string("rt_") + covarianceName(c) + ".yaml", p);
    const MotionPrimitive q = loadMotionPrimitive(path);
    EXPECT_EQ(q.name, p.name);
    EXPECT_EQ(q.hmm.topology, p.hmm.topology);
    EXPECT_EQ(q.hmm.covariance, c);
    EXPECT_TRUE(bitIdentical(q.hmm.pi, p.hmm.pi));
    EXPECT_TRUE(bitIdentical(q.hmm.A, p.hmm.A));
    EXPECT_TRUE(bitIdentical(q.hmm.means, p.hmm.means));
    EXPECT_TRUE(bitIdentical(q.hmm.variances, p.hmm.variances));
    ASSERT_EQ(q.hmm.covariances.size(), p.hmm.covariances.size());
    for (std::size_t j = 0; j < p.hmm.covariances.size(); ++j) {
      EXPECT_TRUE(bitIdentical(q.hmm.covariances[j], p.hmm.covariances[j]));
    }
    EXPECT_EQ(q.features.dims, 4);
    EXPECT_TRUE(bitIdentical(q.features.rateHz, 100.0));
    EXPECT_EQ(q.features.markerSet, "upper_body_20");
    EXPECT_EQ(q.training.iterations, p.training.iterations);
    EXPECT_TRUE(bitIdentical(q.training.logLikelihood, p.training.logLikelihood));
    EXPECT_EQ(q.training.converged, p.training.converged);
    ASSERT_EQ(q.baseMarkers.size(), 3u);
    EXPECT_EQ(q.baseMarkers[2].id, "sacrum");
    EXPECT_TRUE(bitIdentical(q.baseMarkers[1].point, p.baseMarkers[1].point));
    EXPECT_TRUE(bitIdentical(q.initialBase.R, p.initialBase.R));
    EXPECT_TRUE(bitIdentical(q.initialBase.p, p.initialBase.p));
    // Saving what was loaded gives the same bytes: the serialization is canonical.
    EXPECT_EQ(serializeMotionPrimitive(q), readAll(path));
  }
}

TEST(ModelFile, BaseFrameModelMapsIdsToTheSetAndRefusesUnknownOnes) {
  mocap::MarkerSet set;
  set.name = "tiny";
  for (const char* id : {"x", "sacrum", "r_asis", "l_asis"}) set.markers.push_back({id, {}, {}});
  MotionPrimitive p = trainedPrimitive(Covariance::Diagonal);
  const mocap::BaseFrameModel m = baseFrameModel(p, set);
  EXPECT_EQ(m.markers, (std::vector<int>{3, 2, 1}));
  EXPECT_EQ(baseMarkersOf(m, set)[0].id, "l_asis");
  p.baseMarkers[0].id = "nose";
  EXPECT_THROW(baseFrameModel(p, set), std::invalid_argument);
}

TEST(ModelFile, RefusesAFileThatIsNotYaml) {
  EXPECT_CONTAINS(loadError("binary.yaml", "\x01\x02 {[: ]]\n"), "YAML syntax error");
  EXPECT_CONTAINS(loadError("scalar.yaml", "just some words\n"), "expected a motion-primitive");
}

TEST(ModelFile, RefusesAnotherSchemaVersion) {
  const std::string good = readAll(saved("v.yaml", trainedPrimitive(Covariance::Diagonal)));
  const std::string msg =
      loadError("v2.yaml", replaced(good, "schema: mimetic-hmm/1", "schema: mimetic-hmm/2"));
  EXPECT_CONTAINS(msg, "schema: unsupported schema 'mimetic-hmm/2'");
}

TEST(ModelFile, RefusesAnotherKind) {
  const std::string good = readAll(saved("k.yaml", trainedPrimitive(Covariance::Diagonal)));
  const std::string msg = loadError(
      "kind.yaml", replaced(good, "kind: motion_primitive", "kind: interaction_primitive"));
  EXPECT_CONTAINS(msg, "kind: expected 'motion_primitive', got 'interaction_primitive'");
}

TEST(ModelFile, RefusesAMissingKeyNamingItsPath) {
  const MotionPrimitive p = trainedPrimitive(Covariance::Diagonal);
  const std::string good = readAll(saved("m.yaml", p));
  const std::string msg = loadError("missing.yaml", replaced(good, "  frames: 120\n", ""));
  EXPECT_CONTAINS(msg, "training.frames: missing required key");
}

TEST(ModelFile, RefusesAnUnknownKey) {
  const std::string good = readAll(saved("u.yaml", trainedPrimitive(Covariance::Diagonal)));
  const std::string msg =
      loadError("unknown.yaml", replaced(good, "  dims: 4\n", "  dims: 4\n  dimz: 4\n"));
  EXPECT_CONTAINS(msg, "features.dimz: unknown key");
}

TEST(ModelFile, RefusesListsOfTheWrongSize) {
  const MotionPrimitive p = trainedPrimitive(Covariance::Diagonal);
  const std::string good = readAll(saved("s.yaml", p));
  // pi with one probability missing
  const std::size_t at = good.find("  pi: [");
  const std::size_t comma = good.find(", ", at);
  std::string text = good;
  text.erase(at + 7, comma + 2 - (at + 7));
  EXPECT_CONTAINS(loadError("pi.yaml", text), "hmm.pi: expected a list of 3 numbers");
  // features.dims no longer matches the rows of means
  EXPECT_CONTAINS(loadError("dims.yaml", replaced(good, "  dims: 4\n", "  dims: 5\n")),
                  "hmm.means[0]: expected a list of 5 numbers");
}

TEST(ModelFile, RefusesAnEditedValueByItsChecksum) {
  const MotionPrimitive p = trainedPrimitive(Covariance::Diagonal);
  const std::string good = readAll(saved("c.yaml", p));
  // One digit of the first mean changed: still a well-formed, valid model.
  const std::size_t at = good.find("  means:");
  const std::size_t digit = good.find_first_of("123456789", good.find("- [", at) + 4);
  std::string text = good;
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  const std::string msg = loadError("edited.yaml", text);
  EXPECT_CONTAINS(msg, "checksum: checksum mismatch");
}

TEST(ModelFile, RefusesATruncatedFile) {
  const std::string good = readAll(saved("t.yaml", trainedPrimitive(Covariance::Full)));
  // Cut inside a flow list: not even YAML any more.
  EXPECT_CONTAINS(loadError("half.yaml", good.substr(0, good.size() / 2)), "truncated");
  // Cut at a line boundary: valid YAML, but the checksum line is gone.
  const std::string lines = good.substr(0, good.rfind("training:"));
  EXPECT_CONTAINS(loadError("lines.yaml", lines), "truncated");
  // The checksum line itself cut short.
  EXPECT_CONTAINS(loadError("sum.yaml", good.substr(0, good.size() - 5)), "truncated");
  EXPECT_CONTAINS(loadError("empty.yaml", ""), "empty");
}

TEST(ModelFile, RefusesAModelThatFailsValidation) {
  MotionPrimitive p = trainedPrimitive(Covariance::Diagonal);
  p.hmm.A(0, 0) += 0.25;  // row 0 no longer sums to 1; the checksum is still right
  const std::string msg = loadError("invalid.yaml", serializeMotionPrimitive(p));
  EXPECT_CONTAINS(msg, "hmm: invalid model:");
  EXPECT_CONTAINS(msg, "row 0 of A does not sum to 1");
}

TEST(ModelFile, AFailedSaveLeavesTheExistingFileIntact) {
  const MotionPrimitive good = trainedPrimitive(Covariance::Diagonal);
  const std::string path = saved("keep.yaml", good);
  const std::string before = readAll(path);
  MotionPrimitive bad = good;
  bad.hmm.variances(0, 0) = -1.0;  // refused before anything is written
  EXPECT_THROW(saveMotionPrimitive(bad, path), std::invalid_argument);
  EXPECT_EQ(readAll(path), before);
  // An I/O failure mid-save: a file-size limit makes write() fail with EFBIG (works as root,
  // unlike a read-only folder; SIGXFSZ ignored so the process survives).
  MotionPrimitive other = trainedPrimitive(Covariance::Diagonal);
  other.training.frames = 999;
  {
    const test::FileSizeLimit full(16);
    EXPECT_THROW(saveMotionPrimitive(other, path), std::runtime_error);
  }
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".mimetic-tmp."), std::string::npos) << e.path();
  EXPECT_EQ(readAll(path), before);
  EXPECT_EQ(loadMotionPrimitive(path).training.frames, 120);
}

TEST(ModelFile, SaveRefusesANameThatIsNoFileName) {
  MotionPrimitive p = trainedPrimitive(Covariance::Diagonal, "../escape");
  EXPECT_THROW(serializeMotionPrimitive(p), std::invalid_argument);
}

TEST(ModelFile, DirectoryLoadsEveryYamlSortedByName) {
  const std::string dir =
      std::filesystem::path(test::writeScratch("dir/a/readme.txt", "x")).parent_path().string();
  saveMotionPrimitive(trainedPrimitive(Covariance::Diagonal, "zeta"), dir + "/1.yaml");
  saveMotionPrimitive(trainedPrimitive(Covariance::Diagonal, "alpha"), dir + "/2.yaml");
  const std::vector<MotionPrimitive> all = loadModelDirectory(dir);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].name, "alpha");
  EXPECT_EQ(all[1].name, "zeta");
}

TEST(ModelFile, DirectoryLoadNamesTheBadFile) {
  const std::string dir =
      std::filesystem::path(test::writeScratch("dir/b/bad.yaml", "schema: nope\n"))
          .parent_path()
          .string();
  saveMotionPrimitive(trainedPrimitive(Covariance::Diagonal, "ok"), dir + "/ok.yaml");
  try {
    loadModelDirectory(dir);
    ADD_FAILURE() << "loaded a folder with a bad file";
  } catch (const ConfigError& e) {
    EXPECT_CONTAINS(e.what(), dir + "/bad.yaml");
  }
}

TEST(ModelFile, DirectoryLoadRefusesDuplicateNamesAndEmptyOrMissingFolders) {
  const std::string dir =
      std::filesystem::path(test::writeScratch("dir/c/x.txt", "")).parent_path().string();
  EXPECT_THROW(loadModelDirectory(dir), ConfigError);  // no *.yaml
  EXPECT_THROW(loadModelDirectory(dir + "/nowhere"), ConfigError);
  saveMotionPrimitive(trainedPrimitive(Covariance::Diagonal, "same"), dir + "/1.yaml");
  saveMotionPrimitive(trainedPrimitive(Covariance::Diagonal, "same"), dir + "/2.yaml");
  try {
    loadModelDirectory(dir);
    ADD_FAILURE() << "loaded two models of one name";
  } catch (const ConfigError& e) {
    EXPECT_CONTAINS(e.what(), "'same' is also in");
  }
}

}  // namespace
}  // namespace mimetic::hmm
