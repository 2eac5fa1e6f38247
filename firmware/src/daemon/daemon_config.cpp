// mimeticd's configuration (schema mimetic-daemon/1). The schema is declared once, in declare():
// every key with its type, bounds, unit and description. Two visitors walk it: Reader loads and
// validates a file (the allowed keys of each map come from the same declarations), Describer
// prints the summary of `mimeticd --check-config`. Defaults are the member initializers of
// DaemonConfig. Configure time only (allocates, throws).
#include "mimetic/firmware/daemon/daemon_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>

#include "mimetic/firmware/daemon/messages.hpp"
#include "mimetic/loader/config_error.hpp"
#include "mimetic/loader/yaml_node.hpp"

namespace mimetic::firmware::daemon {

namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Closed interval [min, max], or (min, max] if minOpen.
struct Range {
  double min = -kInf;
  double max = kInf;
  bool minOpen = false;
};

enum class PathKind {
  kRequiredFile,  ///< required; must name an existing file (LoadOptions::checkFilesExist)
  kRequired,      ///< required; not checked (the daemon creates it)
  kOptional,      ///< optional; "" keeps the meaning documented for the key
};

// The standard termios rates from 9600 up (the same list as shell/serial_port.cpp).
constexpr std::array<int, 18> kBaudRates = {9600,    19200,   38400,   57600,   115200,  230400,
                                            460800,  500000,  576000,  921600,  1000000, 1152000,
                                            1500000, 2000000, 2500000, 3000000, 3500000, 4000000};

std::string num(double value) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.10g", value);
  return buf.data();
}

std::string rangeText(const Range& r) {
  return std::string(r.minOpen ? "(" : "[") + num(r.min) + ", " + num(r.max) + "]";
}

/// What a node holds, for "got ..." in messages.
std::string got(const YamlNode& node) {
  if (node.isMap()) return "a map";
  if (node.isSequence()) return "a list";
  return "'" + node.asString() + "'";
}

double readNumber(const YamlNode& node, const Range& r, bool integer) {
  const bool bounded = std::isfinite(r.min) || std::isfinite(r.max);
  const std::string expected = std::string("expected ") + (integer ? "an integer" : "a number") +
                               (bounded ? " in " + rangeText(r) : std::string());
  double value = 0.0;
  try {
    value = node.asNumber();  // type and finiteness
  } catch (const ConfigError&) {
    node.fail(expected + ", got " + got(node));
  }
  const bool above = r.minOpen ? value > r.min : value >= r.min;
  if (!above || value > r.max || (integer && value != std::floor(value))) {
    node.fail(expected + ", got " + num(value));
  }
  return value;
}

bool readBool(const YamlNode& node) {
  if (!node.isMap() && !node.isSequence()) {
    const std::string text = node.asString();
    if (text == "true") return true;
    if (text == "false") return false;
  }
  node.fail("expected true or false, got " + got(node));
}

bool isIpv4(const std::string& s) {
  int parts = 0;
  std::size_t i = 0;
  while (true) {
    const std::size_t start = i;
    int value = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9' && i - start < 3) {
      value = value * 10 + (s[i] - '0');
      ++i;
    }
    const std::size_t length = i - start;
    // No leading zeros: inet_aton would read "010" as octal.
    if (length == 0 || value > 255 || (length > 1 && s[start] == '0')) return false;
    ++parts;
    if (i == s.size()) return parts == 4;
    if (s[i] != '.' || parts == 4) return false;
    ++i;
  }
}

std::string readIpv4(const YamlNode& node) {
  std::string text = node.isMap() || node.isSequence() ? std::string() : node.asString();
  if (!isIpv4(text)) {
    node.fail("expected a dotted-quad IPv4 address such as 192.168.1.20, got " + got(node));
  }
  return text;
}

std::string join(const std::vector<const char*>& items) {
  std::string out;
  for (const char* item : items) {
    if (!out.empty()) out += ", ";
    out += item;
  }
  return out;
}

