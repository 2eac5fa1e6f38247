#include "mimetic/learning/hmm/model_file.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "mimetic/learning/io/atomic_file.hpp"
#include "mimetic/loader/config_error.hpp"
#include "mimetic/loader/yaml_node.hpp"

namespace mimetic::hmm {

namespace {

constexpr const char* kChecksumKey = "checksum: ";
constexpr const char* kChecksumPrefix = "fnv1a64:";

std::string number(double v) {
  return exactNumber(v);
}

template <typename Vector>
std::string list(const Vector& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i == 0 ? "" : ", ") + number(v[i]);
  return out + "]";
}

bool validName(std::string_view name) noexcept {
  return !name.empty() &&
         std::all_of(name.begin(), name.end(),
                     [](char c) {
                       return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                              (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
                     }) &&
         name != "." && name != "..";
}

// Ids and set names are written double-quoted; refusing quotes, backslashes and control
// characters keeps them verbatim without an escaping scheme.
bool quotable(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return c >= 0x20 && c < 0x7f && c != '"' && c != '\\';
  });
}

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

/// Everything but the checksum line, in the one canonical form.
std::string canonicalBody(const MotionPrimitive& p) {
  const GaussianHmm& m = p.hmm;
  if (!validName(p.name)) {
    throw std::invalid_argument("motion primitive name '" + p.name +
                                "' is not usable as a file name (letters, digits, _ - . only)");
  }
  if (!quotable(p.features.markerSet)) {
    throw std::invalid_argument("marker set name '" + p.features.markerSet +
                                "' must be printable ASCII without quotes or backslashes");
  }
  const int n = m.states();
  if (m.dims() != p.features.dims || m.variances.rows() != p.features.dims || m.means.cols() != n ||
      m.variances.cols() != n || m.A.rows() != n || m.A.cols() != n) {
    throw std::invalid_argument("motion primitive '" + p.name +
                                "': model sizes disagree with each other or with features.dims");
  }
  const bool full = m.covariance == Covariance::Full;
  if (full && m.covariances.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("motion primitive '" + p.name +
                                "': a full-covariance model needs one covariance per state");
  }

  std::string s;
  s +=
      "# A motion primitive of the mimesis model (Lee, Ott, Nakamura 2010, sec. 4): a continuous\n";
  s += "# HMM over the motion feature. Written by `mimetic train`; the checksum covers every "
       "value.\n";
  s += std::string("schema: ") + kModelSchema + "\n";
  s += std::string("kind: ") + kMotionPrimitiveKind + "\n";
  s += "name: " + quoted(p.name) + "\n";
  s += "features:\n";
  s += "  dims: " + std::to_string(p.features.dims) + "\n";
  s += "  rate_hz: " + number(p.features.rateHz) + "\n";
  s += "  marker_set: " + quoted(p.features.markerSet) + "\n";
  s += "hmm:\n";
  s += "  states: " + std::to_string(n) + "\n";
  s += std::string("  topology: ") + topologyName(m.topology) + "\n";
  s += std::string("  covariance: ") + covarianceName(m.covariance) + "\n";
  s += "  pi: " + list(m.pi) + "\n";
  s += "  A:  # row i: P(next state = j | state i)\n";
  for (int i = 0; i < n; ++i) s += "    - " + list(m.A.row(i)) + "\n";
  s += "  means:  # one row per state, dims values [feature units]\n";
  for (int j = 0; j < n; ++j) s += "    - " + list(m.means.col(j)) + "\n";
  s += "  variances:  # one row per state, dims values [feature units squared]\n";
  for (int j = 0; j < n; ++j) s += "    - " + list(m.variances.col(j)) + "\n";
  if (full) {
    s += "  covariances:  # per state: dims rows of dims values [feature units squared]\n";
    for (const Eigen::MatrixXd& c : m.covariances) {
      if (c.rows() != p.features.dims || c.cols() != p.features.dims) {
        throw std::invalid_argument("motion primitive '" + p.name +
                                    "': a covariance is not dims x dims");
      }
      for (Eigen::Index r = 0; r < c.rows(); ++r) {
        s += std::string(r == 0 ? "    - - " : "      - ") + list(c.row(r)) + "\n";
      }
    }
  }
  s += "training:\n";
  s += "  sequences: " + std::to_string(p.training.sequences) + "\n";
  s += "  frames: " + std::to_string(p.training.frames) + "\n";
  s += "  iterations: " + std::to_string(p.training.iterations) + "\n";
  s += "  log_likelihood: " + number(p.training.logLikelihood) + "\n";
  s += std::string("  converged: ") + (p.training.converged ? "true" : "false") + "\n";
  s += "generation:  # features -> markers: the first training clip's base\n";
  s += std::string("  base_fallback: ") + (p.baseFallback ? "true" : "false") + "\n";
  s += "  base_markers:  # id and point in the base frame [m]\n";
  for (const BaseMarker& b : p.baseMarkers) {
    if (!quotable(b.id)) {
      throw std::invalid_argument("base marker id '" + b.id +
                                  "' must be printable ASCII without quotes or backslashes");
    }
    s += "    - {id: " + quoted(b.id) + ", point: " + list(b.point) + "}\n";
  }
  s += "  initial_base:  # world pose of the base at the clip's first fitted frame [m]\n";
  s += "    position: " + list(p.initialBase.p) + "\n";
  s += "    rotation:\n";
  for (int r = 0; r < 3; ++r) s += "      - " + list(p.initialBase.R.row(r)) + "\n";
  return s;
}

