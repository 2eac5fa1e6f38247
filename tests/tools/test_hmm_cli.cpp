// The `mimetic train | recognize | generate` tools end to end: two motion primitives trained from
// synthetic people, held-out performances (other subjects, seeds 100+) recognized complete and
// with markers missing, generated performances read back, and every error path exiting non-zero
// with a message that names what is wrong.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mimetic/learning/hmm/model_file.hpp"
#include "mimetic/learning/mocap/c3d.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "paths.hpp"

extern char** environ;

namespace mimetic {
namespace {

struct ToolRun {
  int status = -1;
  std::string output;  ///< stdout and stderr
};

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ToolRun tool(std::vector<std::string> args) {
  static int calls = 0;
  const std::string log = test::writeScratch("hmm_cli/log" + std::to_string(calls++) + ".txt", "");
  args.insert(args.begin(), MIMETIC_TOOL);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_TRUNC, 0);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  ToolRun r;
  EXPECT_EQ(posix_spawn(&pid, MIMETIC_TOOL, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  waitpid(pid, &status, 0);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = readAll(log);
  return r;
}

std::string scratchDir(const std::string& name) {
  return std::filesystem::path(test::writeScratch(name + "/.keep", "")).parent_path().string();
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

const std::vector<std::string> kMotions = {"bye_bye", "dual_arm_circle"};

/// Trains both primitives once (small models: 8 states, 10 iterations) into a scratch folder.
const std::string& modelDir() {
  static const std::string dir = [] {
    std::string d = scratchDir("hmm_cli/models");
    for (const std::string& m : kMotions) {
      const ToolRun r = tool({"train", "motion", "--name", m, "--states", "8", "--iterations", "10",
                              "synthetic:" + m + ":1", "synthetic:" + m + ":2",
                              "synthetic:" + m + ":3", "-o", d});
      EXPECT_EQ(r.status, 0) << r.output;
      EXPECT_CONTAINS(r.output, "log-likelihood");
      EXPECT_CONTAINS(r.output, "iteration   1");
      EXPECT_CONTAINS(r.output, "wrote " + d + "/" + m + ".yaml");
    }
    return d;
  }();
  return dir;
}

/// The table of a recognize run: model -> one log-likelihood per column, and the marked rows.
struct Table {
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::vector<bool>> marked;
  std::map<std::string, std::string> recognizedAs;  // clip -> model
};

Table parse(const std::string& output, const std::vector<std::string>& models) {
  Table t;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    const std::string tag = ": recognized as ";
    const std::size_t at = line.find(tag);
    if (at != std::string::npos) {
      std::istringstream rest(line.substr(at + tag.size()));
      std::string name;
      rest >> name;
      t.recognizedAs[line.substr(0, at)] = name;
      continue;
    }
    if (std::find(models.begin(), models.end(), first) == models.end()) continue;
    std::string cell;
    while (words >> cell) {
      const bool star = !cell.empty() && cell.back() == '*';
      t.values[first].push_back(std::stod(star ? cell.substr(0, cell.size() - 1) : cell));
      t.marked[first].push_back(star);
    }
  }
  return t;
}

TEST(HmmCli, TrainWritesLoadableModelsWithTheirTrainingSummary) {
  const std::vector<hmm::MotionPrimitive> all = hmm::loadModelDirectory(modelDir());
  ASSERT_EQ(all.size(), 2u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].name, kMotions[i]);
    EXPECT_EQ(all[i].hmm.states(), 8);
    EXPECT_EQ(all[i].hmm.topology, hmm::Topology::Periodic);
    EXPECT_EQ(all[i].features.dims, 67);
    EXPECT_EQ(all[i].features.markerSet, "upper_body_20");
    EXPECT_EQ(all[i].training.sequences, 3);
    EXPECT_GT(all[i].training.frames, 0);
    EXPECT_LE(all[i].training.iterations, 10);
    EXPECT_GE(all[i].baseMarkers.size(), 3u);
  }
}

TEST(HmmCli, TrainKeepsOnlyTheFrameRangeOfAClip) {
  const std::string d = scratchDir("hmm_cli/range");
  const ToolRun r =
      tool({"train", "motion", "--name", "part", "--states", "4", "--iterations", "3", "--topology",
            "left_to_right", "synthetic:squat:1@20:139", "synthetic:squat:2@0:99", "-o", d});
  ASSERT_EQ(r.status, 0) << r.output;
  const hmm::MotionPrimitive p = hmm::loadMotionPrimitive(d + "/part.yaml");
  EXPECT_EQ(p.training.frames, 120 + 100);
  EXPECT_EQ(p.hmm.topology, hmm::Topology::LeftToRight);
}

TEST(HmmCli, RecognizeMarksTheRightModelBestForHeldOutPeople) {
  const std::vector<std::string> clips = {"synthetic:dual_arm_circle:100", "synthetic:bye_bye:101",
                                          "synthetic:bye_bye:102", "synthetic:dual_arm_circle:103"};
  std::vector<std::string> args = {"recognize", "--models", modelDir()};
  args.insert(args.end(), clips.begin(), clips.end());
  const ToolRun r = tool(args);
  ASSERT_EQ(r.status, 0) << r.output;
  const Table t = parse(r.output, kMotions);
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const std::string truth = clips[c].substr(10, clips[c].rfind(':') - 10);
    EXPECT_EQ(t.recognizedAs.at(clips[c]), truth) << r.output;
    for (const std::string& m : kMotions) {
      ASSERT_EQ(t.marked.at(m).size(), clips.size()) << r.output;
      EXPECT_EQ(t.marked.at(m)[c], m == truth) << r.output;  // exactly one '*' per column
    }
    EXPECT_GT(t.values.at(truth)[c],
              t.values.at(truth == "bye_bye" ? "dual_arm_circle" : "bye_bye")[c]);
  }
}