// The schema, declared once. `V` is Reader (C = DaemonConfig) or Describer (C = const
// DaemonConfig). Order matters: schema first (a file of another kind fails on that, not on its
// keys), state_dir before recorder.directory (its default).
template <class V, class C>
void declare(V& v, C& c) {
  v.schema("schema", "schema id, exact string");
  v.path("robot", c.robot, PathKind::kRequiredFile, "robot YAML, schema mimetic-robot/1");
  v.path("can", c.can, PathKind::kRequiredFile, "CAN buses and devices, schema mimetic-can/1");
  v.path("markers", c.markers, PathKind::kRequiredFile,
         "human marker set, schema mimetic-markers/1");
  v.path("state_dir", c.stateDir, PathKind::kRequired,
         "trained models and recordings; created by mimeticd at start");
  v.section("shell", [&] {
    v.path("device", c.shell.device, PathKind::kOptional,
           "serial device such as /dev/ttyS1; \"\" opens a pty");
    v.path("symlink", c.shell.symlink, PathKind::kOptional,
           "pty only: symlink published to the pty slave; \"\" none");
    v.baud("baud", c.shell.baud, "bit/s", "baud rate of the serial device");
    v.number("arm_seconds", c.shell.armSeconds, Range{1, 600}, "s",
             "how long `arm` allows robot-moving commands");
  });
  v.section("mocap", [&] {
    v.number("port", c.mocap.port, Range{1, 65535}, "", "UDP port of the marker stream");
    v.ipv4("bind", c.mocap.bind, "IPv4 address to bind; 0.0.0.0 = all interfaces");
    v.ipv4List("allowed_sources", c.mocap.allowedSources, "IPv4 senders accepted; [] = any sender");
    v.section("lab_to_robot", [&] {
      v.vector3("translation", c.mocap.labToRobot.translation, Range{-100, 100}, "m",
                "lab origin in the robot's world frame [x, y, z]");
      v.number("yaw_deg", c.mocap.labToRobot.yawDeg, Range{-180, 180}, "deg",
               "rotation of the lab frame about the vertical axis");
    });
  });
  v.section("loop", [&] {
    v.number("period_ms", c.loop.periodMs, Range{0.5, 10}, "ms", "control period");
    v.number("phase_ms", c.loop.phaseMs, Range{0, 10}, "ms",
             "the loop wakes this far past multiples of its period (monotonic clock), away from "
             "the kernel's scheduler tick; < period_ms");
    v.number("rt_priority", c.loop.rtPriority, Range{0, 99}, "",
             "SCHED_FIFO priority of the loop thread; 0 = no SCHED_FIFO");
    v.number("rt_cpu", c.loop.rtCpu, Range{-1, 1023}, "",
             "CPU the loop thread is pinned to; -1 = not pinned");
    v.boolean("reserve_rt_cpu", c.loop.reserveRtCpu,
              "with rt_cpu >= 0: the daemon's other threads stay off that CPU");
    v.boolean("keep_cpu_awake", c.loop.keepCpuAwake,
              "with rt_cpu >= 0: a SCHED_IDLE spinner keeps that CPU from idling between ticks");
    v.boolean("dodge_interference", c.loop.dodgeInterference,
              "with keep_cpu_awake: the spinner moves the loop's phase away from the "
              "interruptions it sees near the loop's wake-up");
    v.boolean("lock_memory", c.loop.lockMemory, "mlockall(MCL_CURRENT | MCL_FUTURE) at start");
    v.number("overrun_fault_after", c.loop.overrunFaultAfter, Range{1, 1000}, "cycles",
             "consecutive overruns that are a fault");
    v.choice("setup_failure", c.loop.setupFailure,
             {std::pair{"fatal", rt::SetupFailurePolicy::kFatal},
              std::pair{"warning", rt::SetupFailurePolicy::kWarning}},
             "a failed real-time setup step stops mimeticd (fatal) or is reported (warning)");
  });
  v.section("damping", [&] {
    v.number("period_ms", c.damping.periodMs, Range{10, 500}, "ms", "period of the damping design");
    v.number("stale_ms", c.damping.staleMs, Range{20, 5000}, "ms",
             "a damping design older than this is stale; > damping.period_ms");
  });
  v.section("monitors", [&] {
    v.number("mocap_degraded_ms", c.monitors.mocapDegradedMs, Range{1, 1000}, "ms",
             "no mocap frame for this long: degraded");
    v.number("mocap_lost_ms", c.monitors.mocapLostMs, Range{1, 10000}, "ms",
             "no mocap frame for this long: lost; >= mocap_degraded_ms");
    v.number("stale_feedback_cycles", c.monitors.staleFeedbackCycles, Range{1, 1000}, "cycles",
             "cycles without fresh drive feedback before the alarm");
    v.number("joint_limit_margin_rad", c.monitors.jointLimitMarginRad, Range{0, 0.5}, "rad",
             "distance to a URDF joint limit that counts as near");
    v.number("velocity_limit_factor", c.monitors.velocityLimitFactor, Range{0.5, 3}, "",
             "overspeed above this factor times the URDF velocity limit");
    v.number("min_usable_markers", c.monitors.minUsableMarkers, Range{0, 64}, "markers",
             "fewer usable markers is an alarm");
  });
  v.section("homing", [&] {
    v.number("speed_fraction", c.homing.speedFraction, Range{0, 1, true}, "",
             "fraction of each joint's URDF velocity limit");
    v.number("min_seconds", c.homing.minSeconds, Range{0, 60}, "s", "shortest homing motion");
  });
  v.section("contact", [&] {
    v.number("force_limit_n", c.contact.forceLimitN, Range{1, 200}, "N",
             "wrist force limit in contact");
    v.number("d_min_m", c.contact.dMinM, Range{0.01, 2}, "m",
             "hand-marker distance of full contact; < d_free_m");
    v.number("d_free_m", c.contact.dFreeM, Range{0.01, 2}, "m",
             "hand-marker distance of free motion");
  });
  v.section("recorder", [&] {
    v.number("seconds", c.recorder.seconds, Range{1, 60}, "s",
             "length of the black-box ring of state and commands");
    v.path("directory", c.recorder.directory, PathKind::kOptional,
           "where black-box dumps go; \"\" = <state_dir>/recordings");
    v.path("demonstrations", c.recorder.demonstrations, PathKind::kOptional,
           "where Teaching's demonstrations go; \"\" = <state_dir>/demonstrations");
    v.number("demonstration_seconds", c.recorder.demonstrationSeconds, Range{1, 3600}, "s",
             "longest demonstration; a longer one is cut");
  });
  v.gains("gains", c.gains, "operator-settable gains {name, unit, min, max, default}");
}

