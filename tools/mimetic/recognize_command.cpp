// `mimetic recognize`: recognition as the argmax of log P(O|λ) over the motion primitives
// (sec. 4.1, eq. 5), printed in the layout of the paper's Table 1 (sec. 6.2): one row per HMM,
// one column per observation, the best of each column marked with '*'. With --missing, a
// fraction of the upper-body markers is hidden in every frame (partial observation, Lee &
// Nakamura 2005), and the hidden elements are marginalized.
#include "recognize_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "clip_features.hpp"
#include "mimetic/learning/hmm/model_file.hpp"
#include "mimetic/learning/hmm/observations.hpp"

namespace mimetic::cli {

namespace {

struct RecognizeArgs {
  std::string models = "models";
  std::vector<std::string> clips;
  double missing = 0.0;
  unsigned seed = 1;
  std::string markerSet = mocap::defaultMarkerSetPath();
  std::string asf;
};

std::string formatLogLikelihood(double v, bool best) {
  char buf[48];
  if (std::isfinite(v)) {
    std::snprintf(buf, sizeof buf, "%.2f%s", v, best ? "*" : " ");
  } else {
    std::snprintf(buf, sizeof buf, "%s ", v < 0 ? "-inf" : "nan");
  }
  return buf;
}

void run(const RecognizeArgs& a) {
  const std::vector<hmm::MotionPrimitive> primitives = hmm::loadModelDirectory(a.models);
  const mocap::MarkerSet set = mocap::loadMarkerSet(a.markerSet);
  mocap::RecordingOptions ro;
  ro.asfPath = a.asf;
  std::vector<hmm::GaussianHmm> models;
  for (const hmm::MotionPrimitive& p : primitives) {
    if (p.features.markerSet != set.name) {
      throw std::invalid_argument("model " + p.name + " was trained on marker set " +
                                  p.features.markerSet + ", the clips use " + set.name +
                                  " (--markers)");
    }
    models.push_back(p.hmm);
  }

  std::vector<hmm::Recognition> results;
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    const mocap::FeatureSequence f = clipFeatures(a.clips[c], set, ro);
    for (const hmm::MotionPrimitive& p : primitives) {
      if (p.features.dims != f.dims) {
        throw std::invalid_argument("model " + p.name + " has " + std::to_string(p.features.dims) +
                                    "-D features, " + a.clips[c] + " has " +
                                    std::to_string(f.dims));
      }
      if (std::abs(p.features.rateHz - f.rateHz) > 1e-6 * p.features.rateHz) {
        std::fprintf(stderr,
                     "mimetic: warning: %s is at %.3f Hz, model %s was trained at %.3f Hz; "
                     "log-likelihoods are not comparable across rates\n",
                     a.clips[c].c_str(), f.rateHz, p.name.c_str(), p.features.rateHz);
      }
    }
    hmm::Sequence seq = hmm::observationsFromFeatures(f);
    if (a.missing > 0.0) {
      std::mt19937_64 rng(a.seed + c);  // one stream per clip: the same clip hides the same
      seq = hmm::hideMarkers(std::move(seq), a.missing, rng);
    }
    results.push_back(hmm::recognize(models, seq));
  }

  if (a.missing > 0.0) {
    std::printf(
        "partial observation: %.0f %% of the upper-body markers hidden per frame (seed %u)\n",
        100.0 * a.missing, a.seed);
  }
  std::size_t nameWidth = 8;  // "HMM name"
  for (const hmm::MotionPrimitive& p : primitives) nameWidth = std::max(nameWidth, p.name.size());
  std::vector<std::size_t> width;
  for (const std::string& clip : a.clips) width.push_back(std::max<std::size_t>(clip.size(), 12));
  std::printf("log-likelihood log P(O|lambda) of each observation (column) under each HMM (row)\n");
  std::printf("%-*s", static_cast<int>(nameWidth), "HMM name");
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    std::printf("  %*s ", static_cast<int>(width[c]), a.clips[c].c_str());
  }
  std::printf("\n");
  for (std::size_t m = 0; m < primitives.size(); ++m) {
    std::printf("%-*s", static_cast<int>(nameWidth), primitives[m].name.c_str());
    for (std::size_t c = 0; c < a.clips.size(); ++c) {
      const auto mi = static_cast<Eigen::Index>(m);
      const bool best =
          results[c].best == static_cast<int>(m) && std::isfinite(results[c].logLikelihoods[mi]);
      std::printf("  %*s", static_cast<int>(width[c]) + 1,
                  formatLogLikelihood(results[c].logLikelihoods[mi], best).c_str());
    }
    std::printf("\n");
  }
  for (std::size_t c = 0; c < a.clips.size(); ++c) {
    const hmm::Recognition& r = results[c];
    if (r.best < 0 || !std::isfinite(r.logLikelihoods[r.best])) {
      std::printf("%s: not recognized (impossible under every model)\n", a.clips[c].c_str());
      continue;
    }
    int second = -1;
    for (Eigen::Index m = 0; m < r.logLikelihoods.size(); ++m) {
      if (m != r.best && (second < 0 || r.logLikelihoods[m] > r.logLikelihoods[second])) {
        second = static_cast<int>(m);
      }
    }
    std::printf("%s: recognized as %s", a.clips[c].c_str(),
                primitives[static_cast<std::size_t>(r.best)].name.c_str());
    if (second >= 0) {
      std::printf(" (%.2f above %s)", r.logLikelihoods[r.best] - r.logLikelihoods[second],
                  primitives[static_cast<std::size_t>(second)].name.c_str());
    }
    std::printf("\n");
  }
}

}  // namespace

void addRecognizeCommand(CLI::App& app) {
  auto args = std::make_shared<RecognizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "recognize", "Recognize clips with the motion primitives of a folder (Table 1)");
  cmd->add_option("--models", args->models, "folder of motion-primitive files (*.yaml)")
      ->capture_default_str();
  cmd->add_option("clips", args->clips,
                  "recordings (C3D, TRC, AMC, synthetic:MOTION[:SEED]), each optionally "
                  "@FIRST:LAST (0-based frames, inclusive)")
      ->required();
  cmd->add_option("--missing", args->missing,
                  "fraction of upper-body markers hidden per frame (partial observation)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--seed", args->seed, "seed of the hidden markers")->capture_default_str();
  cmd->add_option("--markers", args->markerSet, "marker set YAML")->capture_default_str();
  cmd->add_option("--asf", args->asf, "skeleton for AMC clips");
  cmd->callback([args] { run(*args); });
}

}  // namespace mimetic::cli