TEST(HmmCli, RecognizeWithMissingMarkersStillFindsTheMotion) {
  const std::vector<std::string> clips = {"synthetic:bye_bye:104", "synthetic:dual_arm_circle:105"};
  const ToolRun full = tool({"recognize", "--models", modelDir(), clips[0], clips[1]});
  const ToolRun partial = tool(
      {"recognize", "--models", modelDir(), "--missing", "0.2", "--seed", "7", clips[0], clips[1]});
  ASSERT_EQ(full.status, 0) << full.output;
  ASSERT_EQ(partial.status, 0) << partial.output;
  EXPECT_CONTAINS(partial.output, "20 % of the upper-body markers hidden");
  const Table a = parse(full.output, kMotions), b = parse(partial.output, kMotions);
  EXPECT_EQ(b.recognizedAs.at(clips[0]), "bye_bye") << partial.output;
  EXPECT_EQ(b.recognizedAs.at(clips[1]), "dual_arm_circle") << partial.output;
  // Hidden elements are marginalized: fewer observed dimensions, a different likelihood.
  EXPECT_NE(a.values.at("bye_bye")[0], b.values.at("bye_bye")[0]);
}

TEST(HmmCli, GeneratedC3dReadsBackAndIsRecognizedAsItsPrimitive) {
  const std::string out = scratchDir("hmm_cli/gen") + "/bye.c3d";
  const ToolRun r = tool({"generate", "--model", modelDir() + "/bye_bye.yaml", "-o", out});
  ASSERT_EQ(r.status, 0) << r.output;
  const mocap::MarkerSequence back = mocap::readC3d(out);
  EXPECT_CONTAINS(r.output, std::to_string(back.frameCount()) + " frames");
  EXPECT_GT(back.frameCount(), 50);
  EXPECT_DOUBLE_EQ(back.rateHz, 100.0);
  const mocap::MarkerSet set = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  ASSERT_EQ(back.markerCount(), set.size());
  for (int k : set.upperBody) EXPECT_TRUE(back.isVisible(back.frameCount() / 2, k));
  const ToolRun rec = tool({"recognize", "--models", modelDir(), out});
  ASSERT_EQ(rec.status, 0) << rec.output;
  EXPECT_EQ(parse(rec.output, kMotions).recognizedAs.at(out), "bye_bye") << rec.output;
}