// Loads a file into a DaemonConfig. Each map's allowed keys are the ones declare() visits in it.
class Reader {
 public:
  Reader(const YamlNode& root, fs::path baseDir, const LoadOptions& options)
      : baseDir_(std::move(baseDir)), options_(options) {
    if (!root.isMap()) root.fail("expected a map of settings (see config/mimeticd.yaml)");
    frames_.push_back(Frame{root, {}});
  }

  void schema(const char* key, const char* /*doc*/) {
    const YamlNode node = required(key, std::string("schema: ") + kDaemonSchema);
    const std::string text = node.isMap() || node.isSequence() ? std::string() : node.asString();
    if (text != kDaemonSchema) {
      node.fail(std::string("expected '") + kDaemonSchema + "', got " + got(node));
    }
  }

  template <class Body>
  void section(const char* key, Body&& body) {
    const std::optional<YamlNode> node = child(key);
    if (!node) return;  // every key of a section is optional: the defaults stay
    if (!node->isMap()) node->fail("expected a map of settings, got " + got(*node));
    frames_.push_back(Frame{*node, {}});
    std::forward<Body>(body)();
    checkUnknownKeys(frames_.back());
    frames_.pop_back();
  }

  void path(const char* key, std::string& field, PathKind kind, const char* doc) {
    const std::optional<YamlNode> node =
        kind == PathKind::kOptional ? child(key) : std::optional<YamlNode>(required(key, doc));
    if (!node) return;
    if (node->isMap() || node->isSequence()) node->fail("expected a path, got " + got(*node));
    const std::string text = node->asString();
    if (text.empty()) {
      if (kind != PathKind::kOptional)
        node->fail("expected a non-empty path (" + std::string(doc) + ")");
      field.clear();
      return;
    }
    fs::path resolved(text);
    if (resolved.is_relative()) resolved = baseDir_ / resolved;
    field = resolved.lexically_normal().string();
    if (kind == PathKind::kRequiredFile && options_.checkFilesExist) {
      std::error_code ec;
      if (fs::is_regular_file(field, ec)) return;
      const std::string why = fs::exists(field, ec) ? " is not a regular file" : " does not exist";
      node->fail("expected an existing file (" + std::string(doc) + "), but " + field + why +
                 (fs::path(text).is_relative()
                      ? " (relative paths start at the config file's folder)"
                      : ""));
    }
  }

  template <class T>
  void number(const char* key, T& field, const Range& range, const char* /*unit*/,
              const char* /*doc*/) {
    if (const std::optional<YamlNode> node = child(key)) {
      field = static_cast<T>(readNumber(*node, range, std::is_integral_v<T>));
    }
  }

