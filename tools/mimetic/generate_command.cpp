// `mimetic generate`: a motion primitive performed (sec. 4.5, footnote 8; Figs. 17-18): the
// feature trajectory the HMM expects (Monte Carlo average or expected state durations), turned
// back into markers with the base-frame model and starting pose of the first training clip,
// written as C3D (any mocap tool reads it) or CSV.
#include "generate_command.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "atomic_file.hpp"
#include "mimetic/learning/hmm/generation.hpp"
#include "mimetic/learning/hmm/model_file.hpp"
#include "mimetic/learning/mocap/c3d.hpp"

namespace mimetic::cli {

namespace {

enum class Method { Expected, MonteCarlo };

struct GenerateArgs {
  std::string model;
  std::string output;
  Method method = Method::Expected;
  int samples = 100;
  int frames = 0;
  unsigned seed = 1;
  std::string markerSet = mocap::defaultMarkerSetPath();
};

void writeCsv(const mocap::MarkerSequence& seq, const std::string& path) {
  std::string text = "frame,time_s";
  for (const std::string& id : seq.labels) {
    for (const char* axis : {"x", "y", "z"}) text += "," + id + "_" + axis + "_m";
  }
  text += "\n";
  char buf[64];
  for (int f = 0; f < seq.frameCount(); ++f) {
    std::snprintf(buf, sizeof buf, "%d,%.6f", f, f / seq.rateHz);
    text += buf;
    for (int k = 0; k < seq.markerCount(); ++k) {
      const bool visible = seq.isVisible(f, k);
      const Eigen::Vector3d p = seq.position(f, k);
      for (int a = 0; a < 3; ++a) {
        std::snprintf(buf, sizeof buf, visible ? ",%.6f" : ",", p[a]);  // empty: not generated
        text += buf;
      }
    }
    text += "\n";
  }
  writeFileAtomically(path, text);
}

void run(const GenerateArgs& a) {
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (ext != ".c3d" && ext != ".csv") {
    throw std::invalid_argument("-o " + a.output + ": the output must end in .c3d or .csv");
  }
  const hmm::MotionPrimitive p = hmm::loadMotionPrimitive(a.model);
  const mocap::MarkerSet set = mocap::loadMarkerSet(a.markerSet);
  if (p.features.markerSet != set.name) {
    throw std::invalid_argument(a.model + " was trained on marker set " + p.features.markerSet +
                                ", --markers gives " + set.name);
  }

  Eigen::MatrixXd features;
  if (a.method == Method::Expected) {
    features = hmm::generateExpectedDuration(p.hmm, a.frames);
  } else {
    hmm::MonteCarloOptions o;
    o.samples = a.samples;
    o.frames = a.frames;
    std::mt19937_64 rng(a.seed);
    features = hmm::generateMonteCarlo(p.hmm, o, rng);
  }
  hmm::normalizeBaseQuaternions(features);
  mocap::MarkerSequence markers = mocap::markersFromFeatures(
      features, set, hmm::baseFrameModel(p, set), p.initialBase, p.features.rateHz);
  markers.sourceFile = a.model;
  markers.format = mocap::SourceFormat::Synthetic;

  const std::filesystem::path parent = std::filesystem::path(a.output).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  if (ext == ".c3d") {
    mocap::writeC3d(markers, a.output);  // atomic (temp file + rename)
  } else {
    writeCsv(markers, a.output);
  }
  std::printf("generated %s (%s): %d frames, %.3f s at %.3f Hz, %d markers\n", p.name.c_str(),
              a.method == Method::Expected ? "expected durations" : "Monte Carlo",
              markers.frameCount(), markers.durationSeconds(), markers.rateHz,
              markers.markerCount());
  std::printf("wrote %s\n", a.output.c_str());
}

}  // namespace

void addGenerateCommand(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd =
      app.add_subcommand("generate", "Perform a motion primitive: markers from its HMM (sec. 4.5)");
  cmd->add_option("--model", args->model, "motion-primitive file (models/NAME.yaml)")->required();
  cmd->add_option("-o,--output", args->output, "OUT.c3d or OUT.csv")->required();
  const std::map<std::string, Method> methods{{"expected", Method::Expected},
                                              {"montecarlo", Method::MonteCarlo}};
  cmd->add_option("--method", args->method,
                  "expected (state durations 1/(1-a_jj)) | montecarlo (averaged samples)")
      ->transform(CLI::CheckedTransformer(methods))
      ->default_str("expected");
  cmd->add_option("--samples", args->samples, "Monte Carlo: sampled state sequences averaged")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "output frames (0: the model's expected length)")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Monte Carlo seed")->capture_default_str();
  cmd->add_option("--markers", args->markerSet, "marker set YAML")->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace mimetic::cli
