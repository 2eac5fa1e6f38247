// `mimetic train motion`: a motion primitive (sec. 4.1, 4.5) from labelled clips. Each clip is a
// recording spec with an optional frame range (the supervisor's segmentation, sec. 6.4); its
// 67-D features with their visibility mask are the observation sequences of Baum-Welch.
#include "train_command.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "clip_features.hpp"
#include "mimetic/learning/hmm/model_file.hpp"
#include "mimetic/learning/hmm/observations.hpp"

namespace mimetic::cli {

namespace {

struct TrainArgs {
  std::string name;
  int states = 20;
  hmm::Topology topology = hmm::Topology::Periodic;
  hmm::Covariance covariance = hmm::Covariance::Diagonal;
  int iterations = 100;
  double tolerance = 1e-4;
  std::vector<std::string> clips;
  std::string output = "models";
  std::string markerSet = mocap::defaultMarkerSetPath();
  std::string asf;
};

double observedFraction(const mocap::FeatureSequence& f) {
  std::size_t n = 0;
  for (std::uint8_t m : f.mask) n += m != 0 ? 1 : 0;
  return f.mask.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(f.mask.size());
}

void run(const TrainArgs& a) {
  if (!hmm::isValidModelName(a.name)) {
    throw std::invalid_argument("--name '" + a.name +
                                "': use letters, digits, _ - . only (it names the model file)");
  }
  const mocap::MarkerSet set = mocap::loadMarkerSet(a.markerSet);
  mocap::RecordingOptions ro;
  ro.asfPath = a.asf;

  hmm::MotionPrimitive p;
  p.name = a.name;
  std::vector<hmm::Sequence> data;
  int frames = 0;
  for (const std::string& clip : a.clips) {
    const mocap::FeatureSequence f = clipFeatures(clip, set, ro);
    if (data.empty()) {
      p.features = {f.dims, f.rateHz, set.name};
      // Generation places markers with the first clip's base model and starting pose.
      p.baseMarkers = hmm::baseMarkersOf(f.baseModel, set);
      p.baseFallback = f.baseModel.fallback;
      for (std::size_t t = 0; t < f.baseValid.size(); ++t) {
        if (f.baseValid[t] != 0) {
          p.initialBase = f.basePose[t];
          break;
        }
      }
    } else if (f.rateHz != p.features.rateHz) {
      throw std::invalid_argument(clip + ": recorded at " + std::to_string(f.rateHz) + " Hz but " +
                                  a.clips.front() + " at " + std::to_string(p.features.rateHz) +
                                  " Hz; train one primitive from clips of one rate");
    }
    std::printf("clip %-40s %5d frames, %5.1f %% of feature elements observed\n", clip.c_str(),
                f.frames(), 100.0 * observedFraction(f));
    frames += f.frames();
    data.push_back(hmm::observationsFromFeatures(f));
  }

  hmm::TrainOptions o;
  o.states = a.states;
  o.topology = a.topology;
  o.covariance = a.covariance;
  o.maxIterations = a.iterations;
  o.tolerance = a.tolerance;
  hmm::TrainReport report;
  std::printf("training %s: %d states, %s, %s covariance, %zu clips, %d frames, %d dims\n",
              a.name.c_str(), a.states, hmm::topologyName(a.topology),
              hmm::covarianceName(a.covariance), data.size(), frames, p.features.dims);
  try {
    p.hmm = hmm::train(data, o, &report);
  } catch (const std::exception& e) {
    throw std::runtime_error("training " + a.name + " failed: " + e.what());
  }
  for (std::size_t i = 0; i < report.logLikelihood.size(); ++i) {
    std::printf("  iteration %3zu  log P(O|lambda) = %.3f\n", i, report.logLikelihood[i]);
  }
  p.training = {static_cast<int>(data.size()), frames, report.iterations,
                report.logLikelihood.empty() ? 0.0 : report.bestLogLikelihood(), report.converged};
  std::printf("%s after %d iterations, log-likelihood %.3f\n",
              report.converged ? "converged" : "NOT converged (iteration limit)", report.iterations,
              p.training.logLikelihood);

  std::filesystem::create_directories(a.output);
  const std::string path = (std::filesystem::path(a.output) / (a.name + ".yaml")).string();
  hmm::saveMotionPrimitive(p, path);
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

void addTrainCommand(CLI::App& app) {
  CLI::App* train = app.add_subcommand("train", "Train primitives of the mimesis model (sec. 4)");
  train->require_subcommand(1);
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = train->add_subcommand(
      "motion", "A motion primitive (continuous HMM over the 67-D feature) from clips");
  cmd->add_option("--name", args->name, "primitive name (the file is OUTPUT/NAME.yaml)")
      ->required();
  cmd->add_option("--states", args->states, "HMM states")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  const std::map<std::string, hmm::Topology> topologies{
      {"periodic", hmm::Topology::Periodic},
      {"left_to_right", hmm::Topology::LeftToRight},
      {"ergodic", hmm::Topology::Ergodic}};
  cmd->add_option("--topology", args->topology, "periodic | left_to_right | ergodic")
      ->transform(CLI::CheckedTransformer(topologies))
      ->default_str("periodic");
  const std::map<std::string, hmm::Covariance> covariances{{"diagonal", hmm::Covariance::Diagonal},
                                                           {"full", hmm::Covariance::Full}};
  cmd->add_option("--covariance", args->covariance, "diagonal | full")
      ->transform(CLI::CheckedTransformer(covariances))
      ->default_str("diagonal");
  cmd->add_option("--iterations", args->iterations, "Baum-Welch iterations at most")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance,
                  "stop when the log-likelihood gains less than this fraction")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("clips", args->clips,
                  "recordings (C3D, TRC, AMC, synthetic:MOTION[:SEED]), each optionally "
                  "@FIRST:LAST (0-based frames, inclusive)")
      ->required();
  cmd->add_option("-o,--output", args->output, "folder for the model file")->capture_default_str();
  cmd->add_option("--markers", args->markerSet, "marker set YAML")->capture_default_str();
  cmd->add_option("--asf", args->asf, "skeleton for AMC clips");
  cmd->callback([args] { run(*args); });
}

}  // namespace mimetic::cli