  void baud(const char* key, int& field, const char* /*unit*/, const char* /*doc*/) {
    const std::optional<YamlNode> node = child(key);
    if (!node) return;
    std::string rates;
    for (const int rate : kBaudRates) rates += (rates.empty() ? "" : ", ") + std::to_string(rate);
    const std::string expected = "expected a standard baud rate (" + rates + ")";
    double value = 0.0;
    try {
      value = node->asNumber();
    } catch (const ConfigError&) {
      node->fail(expected + ", got " + got(*node));
    }
    const auto* match = std::find_if(kBaudRates.begin(), kBaudRates.end(), [value](int rate) {
      return static_cast<double>(rate) == value;
    });
    if (match == kBaudRates.end()) node->fail(expected + ", got " + num(value));
    field = *match;
  }

  void boolean(const char* key, bool& field, const char* /*doc*/) {
    if (const std::optional<YamlNode> node = child(key)) field = readBool(*node);
  }

  template <class E>
  void choice(const char* key, E& field, std::initializer_list<std::pair<const char*, E>> options,
              const char* /*doc*/) {
    const std::optional<YamlNode> node = child(key);
    if (!node) return;
    const std::string text = node->isMap() || node->isSequence() ? std::string() : node->asString();
    std::string names;
    for (const auto& [name, value] : options) {
      if (text == name) {
        field = value;
        return;
      }
      names += (names.empty() ? "" : ", ") + std::string(name);
    }
    node->fail("expected one of " + names + ", got " + got(*node));
  }

  void ipv4(const char* key, std::string& field, const char* /*doc*/) {
    if (const std::optional<YamlNode> node = child(key)) field = readIpv4(*node);
  }

  void ipv4List(const char* key, std::vector<std::string>& field, const char* /*doc*/) {
    const std::optional<YamlNode> node = child(key);
    if (!node) return;
    if (!node->isSequence()) node->fail("expected a list of IPv4 addresses, got " + got(*node));
    field.clear();
    for (std::size_t i = 0; i < node->size(); ++i) field.push_back(readIpv4(node->at(i)));
  }

  void vector3(const char* key, Eigen::Vector3d& field, const Range& range, const char* unit,
               const char* /*doc*/) {
    const std::optional<YamlNode> node = child(key);
    if (!node) return;
    if (!node->isSequence() || node->size() != 3) {
      node->fail("expected a list of 3 numbers [x, y, z] in " + std::string(unit) + ", got " +
                 (node->isSequence() ? "a list of " + std::to_string(node->size()) : got(*node)));
    }
    for (Eigen::Index i = 0; i < 3; ++i) {
      field[i] = readNumber(node->at(static_cast<std::size_t>(i)), range, false);
    }
  }

  void gains(const char* key, std::vector<GainSpec>& field, const char* /*doc*/) {
    const std::optional<YamlNode> node = child(key);
    if (!node) return;
    if (!node->isSequence()) node->fail("expected a list of gains, got " + got(*node));
    field.clear();
    for (std::size_t i = 0; i < node->size(); ++i) {
      const YamlNode item = node->at(i);
      if (!item.isMap()) item.fail("expected {name, unit, min, max, default}, got " + got(item));
      item.expectOnly({"name", "unit", "min", "max", "default"});
      GainSpec gain;
      const YamlNode name = item.at("name");
      gain.name = name.isMap() || name.isSequence() ? std::string() : name.asString();
      const GainName* known = nullptr;
      std::string names;
      for (const GainName& g : kGainNames) {
        if (g.name == gain.name) known = &g;
        names += (names.empty() ? "" : ", ") + std::string(g.name);
      }
      if (known == nullptr) {
        name.fail("expected one of the gains mimeticd applies (" + names + "), got " + got(name));
      }
      for (std::size_t j = 0; j < field.size(); ++j) {
        if (field[j].name == gain.name) {
          name.fail("duplicate gain '" + gain.name + "' (also " + node->path() + "[" +
                    std::to_string(j) + "]); expected unique names");
        }
      }
      const YamlNode unit = item.at("unit");
      if (unit.isMap() || unit.isSequence())
        unit.fail("expected a unit such as N/m, got " + got(unit));
      gain.unit = unit.asString();
      if (gain.unit != known->unit) {
        unit.fail("expected " + std::string(known->unit) + ", the unit of " + gain.name + ", got " +
                  got(unit));
      }
      gain.min = readNumber(item.at("min"), Range{}, false);
      gain.max = readNumber(item.at("max"), Range{}, false);
      if (gain.max < gain.min) {
        item.at("max").fail("expected max >= min (" + num(gain.min) + "), got " + num(gain.max));
      }
      const YamlNode def = item.at("default");
      gain.defaultValue = readNumber(def, Range{}, false);
      if (gain.defaultValue < gain.min || gain.defaultValue > gain.max) {
        def.fail("expected a number in [" + num(gain.min) + ", " + num(gain.max) +
                 "] (this gain's min and max), got " + num(gain.defaultValue));
      }
      field.push_back(std::move(gain));
    }
  }

