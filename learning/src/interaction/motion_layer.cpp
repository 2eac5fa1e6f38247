#include "mimetic/learning/interaction/motion_layer.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include "mimetic/learning/hmm/observations.hpp"
#include "mimetic/learning/interaction/paper_interactions.hpp"
#include "mimetic/learning/io/atomic_file.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "mimetic/loader/config_error.hpp"
#include "mimetic/loader/yaml_node.hpp"

namespace mimetic::interaction {

namespace {

using Index = Eigen::Index;

constexpr const char* kLibrarySchema = "mimetic-motion-library/1";
constexpr const char* kLibraryFile = "motion_library.yaml";
constexpr const char* kPrimitiveFolder = "primitives";

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("motion library: " + what);
}

void checkOnline(const hmm::OnlineOptions& o) {
  // The per-element normalization needs the window's frames: exponential forgetting has none.
  require(o.window >= 1, "online.window must be >= 1 frame (the score is a window mean)");
  require(o.restartProbability >= 0.0 && o.restartProbability < 1.0,
          "online.restartProbability must be in [0, 1)");
}

const mocap::MarkerSet& markerSet() {
  static const mocap::MarkerSet set = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  return set;
}

mocap::FeatureSequence performance(mocap::Motion m, unsigned seed) {
  return mocap::extractFeatures(mocap::synthesize(mocap::randomSubject(m, seed), markerSet()),
                                markerSet());
}

/// The sidecar's canonical body (everything but the checksum line).
std::string libraryBody(const std::vector<mocap::Motion>& motions,
                        const std::vector<ThresholdCalibration>& cal, int decimation,
                        const hmm::OnlineOptions& online) {
  std::string s = std::string("schema: ") + kLibrarySchema + "\n";
  s += "decimation: " + std::to_string(decimation) + "\n";
  s += "online: {window: " + std::to_string(online.window) +
       ", restart_probability: " + hmm::exactNumber(online.restartProbability) + "}\n";
  s += "models:  # label = index in mocap::interactionMotions(); scores in nats per element\n";
  for (std::size_t m = 0; m < motions.size(); ++m) {
    const ThresholdCalibration& c = cal[m];
    s += "  - {motion: \"" + std::string(mocap::motionName(motions[m])) +
         "\", label: " + std::to_string(motionLabel(motions[m])) +
         ", threshold: " + hmm::exactNumber(c.threshold) +
         ", quantile: " + hmm::exactNumber(c.quantile) + ", median: " + hmm::exactNumber(c.median) +
         ", frames: " + std::to_string(c.frames) + "}\n";
  }
  return s;
}

int readInt(const YamlNode& node, int min, int max) {
  const double v = node.asNumber(min, max);
  if (v != std::floor(v)) node.fail("expected an integer, got '" + node.asString() + "'");
  return static_cast<int>(v);
}

/// q-quantile of `v` (sorted in place), linear interpolation between order statistics.
double quantile(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return (1.0 - f) * v[lo] + f * v[hi];
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// MotionPrimitiveLibrary

MotionPrimitiveLibrary MotionPrimitiveLibrary::train(const MotionLibraryOptions& options) {
  require(!options.motions.empty(), "no motions");
  for (std::size_t i = 0; i < options.motions.size(); ++i) {
    const mocap::Motion m = options.motions[i];
    require(motionLabel(m) >= 0, std::string(mocap::motionName(m)) +
                                     " is not a motion primitive of the interaction experiment");
    require(std::find(options.motions.begin(), options.motions.begin() + static_cast<long>(i), m) ==
                options.motions.begin() + static_cast<long>(i),
            std::string(mocap::motionName(m)) + " is listed twice");
  }
  require(options.exemplars >= 1, "exemplars must be >= 1");
  require(options.calibrationExemplars >= 1, "calibrationExemplars must be >= 1");
  require(options.states >= 1, "states must be >= 1");
  require(options.decimation >= 1, "decimation must be >= 1");
  require(options.thresholdQuantile >= 0.0 && options.thresholdQuantile <= 1.0,
          "thresholdQuantile must be in [0, 1]");
  require(std::isfinite(options.thresholdMargin) && options.thresholdMargin >= 0.0,
          "thresholdMargin must be finite and >= 0");
  checkOnline(options.online);

  MotionPrimitiveLibrary lib;
  lib.motions_ = options.motions;
  lib.decimation_ = options.decimation;
  lib.online_ = options.online;
  hmm::TrainOptions to;  // the recipe of tests/learning/test_hmm_synthetic.cpp
  to.states = options.states;
  to.topology = hmm::Topology::Periodic;
  to.covariance = hmm::Covariance::Diagonal;
  to.maxIterations = options.maxIterations;
  to.tolerance = options.tolerance;
  for (mocap::Motion m : options.motions) {
    hmm::MotionPrimitive p;
    p.name = mocap::motionName(m);
    std::vector<hmm::Sequence> data;
    int frames = 0;
    for (int e = 0; e < options.exemplars; ++e) {
      const mocap::FeatureSequence f = performance(m, options.firstSeed + static_cast<unsigned>(e));
      if (data.empty()) {
        // As `mimetic train motion`: generation uses the first clip's base model and start.
        p.features = {f.dims, f.rateHz / options.decimation, markerSet().name};
        p.baseMarkers = hmm::baseMarkersOf(f.baseModel, markerSet());
        p.baseFallback = f.baseModel.fallback;
        for (std::size_t t = 0; t < f.baseValid.size(); ++t) {
          if (f.baseValid[t] != 0) {
            p.initialBase = f.basePose[t];
            break;
          }
        }
      }
      data.push_back(hmm::observationsFromFeatures(f, options.decimation));
      frames += data.back().frames();
    }
    hmm::TrainReport report;
    try {
      p.hmm = hmm::train(data, to, &report);  // the best model EM saw (report.best)
    } catch (const std::exception& e) {
      throw std::runtime_error("motion library: training " + p.name + " failed: " + e.what());
    }
    p.training = {static_cast<int>(data.size()), frames, report.iterations,
                  report.bestLogLikelihood(), report.converged};
    lib.labels_.push_back(motionLabel(m));
    lib.models_.push_back(p.hmm);
    lib.primitives_.push_back(std::move(p));
  }

  // Calibration: the score each model gives held-out people doing its own motion, every frame
  // of each clip from a reset, as the recognizer computes it (no threshold yet).
  lib.calibration_.assign(lib.motions_.size(), ThresholdCalibration{
                                                   -std::numeric_limits<double>::infinity(),
                                                   0.0,
                                                   -std::numeric_limits<double>::infinity(),
                                                   0,
                                               });
  OnlineMotionRecognizer scorer(lib, OnlineMotionOptions{1});
  const unsigned firstHeldOut = options.firstSeed + static_cast<unsigned>(options.exemplars);
  for (std::size_t m = 0; m < lib.motions_.size(); ++m) {
    std::vector<double> own;
    for (int e = 0; e < options.calibrationExemplars; ++e) {
      const hmm::Sequence s =
          lib.observations(performance(lib.motions_[m], firstHeldOut + static_cast<unsigned>(e)));
      scorer.reset();
      for (int t = 0; t < s.frames(); ++t) {
        scorer.update(s, t);
        const double v = scorer.scores()(static_cast<Index>(m));
        if (scorer.frames() > 0 && std::isfinite(v)) own.push_back(v);
      }
    }
    if (own.empty()) {
      throw std::runtime_error("motion library: no calibration frame for " +
                               std::string(mocap::motionName(lib.motions_[m])));
    }
    ThresholdCalibration& c = lib.calibration_[m];
    c.frames = static_cast<int>(own.size());
    c.median = quantile(own, 0.5);
    c.quantile = quantile(own, options.thresholdQuantile);
    c.threshold = c.quantile - options.thresholdMargin;
  }
  return lib;
}

int MotionPrimitiveLibrary::modelOfLabel(int label) const noexcept {
  for (std::size_t m = 0; m < labels_.size(); ++m) {
    if (labels_[m] == label) return static_cast<int>(m);
  }
  return -1;
}

double MotionPrimitiveLibrary::frameRate() const noexcept {
  return primitives_.empty() ? 0.0 : primitives_.front().features.rateHz;
}

hmm::Sequence MotionPrimitiveLibrary::observations(const mocap::FeatureSequence& features) const {
  require(features.dims == dims(), "features have " + std::to_string(features.dims) +
                                       " dimensions, the library " + std::to_string(dims()));
  return hmm::observationsFromFeatures(features, decimation_);
}

void MotionPrimitiveLibrary::save(const std::string& dir) const {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(dir) / kPrimitiveFolder;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw std::runtime_error(folder.string() + ": cannot create the folder: " + ec.message());
  for (const hmm::MotionPrimitive& p : primitives_) {
    hmm::saveMotionPrimitive(p, (folder / (p.name + ".yaml")).string());
  }
  const std::string body = libraryBody(motions_, calibration_, decimation_, online_);
  writeFileAtomically((fs::path(dir) / kLibraryFile).string(),
                      body + "checksum: \"" + hmm::checksumText(body) + "\"\n");
}

MotionPrimitiveLibrary MotionPrimitiveLibrary::load(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string path = (fs::path(dir) / kLibraryFile).string();
  const YamlNode root = YamlNode::loadString(hmm::readTextFile(path), path);
  if (!root.isMap()) root.fail(std::string("expected a map with schema: ") + kLibrarySchema);
  const YamlNode schema = root.at("schema");
  if (schema.asString() != kLibrarySchema) {
    schema.fail("unsupported schema '" + schema.asString() + "'; expected '" + kLibrarySchema +
                "'");
  }
  root.expectOnly({"schema", "decimation", "online", "models", "checksum"});
  MotionPrimitiveLibrary lib;
  lib.decimation_ = readInt(root.at("decimation"), 1, 1000);
  const YamlNode online = root.at("online");
  online.expectOnly({"window", "restart_probability"});
  lib.online_.window = readInt(online.at("window"), 1, 1 << 20);
  lib.online_.restartProbability = online.at("restart_probability").asNumber(0.0, 1.0);
  if (!(lib.online_.restartProbability < 1.0)) {
    online.at("restart_probability").fail("expected a probability in [0, 1)");
  }
  const YamlNode models = root.at("models");
  if (!models.isSequence() || models.size() == 0) models.fail("expected a list of models");
  for (std::size_t i = 0; i < models.size(); ++i) {
    const YamlNode e = models.at(i);
    e.expectOnly({"motion", "label", "threshold", "quantile", "median", "frames"});
    const std::string name = e.at("motion").asString();
    const auto motion = mocap::motionFromName(name);
    if (!motion || motionLabel(*motion) < 0 || name != mocap::motionName(*motion)) {
      e.at("motion").fail("'" + name + "' is not a motion primitive of the interaction experiment");
    }
    if (std::find(lib.motions_.begin(), lib.motions_.end(), *motion) != lib.motions_.end()) {
      e.at("motion").fail("'" + name + "' is listed twice");
    }
    const int label = readInt(e.at("label"), -1, 1000);
    if (label != motionLabel(*motion)) {
      e.at("label").fail("the label of " + name + " is " + std::to_string(motionLabel(*motion)));
    }
    ThresholdCalibration c;
    c.threshold = e.at("threshold").asNumber();
    c.quantile = e.at("quantile").asNumber();
    c.median = e.at("median").asNumber();
    c.frames = readInt(e.at("frames"), 0, 2147483647);
    lib.motions_.push_back(*motion);
    lib.labels_.push_back(label);
    lib.calibration_.push_back(c);
  }
  const YamlNode checksum = root.at("checksum");
  const std::string actual =
      hmm::checksumText(libraryBody(lib.motions_, lib.calibration_, lib.decimation_, lib.online_));
  if (checksum.asString() != actual) {
    checksum.fail("checksum mismatch: the file says " + checksum.asString() +
                  " but its content hashes to " + actual + " (the file was edited or corrupted)");
  }
  for (mocap::Motion m : lib.motions_) {
    const std::string file =
        (fs::path(dir) / kPrimitiveFolder / (std::string(mocap::motionName(m)) + ".yaml")).string();
    hmm::MotionPrimitive p = hmm::loadMotionPrimitive(file);
    if (p.name != mocap::motionName(m)) {
      throw ConfigError(file, "name", "expected '" + std::string(mocap::motionName(m)) + "'");
    }
    if (!lib.primitives_.empty() &&
        (p.features.dims != lib.primitives_.front().features.dims ||
         p.features.rateHz != lib.primitives_.front().features.rateHz)) {
      throw ConfigError(file, "features",
                        "dims or rate differ from " + lib.primitives_.front().name);
    }
    if (p.hmm.covariance != hmm::Covariance::Diagonal) {
      throw ConfigError(file, "hmm.covariance", "online recognition takes diagonal models");
    }
    lib.models_.push_back(p.hmm);
    lib.primitives_.push_back(std::move(p));
  }
  return lib;
}

// ---------------------------------------------------------------------------------------------
// OnlineMotionRecognizer

const char* toString(MotionVerdict v) noexcept {
  switch (v) {
    case MotionVerdict::Pending:
      return "pending";
    case MotionVerdict::Known:
      return "known";
    case MotionVerdict::Unknown:
      return "unknown";
  }
  return "?";
}

OnlineMotionRecognizer::OnlineMotionRecognizer(const MotionPrimitiveLibrary& library,
                                               const OnlineMotionOptions& options)
    : filters_(
          [&]() -> const std::vector<hmm::GaussianHmm>& {
            if (library.size() == 0)
              throw std::invalid_argument("motion recognizer: empty library");
            checkOnline(library.onlineOptions());
            return library.models();
          }(),
          library.onlineOptions()),
      options_(options),
      labels_(library.labels()),
      window_(library.onlineOptions().window) {
  if (options.hysteresisFrames < 1) {
    throw std::invalid_argument("motion recognizer: hysteresisFrames must be >= 1");
  }
  if (!(std::isfinite(options.switchMargin) && options.switchMargin >= 0.0)) {
    throw std::invalid_argument("motion recognizer: switchMargin must be finite and >= 0");
  }
  thresholds_.resize(library.size());
  for (int m = 0; m < library.size(); ++m) {
    thresholds_(m) = library.calibration()[static_cast<std::size_t>(m)].threshold;
  }
  perElement_.setZero(library.size());
  observedRing_.assign(static_cast<std::size_t>(window_), 0);
  reset();
}

void OnlineMotionRecognizer::reset() noexcept {
  filters_.reset();
  perElement_.setZero();
  std::fill(observedRing_.begin(), observedRing_.end(), 0);
  observedInWindow_ = 0;
  estimate_ = MotionEstimate{};
  estimate_.score = std::numeric_limits<double>::quiet_NaN();
  candidate_ = MotionVerdict::Pending;
  candidateLabel_ = -1;
  candidateRun_ = 0;
  reportedModel_ = -1;
}

const MotionEstimate& OnlineMotionRecognizer::update(const hmm::Sequence& seq, int frame) noexcept {
  const auto d = static_cast<std::size_t>(seq.dims());
  return update(seq.values.col(frame).data(),
                seq.mask.empty() ? nullptr : &seq.mask[static_cast<std::size_t>(frame) * d]);
}

const MotionEstimate& OnlineMotionRecognizer::update(const double* values,
                                                     const std::uint8_t* mask) noexcept {
  const long slot = filters_.frames() % window_;  // the ring slot this frame will take
  const hmm::OnlineStatus status = filters_.update(values, mask);
  if (status == hmm::OnlineStatus::NonFinite) return estimate_;
  int observed = 0;
  for (int k = 0; k < dims(); ++k) observed += mask == nullptr || mask[k] != 0 ? 1 : 0;
  int& ring = observedRing_[static_cast<std::size_t>(slot)];
  observedInWindow_ += observed - ring;
  ring = observed;
  ++estimate_.framesInVerdict;
  if (observedInWindow_ <= 0) return estimate_;  // nothing seen in the window: keep the verdict
  perElement_ = filters_.scores() / static_cast<double>(observedInWindow_);

  Index best = 0;
  perElement_.maxCoeff(&best);
  // Score hysteresis: the reported primitive stays the frame's candidate until another one
  // explains the window better by switchMargin (frames every model explains alike, such as
  // the home pose that starts and ends every primitive, then keep the label).
  if (estimate_.verdict == MotionVerdict::Known && reportedModel_ >= 0 &&
      perElement_(best) < perElement_(reportedModel_) + options_.switchMargin) {
    best = reportedModel_;
  }
  estimate_.rawScore = perElement_(best);
  estimate_.rawLabel = labels_[static_cast<std::size_t>(best)];
  estimate_.threshold = thresholds_(best);
  if (status == hmm::OnlineStatus::NothingObserved) return estimate_;
  const bool known = estimate_.rawScore >= estimate_.threshold;
  estimate_.rawVerdict = known ? MotionVerdict::Known : MotionVerdict::Unknown;
  const int rawLabel = known ? estimate_.rawLabel : -1;

  // Hysteresis: the raw verdict must hold for hysteresisFrames frames in a row.
  if (estimate_.rawVerdict == candidate_ && rawLabel == candidateLabel_) {
    ++candidateRun_;
  } else {
    candidate_ = estimate_.rawVerdict;
    candidateLabel_ = rawLabel;
    candidateRun_ = 1;
  }
  if (candidateRun_ >= options_.hysteresisFrames &&
      (candidate_ != estimate_.verdict || candidateLabel_ != estimate_.label)) {
    estimate_.verdict = candidate_;
    estimate_.label = candidateLabel_;
    estimate_.framesInVerdict = 0;
    reportedModel_ = candidate_ == MotionVerdict::Known ? static_cast<int>(best) : -1;
  }
  estimate_.score =
      reportedModel_ >= 0 ? perElement_(reportedModel_) : std::numeric_limits<double>::quiet_NaN();
  return estimate_;
}

}  // namespace mimetic::interaction
