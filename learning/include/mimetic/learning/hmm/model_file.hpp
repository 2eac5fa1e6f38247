#pragma once
// Motion-primitive files (schema "mimetic-hmm/1", kind "motion_primitive"): a trained
// continuous HMM over the motion feature (sec. 4.3, 4.5), what it was trained on, and what
// generation needs to turn its feature trajectories back into markers (the base-frame model of
// the first training clip and where that clip's base started).
//
// The file is YAML a person can read. Doubles are written with 17 significant digits, so a
// save/load round trip is bit-exact. The last line is a checksum (FNV-1a 64) over the canonical
// serialization of everything else: a load re-serializes what it parsed and compares, so any
// edited value, a truncated file or a corrupted byte is refused instead of silently used.
// Saving is atomic (temp file + rename). Not real-time safe: configure time only.
//
// Example (abridged):
//   schema: mimetic-hmm/1
//   kind: motion_primitive
//   name: "bye_bye"
//   features: {dims: 67, rate_hz: 100, marker_set: "upper_body_20"}
//   hmm:
//     states: 20
//     topology: periodic
//     covariance: diagonal
//     pi: [0.050000000000000003, ...]
//     A:          # N rows of N
//       - [0.91200000000000003, 0.087999999999999995, 0, ...]
//     means:      # one row per state, dims values [feature units]
//     variances:  # one row per state, dims values [feature units^2]
//     covariances:  # full only: per state, dims rows of dims
//   training: {sequences: 3, frames: 1260, iterations: 14, log_likelihood: 2.1e5, converged: true}
//   generation:
//     base_fallback: false
//     base_markers:  # the base-frame model: marker id and its point in the base frame [m]
//       - {id: "l_asis", point: [0.13, 0.05, 0]}
//     initial_base: {position: [x, y, z], rotation: [[r00, r01, r02], [...], [...]]}  # world [m]
//   checksum: "fnv1a64:0123456789abcdef"

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mimetic/control/se3.hpp"
#include "mimetic/learning/hmm/gaussian_hmm.hpp"
#include "mimetic/learning/mocap/features.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"

namespace mimetic::hmm {

constexpr const char* kModelSchema = "mimetic-hmm/1";
constexpr const char* kMotionPrimitiveKind = "motion_primitive";

/// The feature space a model lives in.
struct FeatureDescription {
  int dims = 0;           ///< 7 + 3 * upper-body markers (67 for upper_body_20)
  double rateHz = 0.0;    ///< frame rate of the training features [Hz]
  std::string markerSet;  ///< MarkerSet::name the features were extracted with
};

struct TrainingSummary {
  int sequences = 0;           ///< training clips
  int frames = 0;              ///< frames over all clips
  int iterations = 0;          ///< Baum-Welch M-steps
  double logLikelihood = 0.0;  ///< final summed log P(O|λ) (eq. 5)
  bool converged = false;
};

/// One marker of the base-frame model by id (the file does not depend on set indices).
struct BaseMarker {
  std::string id;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< in the anatomical base frame [m]
};

struct MotionPrimitive {
  std::string name;  ///< [A-Za-z0-9_.-]+, also the file stem the tools use
  FeatureDescription features;
  GaussianHmm hmm;
  TrainingSummary training;
  std::vector<BaseMarker> baseMarkers;  ///< from the first training clip
  bool baseFallback = false;            ///< that model was built from the trunk markers
  Pose initialBase;  ///< world pose of that clip's base at its first fitted frame [m]
};

/// The base-frame model of `set` a primitive's markers describe (for markersFromFeatures).
/// Throws std::invalid_argument naming the primitive and a marker id the set does not have.
mocap::BaseFrameModel baseFrameModel(const MotionPrimitive& primitive, const mocap::MarkerSet& set);

/// The base-marker part of a MotionPrimitive from a feature extraction's base model.
/// Throws std::invalid_argument if `model` has no reference frame or indexes outside `set`.
std::vector<BaseMarker> baseMarkersOf(const mocap::BaseFrameModel& model,
                                      const mocap::MarkerSet& set);

/// True if `name` can name a primitive: [A-Za-z0-9_.-]+, not "." or "..".
bool isValidModelName(std::string_view name) noexcept;

/// FNV-1a 64-bit hash of `bytes`.
std::uint64_t fnv1a64(std::string_view bytes) noexcept;
/// "fnv1a64:" and the hash of `body` in 16 hex digits: the checksum line's value, shared by
/// every project file that guards its body this way (model files, the motion library sidecar).
std::string checksumText(std::string_view body);
/// A double in 17 significant digits: the shortest width that always round-trips exactly.
std::string exactNumber(double v);
/// The whole file as text. Throws ConfigError naming the path when it cannot be opened or read.
std::string readTextFile(const std::string& path);

/// The full file text (canonical body + checksum line). Does not validate the model, so tests
/// can build files that are well-formed but hold an invalid model; saveMotionPrimitive does.
/// Throws std::invalid_argument on an unusable name or marker id (not writable as a file stem
/// or YAML scalar) or on sizes that disagree with `features.dims`.
std::string serializeMotionPrimitive(const MotionPrimitive& primitive);

/// Validates (hmm::validate, the name, sizes) and writes `path` atomically: on any failure the
/// previous file at `path` is left as it was. Throws std::invalid_argument (invalid model) or
/// std::runtime_error (I/O), naming the path.
void saveMotionPrimitive(const MotionPrimitive& primitive, const std::string& path);

/// Loads and checks a motion-primitive file. Throws ConfigError naming the file, the key path and
/// the problem: not YAML, wrong schema or kind, a missing or unknown key, a value of the wrong
/// form or size, a truncated file, a checksum mismatch, or a model hmm::validate refuses.
MotionPrimitive loadMotionPrimitive(const std::string& path);

/// Every *.yaml file of `dir` as a motion primitive, sorted by name. Throws ConfigError for the
/// first bad file (naming it), on two files with the same name, or when `dir` is not a readable
/// folder or holds no *.yaml file.
std::vector<MotionPrimitive> loadModelDirectory(const std::string& dir);

}  // namespace mimetic::hmm