/// A complete file ends with its checksum line (and a newline): anything cut short does not.
bool endsWithChecksumLine(const std::string& text) {
  if (text.empty() || text.back() != '\n') return false;
  const std::size_t start = text.rfind('\n', text.size() - 2);
  const std::size_t lineStart = start == std::string::npos ? 0 : start + 1;
  const std::string_view line(text.data() + lineStart, text.size() - 1 - lineStart);
  return line.size() == std::string_view(kChecksumKey).size() + 8 + 16 &&
         line.substr(0, std::string_view(kChecksumKey).size()) == kChecksumKey;
}

int readInt(const YamlNode& node, int min, int max) {
  const double v = node.asNumber(min, max);
  if (v != std::floor(v)) node.fail("expected an integer, got '" + node.asString() + "'");
  return static_cast<int>(v);
}

bool readBool(const YamlNode& node) {
  const std::string s = node.asString();
  if (s == "true") return true;
  if (s == "false") return false;
  node.fail("expected true or false, got '" + s + "'");
}

Eigen::VectorXd readVector(const YamlNode& node, int size, const std::string& what) {
  if (!node.isSequence() || node.size() != static_cast<std::size_t>(size)) {
    node.fail("expected a list of " + std::to_string(size) + " numbers (" + what + ")" +
              (node.isSequence() ? ", got " + std::to_string(node.size()) : ""));
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = node.at(static_cast<std::size_t>(i)).asNumber();
  return v;
}

/// rows x cols from a list of `rows` lists of `cols` numbers.
Eigen::MatrixXd readRows(const YamlNode& node, int rows, int cols, const std::string& what) {
  if (!node.isSequence() || node.size() != static_cast<std::size_t>(rows)) {
    node.fail("expected " + std::to_string(rows) + " rows (" + what + ")" +
              (node.isSequence() ? ", got " + std::to_string(node.size()) : ""));
  }
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    m.row(r) = readVector(node.at(static_cast<std::size_t>(r)), cols, what + " row").transpose();
  }
  return m;
}

Topology readTopology(const YamlNode& node) {
  const std::string s = node.asString();
  for (Topology t : {Topology::LeftToRight, Topology::Periodic, Topology::Ergodic}) {
    if (s == topologyName(t)) return t;
  }
  node.fail("expected left_to_right, periodic or ergodic, got '" + s + "'");
}

Covariance readCovariance(const YamlNode& node) {
  const std::string s = node.asString();
  if (s == "diagonal") return Covariance::Diagonal;
  if (s == "full") return Covariance::Full;
  node.fail("expected diagonal or full, got '" + s + "'");
}

std::string readQuotable(const YamlNode& node) {
  std::string s = node.asString();
  if (!quotable(s)) node.fail("expected printable ASCII without quotes or backslashes");
  return s;
}