  /// The top-level unknown-key check, after declare().
  void finish() { checkUnknownKeys(frames_.front()); }

 private:
  struct Frame {
    YamlNode node;
    std::vector<const char*> allowed;
  };

  std::optional<YamlNode> child(const char* key) {
    Frame& frame = frames_.back();
    frame.allowed.push_back(key);
    if (!frame.node.has(key)) return std::nullopt;
    return frame.node.at(key);
  }

  YamlNode required(const char* key, const std::string& form) {
    frames_.back().allowed.push_back(key);
    try {
      return frames_.back().node.at(key);
    } catch (const ConfigError& e) {
      throw ConfigError(e.where(), e.key(), e.problem() + " (expected " + form + ")");
    }
  }

  static void checkUnknownKeys(const Frame& frame) {
    for (const std::string& key : frame.node.keys()) {
      const bool known = std::any_of(frame.allowed.begin(), frame.allowed.end(),
                                     [&key](const char* allowed) { return key == allowed; });
      if (known) continue;
      const std::string problem = "unknown key; allowed here: " + join(frame.allowed);
      if (frame.node.has(key)) frame.node.at(key).fail(problem);
      frame.node.fail("unknown key '" + key + "'; allowed here: " + join(frame.allowed));
    }
  }

  fs::path baseDir_;
  LoadOptions options_;
  std::vector<Frame> frames_;
};

// Prints one line per setting: `  key.path    value unit    # description`.
class Describer {
 public:
  explicit Describer(std::ostringstream& out) : out_(out) {}

  void schema(const char* key, const char* doc) { line(key, kDaemonSchema, "", doc); }

  template <class Body>
  void section(const char* key, Body&& body) {
    prefix_.emplace_back(key);
    std::forward<Body>(body)();
    prefix_.pop_back();
  }

  void path(const char* key, const std::string& field, PathKind /*kind*/, const char* doc) {
    line(key, field.empty() ? "\"\"" : field, "", doc);
  }

  template <class T>
  void number(const char* key, const T& field, const Range& /*range*/, const char* unit,
              const char* doc) {
    line(key, num(static_cast<double>(field)), unit, doc);
  }

  void baud(const char* key, int field, const char* unit, const char* doc) {
    line(key, std::to_string(field), unit, doc);
  }

  void boolean(const char* key, bool field, const char* doc) {
    line(key, field ? "true" : "false", "", doc);
  }

  template <class E>
  void choice(const char* key, const E& field,
              std::initializer_list<std::pair<const char*, E>> options, const char* doc) {
    std::string text = "?";
    for (const auto& [name, value] : options) {
      if (value == field) text = name;
    }
    line(key, text, "", doc);
  }

  void ipv4(const char* key, const std::string& field, const char* doc) {
    line(key, field, "", doc);
  }

  void ipv4List(const char* key, const std::vector<std::string>& field, const char* doc) {
    std::string text;
    for (const std::string& address : field) text += (text.empty() ? "" : ", ") + address;
    line(key, "[" + text + "]", "", doc);
  }

  void vector3(const char* key, const Eigen::Vector3d& field, const Range& /*range*/,
               const char* unit, const char* doc) {
    line(key, "[" + num(field.x()) + ", " + num(field.y()) + ", " + num(field.z()) + "]", unit,
         doc);
  }

  void gains(const char* key, const std::vector<GainSpec>& field, const char* doc) {
    line(key, std::to_string(field.size()), "", doc);
    for (const GainSpec& g : field) {
      line((std::string(key) + "." + g.name).c_str(), num(g.defaultValue), g.unit.c_str(),
           ("default; the operator may set " + num(g.min) + " .. " + num(g.max)).c_str());
    }
  }