TEST(HmmCli, GeneratedCsvHasAHeaderAndOneRowPerFrame) {
  const std::string dir = scratchDir("hmm_cli/gen");
  const std::vector<std::string> args = {
      "generate", "--model",    modelDir() + "/dual_arm_circle.yaml",
      "--method", "montecarlo", "--samples",
      "20",       "--frames",   "120",
      "--seed",   "3",          "-o"};
  std::vector<std::string> a1 = args, a2 = args;
  a1.push_back(dir + "/circle1.csv");
  a2.push_back(dir + "/circle2.csv");
  const ToolRun r = tool(a1);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_CONTAINS(r.output, "120 frames, 1.200 s");
  ASSERT_EQ(tool(a2).status, 0);
  const std::string text = readAll(dir + "/circle1.csv");
  EXPECT_EQ(text, readAll(dir + "/circle2.csv"));  // same seed, same performance
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("frame,time_s,", 0), 0u);
  const auto columns = std::count(line.begin(), line.end(), ',') + 1;
  EXPECT_EQ(columns, 2 + 3 * 24);
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ',') + 1, columns);
    EXPECT_EQ(std::stoi(line), rows);
    ++rows;
  }
  EXPECT_EQ(rows, 120);
}

TEST(HmmCli, BadArgumentsExitNonZeroNamingTheProblem) {
  const ToolRun topology = tool({"train", "motion", "--name", "x", "--topology", "circular",
                                 "synthetic:bye_bye:1", "-o", scratchDir("hmm_cli/bad")});
  EXPECT_NE(topology.status, 0);
  EXPECT_CONTAINS(topology.output, "--topology");
  const ToolRun name = tool({"train", "motion", "--name", "../x", "synthetic:bye_bye:1", "-o",
                             scratchDir("hmm_cli/bad")});
  EXPECT_NE(name.status, 0);
  EXPECT_CONTAINS(name.output, "--name '../x'");
  const ToolRun range = tool({"train", "motion", "--name", "x", "synthetic:bye_bye:1@10:99999",
                              "-o", scratchDir("hmm_cli/bad")});
  EXPECT_NE(range.status, 0);
  EXPECT_CONTAINS(range.output, "frame range 10:99999 is outside the recording");
  const ToolRun ext =
      tool({"generate", "--model", modelDir() + "/bye_bye.yaml", "-o", "/tmp/generated.txt"});
  EXPECT_NE(ext.status, 0);
  EXPECT_CONTAINS(ext.output, "must end in .c3d or .csv");
  const ToolRun missing =
      tool({"recognize", "--models", modelDir(), "--missing", "1.5", "synthetic:bye_bye:100"});
  EXPECT_NE(missing.status, 0);
  EXPECT_CONTAINS(missing.output, "--missing");
}

TEST(HmmCli, AnUnreadableClipIsNamed) {
  const std::string clip = scratchDir("hmm_cli/clips") + "/absent.c3d";
  const ToolRun train =
      tool({"train", "motion", "--name", "x", clip, "-o", scratchDir("hmm_cli/bad")});
  EXPECT_NE(train.status, 0);
  EXPECT_CONTAINS(train.output, clip);
  const ToolRun rec = tool({"recognize", "--models", modelDir(), "synthetic:moonwalk:1"});
  EXPECT_NE(rec.status, 0);
  EXPECT_CONTAINS(rec.output, "moonwalk");
}

TEST(HmmCli, ABadModelFolderOrFileIsNamed) {
  const ToolRun none =
      tool({"recognize", "--models", "/nonexistent/models", "synthetic:bye_bye:1"});
  EXPECT_NE(none.status, 0);
  EXPECT_CONTAINS(none.output, "/nonexistent/models");
  // A folder with one corrupted model (a flipped digit): the checksum names that file.
  const std::string dir = scratchDir("hmm_cli/corrupt");
  std::string text = readAll(modelDir() + "/bye_bye.yaml");
  const std::size_t digit = text.find_first_of("123456789", text.find("  means:") + 12);
  text[digit] = text[digit] == '9' ? '1' : static_cast<char>(text[digit] + 1);
  std::ofstream(dir + "/bye_bye.yaml") << text;
  std::filesystem::copy_file(modelDir() + "/dual_arm_circle.yaml", dir + "/dual_arm_circle.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  const ToolRun corrupt = tool({"recognize", "--models", dir, "synthetic:bye_bye:1"});
  EXPECT_NE(corrupt.status, 0);
  EXPECT_CONTAINS(corrupt.output, dir + "/bye_bye.yaml");
  EXPECT_CONTAINS(corrupt.output, "checksum mismatch");
  const ToolRun gen = tool({"generate", "--model", dir + "/bye_bye.yaml", "-o", dir + "/x.csv"});
  EXPECT_NE(gen.status, 0);
  EXPECT_CONTAINS(gen.output, "checksum mismatch");
}

}  // namespace
}  // namespace mimetic