GaussianHmm readHmm(const YamlNode& node, int dims) {
  GaussianHmm m;
  node.expectOnly(
      {"states", "topology", "covariance", "pi", "A", "means", "variances", "covariances"});
  const int n = readInt(node.at("states"), 1, 100000);
  m.topology = readTopology(node.at("topology"));
  m.covariance = readCovariance(node.at("covariance"));
  m.pi = readVector(node.at("pi"), n, "one probability per state");
  m.A = readRows(node.at("A"), n, n, "states x states transition probabilities");
  m.means = readRows(node.at("means"), n, dims, "per state, features.dims means").transpose();
  m.variances =
      readRows(node.at("variances"), n, dims, "per state, features.dims variances").transpose();
  if (m.covariance == Covariance::Full) {
    const YamlNode covs = node.at("covariances");
    if (!covs.isSequence() || covs.size() != static_cast<std::size_t>(n)) {
      covs.fail("expected one dims x dims matrix per state (" + std::to_string(n) + ")");
    }
    for (int j = 0; j < n; ++j) {
      m.covariances.push_back(
          readRows(covs.at(static_cast<std::size_t>(j)), dims, dims, "dims x dims covariance"));
    }
  } else if (node.has("covariances")) {
    node.at("covariances").fail("only a full-covariance model has covariances");
  }
  return m;
}

Pose readPose(const YamlNode& node) {
  node.expectOnly({"position", "rotation"});
  Pose pose;
  pose.p = readVector(node.at("position"), 3, "x, y, z [m]");
  const YamlNode rot = node.at("rotation");
  pose.R = readRows(rot, 3, 3, "rotation matrix");
  // The pose only positions generated markers; a loose tolerance keeps hand-made files usable.
  if (!((pose.R.transpose() * pose.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
        pose.R.determinant() > 0.0)) {
    rot.fail("expected a rotation matrix (orthonormal, determinant +1)");
  }
  return pose;
}

}  // namespace

bool isValidModelName(std::string_view name) noexcept {
  return validName(name);
}

std::string checksumText(std::string_view body) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%s%016" PRIx64, kChecksumPrefix, fnv1a64(body));
  return buf;
}

std::string exactNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "", "cannot open the file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ConfigError(path, "", "cannot read the file");
  return text;
}

std::uint64_t fnv1a64(std::string_view bytes) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

mocap::BaseFrameModel baseFrameModel(const MotionPrimitive& primitive,
                                     const mocap::MarkerSet& set) {
  mocap::BaseFrameModel model;
  for (const BaseMarker& b : primitive.baseMarkers) {
    const int k = set.index(b.id);
    if (k < 0) {
      throw std::invalid_argument("motion primitive '" + primitive.name + "': base marker '" +
                                  b.id + "' is not in marker set " + set.name);
    }
    model.markers.push_back(k);
    model.points.push_back(b.point);
  }
  model.fallback = primitive.baseFallback;
  model.referenceFrame = 0;
  return model;
}

std::vector<BaseMarker> baseMarkersOf(const mocap::BaseFrameModel& model,
                                      const mocap::MarkerSet& set) {
  if (model.referenceFrame < 0 || model.markers.size() != model.points.size()) {
    throw std::invalid_argument("no base-frame model (no frame showed all base markers)");
  }
  std::vector<BaseMarker> out;
  for (std::size_t i = 0; i < model.markers.size(); ++i) {
    const int k = model.markers[i];
    if (k < 0 || k >= set.size()) {
      throw std::invalid_argument("base-frame model marker index " + std::to_string(k) +
                                  " is outside marker set " + set.name);
    }
    out.push_back({set.markers[static_cast<std::size_t>(k)].id, model.points[i]});
  }
  return out;
}

std::string serializeMotionPrimitive(const MotionPrimitive& primitive) {
  const std::string body = canonicalBody(primitive);
  return body + kChecksumKey + checksumText(body) + "\n";
}

void saveMotionPrimitive(const MotionPrimitive& primitive, const std::string& path) {
  std::string text;
  try {
    validate(primitive.hmm);
    text = serializeMotionPrimitive(primitive);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("not saving " + path + ": " + e.what());
  }
  writeFileAtomically(path, text);
}