 private:
  void line(const char* key, const std::string& value, const char* unit, const char* doc) {
    std::string name;
    for (const std::string& p : prefix_) name += p + ".";
    name += key;
    std::string shown = value;
    if (*unit != '\0' && std::string_view(unit) != "1") shown += std::string(" ") + unit;
    out_ << "  " << name << std::string(name.size() < 36 ? 36 - name.size() : 1, ' ') << shown
         << std::string(shown.size() < 24 ? 24 - shown.size() : 1, ' ') << "# " << doc << '\n';
  }

  std::ostringstream& out_;
  std::vector<std::string> prefix_;
};

/// The node of `section.key` if the file has it.
std::optional<YamlNode> find(const YamlNode& root, const char* section, const char* key) {
  if (!root.has(section)) return std::nullopt;
  const YamlNode s = root.at(section);
  if (!s.has(key)) return std::nullopt;
  return s.at(key);
}

/// Fails on an inconsistent pair `section.first` / `section.second` at whichever key the file
/// sets (the second preferred): at least one is set, since the defaults are consistent.
[[noreturn]] void failPair(const YamlNode& root, const char* section, const char* first,
                           const char* second, const std::string& problem) {
  if (const auto node = find(root, section, second)) node->fail(problem);
  if (const auto node = find(root, section, first)) node->fail(problem);
  root.fail(problem);
}

void checkPairs(const YamlNode& root, const DaemonConfig& c) {
  if (!(c.contact.dMinM < c.contact.dFreeM)) {
    failPair(root, "contact", "d_min_m", "d_free_m",
             "expected contact.d_min_m < contact.d_free_m, got d_min_m " + num(c.contact.dMinM) +
                 " m >= d_free_m " + num(c.contact.dFreeM) + " m");
  }
  if (!(c.monitors.mocapLostMs >= c.monitors.mocapDegradedMs)) {
    failPair(root, "monitors", "mocap_degraded_ms", "mocap_lost_ms",
             "expected monitors.mocap_lost_ms >= monitors.mocap_degraded_ms, got mocap_lost_ms " +
                 num(c.monitors.mocapLostMs) + " ms < mocap_degraded_ms " +
                 num(c.monitors.mocapDegradedMs) + " ms");
  }
  if (!(c.loop.phaseMs < c.loop.periodMs)) {
    failPair(root, "loop", "period_ms", "phase_ms",
             "expected loop.phase_ms < loop.period_ms, got phase_ms " + num(c.loop.phaseMs) +
                 " ms >= period_ms " + num(c.loop.periodMs) + " ms");
  }
  if (!(c.damping.staleMs > c.damping.periodMs)) {
    failPair(root, "damping", "period_ms", "stale_ms",
             "expected damping.stale_ms > damping.period_ms, got stale_ms " +
                 num(c.damping.staleMs) + " ms <= period_ms " + num(c.damping.periodMs) + " ms");
  }
}

}  // namespace

std::vector<GainSpec> defaultGains() {
  return {
      GainSpec{"hand_spring_n_per_m", "N/m", 1000.0, 60000.0, 48000.0},
      GainSpec{"wrist_spring_n_per_m", "N/m", 0.0, 20000.0, 8000.0},
      GainSpec{"force_limit_n", "N", 1.0, 200.0, 50.0},
      GainSpec{"damping_ratio", "1", 0.3, 1.5, 0.7},
  };
}

DaemonConfig loadDaemonConfig(const std::string& path, const LoadOptions& options) {
  const YamlNode root = YamlNode::loadFile(path);
  DaemonConfig config;
  config.file = path;
  Reader reader(root, fs::absolute(path).parent_path(), options);
  declare(reader, config);
  reader.finish();
  checkPairs(root, config);
  if (config.recorder.directory.empty()) {
    config.recorder.directory = (fs::path(config.stateDir) / "recordings").string();
  }
  if (config.recorder.demonstrations.empty()) {
    config.recorder.demonstrations = (fs::path(config.stateDir) / "demonstrations").string();
  }
  return config;
}

std::string describe(const DaemonConfig& config) {
  std::ostringstream out;
  out << "mimeticd configuration" << (config.file.empty() ? std::string() : " from " + config.file)
      << '\n';
  Describer describer(out);
  declare(describer, config);
  return out.str();
}

}  // namespace mimetic::firmware::daemon