MotionPrimitive loadMotionPrimitive(const std::string& path) {
  const std::string text = readTextFile(path);
  if (text.empty()) throw ConfigError(path, "", "the file is empty");
  const bool complete = endsWithChecksumLine(text);
  const YamlNode root = [&] {
    try {
      return YamlNode::loadString(text, path);
    } catch (const ConfigError& e) {
      if (complete) throw;
      throw ConfigError(e.where(), e.key(),
                        e.problem() +
                            " (the file looks truncated: it does not end with its "
                            "checksum line)");
    }
  }();
  if (!root.isMap()) {
    root.fail(std::string("expected a motion-primitive file (a YAML map with schema: ") +
              kModelSchema + ")");
  }
  const YamlNode schema = root.at("schema");
  if (schema.asString() != kModelSchema) {
    schema.fail("unsupported schema '" + schema.asString() + "'; expected '" + kModelSchema + "'");
  }
  const YamlNode kind = root.at("kind");
  if (kind.asString() != kMotionPrimitiveKind) {
    kind.fail("expected '" + std::string(kMotionPrimitiveKind) + "', got '" + kind.asString() +
              "'");
  }
  if (!complete) {
    root.fail("the file is truncated: it does not end with its checksum line");
  }
  root.expectOnly(
      {"schema", "kind", "name", "features", "hmm", "training", "generation", "checksum"});

  MotionPrimitive p;
  const YamlNode name = root.at("name");
  p.name = name.asString();
  if (!validName(p.name)) name.fail("expected a name of letters, digits, _ - . only");

  const YamlNode features = root.at("features");
  features.expectOnly({"dims", "rate_hz", "marker_set"});
  p.features.dims = readInt(features.at("dims"), 1, 100000);
  p.features.rateHz = features.at("rate_hz").asNumber(0.0);
  if (!(p.features.rateHz > 0.0)) features.at("rate_hz").fail("expected a rate > 0 Hz");
  p.features.markerSet = readQuotable(features.at("marker_set"));

  p.hmm = readHmm(root.at("hmm"), p.features.dims);

  const YamlNode training = root.at("training");
  training.expectOnly({"sequences", "frames", "iterations", "log_likelihood", "converged"});
  p.training.sequences = readInt(training.at("sequences"), 0, 1 << 30);
  p.training.frames = readInt(training.at("frames"), 0, 2147483647);
  p.training.iterations = readInt(training.at("iterations"), 0, 1 << 30);
  p.training.logLikelihood = training.at("log_likelihood").asNumber();
  p.training.converged = readBool(training.at("converged"));

  const YamlNode generation = root.at("generation");
  generation.expectOnly({"base_fallback", "base_markers", "initial_base"});
  p.baseFallback = readBool(generation.at("base_fallback"));
  const YamlNode markers = generation.at("base_markers");
  if (markers.size() < 3) markers.fail("expected at least 3 base markers (Horn's method)");
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const YamlNode m = markers.at(i);
    m.expectOnly({"id", "point"});
    p.baseMarkers.push_back({readQuotable(m.at("id")), m.at("point").asVector3()});
  }
  p.initialBase = readPose(generation.at("initial_base"));

  // The checksum is over the canonical form of what was parsed, so it catches any changed
  // value (a flipped digit, an edited probability) however the file was laid out.
  const YamlNode checksum = root.at("checksum");
  const std::string stored = checksum.asString();
  const std::string actual = checksumText(canonicalBody(p));
  if (stored != actual) {
    checksum.fail("checksum mismatch: the file says " + stored + " but its content hashes to " +
                  actual + " (the file was edited or corrupted)");
  }
  try {
    validate(p.hmm);
  } catch (const std::invalid_argument& e) {
    root.at("hmm").fail(std::string("invalid model: ") + e.what());
  }
  return p;
}

std::vector<MotionPrimitive> loadModelDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ConfigError(dir, "", "not a folder of model files");
  std::vector<std::string> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".yaml" && it->is_regular_file(ec)) {
      files.push_back(it->path().string());
    }
  }
  if (ec) throw ConfigError(dir, "", "cannot read the folder: " + ec.message());
  if (files.empty()) throw ConfigError(dir, "", "no motion-primitive files (*.yaml) in the folder");
  std::sort(files.begin(), files.end());

  std::vector<std::pair<MotionPrimitive, std::string>> loaded;
  loaded.reserve(files.size());
  for (const std::string& f : files) loaded.emplace_back(loadMotionPrimitive(f), f);
  // Ties broken by path, so a duplicate is reported against the same file every time.
  std::sort(loaded.begin(), loaded.end(), [](const auto& a, const auto& b) {
    return a.first.name != b.first.name ? a.first.name < b.first.name : a.second < b.second;
  });
  for (std::size_t i = 1; i < loaded.size(); ++i) {
    if (loaded[i].first.name == loaded[i - 1].first.name) {
      throw ConfigError(
          loaded[i].second, "name",
          "motion primitive '" + loaded[i].first.name + "' is also in " + loaded[i - 1].second);
    }
  }
  std::vector<MotionPrimitive> out;
  out.reserve(loaded.size());
  for (auto& entry : loaded) out.push_back(std::move(entry.first));
  return out;
}

}  // namespace mimetic::hmm
