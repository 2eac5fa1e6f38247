#include "mimetic/firmware/shell/shell.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <exception>
#include <new>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "mimetic/firmware/build_info.hpp"

namespace mimetic::firmware::shell {

namespace {

using namespace std::string_view_literals;

constexpr std::array kTopics = {Topic::Status,     Topic::State,    Topic::Joints, Topic::Markers,
                                Topic::Ft,         Topic::Bus,      Topic::Faults, Topic::Loop,
                                Topic::Primitives, Topic::Recognize};
constexpr std::array kModes = {Mode::Imitation, Mode::Interaction, Mode::Teaching, Mode::Idle};
constexpr std::string_view kModeChoices = "imitation|interaction|teaching|idle";

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

/// 'word', with bytes a terminal would act on shown as '?', so an error stays one visible line.
std::string quoted(std::string_view word) {
  std::string q = "'";
  for (const char c : word) {
    const auto u = static_cast<unsigned char>(c);
    q.push_back(u < 0x20 || u == 0x7f ? '?' : c);
  }
  q.push_back('\'');
  return q;
}

/// Backend text flattened to one line (line breaks and other control bytes become spaces).
std::string oneLine(std::string_view text) {
  std::string s(text);
  for (char& c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string usageError(std::string_view what) {
  std::string s = "error: ";
  s.append(what);
  s.append(" (try 'help')\n");
  return s;
}

/// Shortest text that reads back as the same double (e.g. "2000", "0.5", "1e-06").
std::string formatNumber(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), r.ptr};
}

enum class NumberParse { Ok, NotANumber, NotFinite };

/// The whole word as a double (one leading '+' is accepted, as in "+5").
NumberParse parseNumber(std::string_view word, double& value) {
  if (!word.empty() && word.front() == '+') {
    word.remove_prefix(1);
    if (!word.empty() && word.front() == '-') return NumberParse::NotANumber;  // "+-5"
  }
  if (word.empty()) return NumberParse::NotANumber;
  const auto r = std::from_chars(word.data(), word.data() + word.size(), value);
  if (r.ec == std::errc::invalid_argument || r.ptr != word.data() + word.size()) {
    return NumberParse::NotANumber;
  }
  if (r.ec == std::errc::result_out_of_range) return NumberParse::NotFinite;  // e.g. 1e999
  return std::isfinite(value) ? NumberParse::Ok : NumberParse::NotFinite;
}

/// Columns a UTF-8 string takes on a terminal (continuation bytes take none).
std::size_t displayWidth(std::string_view s) {
  return static_cast<std::size_t>(std::count_if(
      s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xc0U) != 0x80U; }));
}

void appendPadded(std::string& out, std::string_view cell, std::size_t width) {
  out.append(cell);
  out.append(width - std::min(width, displayWidth(cell)) + 2, ' ');
}

std::string noArguments(std::string_view command, const std::vector<std::string_view>& words) {
  return usageError("'" + std::string(command) + "' takes no arguments, got " + quoted(words[1]));
}

}  // namespace

Shell::Shell(ShellBackend& backend, ShellConfig config, Clock clock)
    : backend_(backend),
      config_(config),
      clock_(std::move(clock)),
      assembler_(config.maxLineLength) {  // throws std::invalid_argument for 0
  if (config_.armDuration <= std::chrono::steady_clock::duration::zero()) {
    throw std::invalid_argument("shell: armDuration must be > 0");
  }
  if (!clock_) throw std::invalid_argument("shell: clock must be callable");
}

bool Shell::armed() const {
  return armedUntil_.has_value() && clock_() < *armedUntil_;
}

std::chrono::steady_clock::duration Shell::armRemaining() const {
  if (!armedUntil_) return std::chrono::steady_clock::duration::zero();
  return std::max(*armedUntil_ - clock_(), std::chrono::steady_clock::duration::zero());
}

std::string Shell::handleLine(std::string_view line) {
  if (line.size() > config_.maxLineLength) return overlong(line.size());
  const std::vector<std::string_view> words = splitWords(line);
  if (words.empty()) return {};
  try {
    return runCommand(words);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return "error: '" + std::string(words[0]) + "' failed: " + oneLine(e.what()) + "\n";
  }
}

std::string Shell::overlong(std::size_t length) const {
  return usageError("line too long (" + std::to_string(length) + " bytes, limit " +
                    std::to_string(config_.maxLineLength) + ")");
}

std::string Shell::runCommand(const std::vector<std::string_view>& words) {
  const std::string_view cmd = words[0];
  const bool extra = words.size() > 1;

  for (const Topic t : kTopics) {
    if (cmd == topicName(t)) return extra ? noArguments(cmd, words) : topic(t);
  }
  if (cmd == "help") return extra ? noArguments(cmd, words) : help();
  if (cmd == "gains") return gainsCommand(words);
  if (cmd == "mode") return modeCommand(words);
  if (cmd == "record") return recordCommand(words);
  if (cmd == "arm") {
    if (extra) return noArguments(cmd, words);
    armedUntil_ = clock_() + config_.armDuration;
    return "armed for " + formatNumber(std::chrono::duration<double>(config_.armDuration).count()) +
           " s (until 'disarm')\n";
  }
  if (cmd == "disarm") {
    if (extra) return noArguments(cmd, words);
    const bool was = armed();
    armedUntil_.reset();
    return was ? "disarmed\n" : "disarmed (was not armed)\n";
  }
  if (cmd == "estop") {
    if (extra) return noArguments(cmd, words);
    armedUntil_.reset();  // after a stop, moving again takes a deliberate new `arm`
    return action("estop", backend_.estop());
  }
  if (cmd == "reset") {
    if (extra) return noArguments(cmd, words);
    if (auto e = needsArm("reset")) return *e;
    return action("reset", backend_.reset());
  }
  return usageError("unknown command " + quoted(cmd));
}

std::optional<std::string> Shell::needsArm(std::string_view command) const {
  if (armed()) return std::nullopt;
  const std::string what = "'" + std::string(command) + "' needs 'arm' first";
  return usageError(armedUntil_ ? what + " (the last arm expired)" : what);
}

std::string Shell::action(std::string_view command, const ActionResult& result) const {
  if (!result.ok) {
    const std::string reason = oneLine(result.message);
    return "error: '" + std::string(command) +
           "' refused: " + (reason.empty() ? std::string("no reason given") : reason) + "\n";
  }
  const std::string note = oneLine(result.message);
  return note.empty() ? std::string("ok\n") : "ok: " + note + "\n";
}

std::string Shell::topic(Topic t) {
  std::string out;
  if (t == Topic::Status) {
    out = "mimeticd ";
    out += version();
    out += "\narmed: ";
    if (armed()) {
      const auto left = std::chrono::ceil<std::chrono::seconds>(armRemaining());
      out += "yes (" + std::to_string(left.count()) + " s left)\n";
    } else {
      out += "no\n";
    }
  }
  std::string text;
  backend_.describe(t, text);
  if (text.empty() && t != Topic::Status) text = "(no data)";
  out += text;
  if (!out.empty() && out.back() != '\n') out.push_back('\n');
  return out;
}

std::string Shell::help() const {
  const std::string arm =
      formatNumber(std::chrono::duration<double>(config_.armDuration).count()) + " s";
  std::string h =
      "commands (* needs 'arm' first):\n"
      "  help                   this list\n"
      "  status                 version, arming, summary\n"
      "  state                  supervisor state and mode\n"
      "  joints                 joint positions, velocities, torques\n"
      "  markers                mocap markers\n"
      "  ft                     force/torque sensors\n"
      "  bus                    bus statistics\n"
      "  faults                 active and recent faults\n"
      "  loop                   loop latency and compute histograms\n"
      "  primitives             learned motion primitives\n"
      "  recognize              online recognition result\n"
      "  record start|stop      record a demonstration (* start)\n"
      "  gains get [NAME]       the gain table, or one gain\n"
      "* gains set NAME VALUE   set a gain within its bounds\n"
      "* mode imitation|interaction|teaching|idle\n"
      "  estop                  emergency stop (never needs arm; disarms)\n"
      "* reset                  clear faults\n";
  h += "  arm                    allow * commands for " + arm + "\n";
  h += "  disarm                 end arming now\n";
  return h;
}

std::string Shell::modeCommand(const std::vector<std::string_view>& words) {
  if (words.size() < 2) {
    return usageError("'mode' needs one of " + std::string(kModeChoices) + ", got nothing");
  }
  if (words.size() > 2)
    return usageError("'mode' takes one argument, got extra " + quoted(words[2]));
  for (const Mode m : kModes) {
    if (words[1] != modeName(m)) continue;
    if (auto e = needsArm("mode")) return *e;
    const std::string command = "mode " + std::string(modeName(m));
    ActionResult r = backend_.setMode(m);
    if (r.ok && r.message.empty()) r.message = command + " requested";
    return action(command, r);
  }
  return usageError("'mode' needs one of " + std::string(kModeChoices) + ", got " +
                    quoted(words[1]));
}

std::string Shell::recordCommand(const std::vector<std::string_view>& words) {
  if (words.size() < 2) return usageError("'record' needs one of start|stop, got nothing");
  const std::string_view sub = words[1];
  if (sub != "start" && sub != "stop") {
    return usageError("'record' needs one of start|stop, got " + quoted(sub));
  }
  const std::string command = "record " + std::string(sub);
  if (words.size() > 2) {
    return usageError("'" + command + "' takes no further arguments, got " + quoted(words[2]));
  }
  if (sub == "stop") return action(command, backend_.recordStop());
  if (auto e = needsArm(command)) return *e;
  return action(command, backend_.recordStart());
}

std::string Shell::gainsCommand(const std::vector<std::string_view>& words) {
  if (words.size() < 2) return usageError("'gains' needs one of get|set, got nothing");
  const std::string_view sub = words[1];
  if (sub != "get" && sub != "set") {
    return usageError("'gains' needs one of get|set, got " + quoted(sub));
  }

  if (sub == "get") {
    if (words.size() > 3) {
      return usageError("'gains get' takes at most one NAME, got extra " + quoted(words[3]));
    }
    gains_.clear();
    backend_.gains(gains_);
    if (words.size() == 3) {
      const auto it = std::find_if(gains_.begin(), gains_.end(),
                                   [&](const GainInfo& g) { return g.name == words[2]; });
      if (it == gains_.end()) {
        return usageError("unknown gain " + quoted(words[2]) + "; 'gains get' lists them");
      }
      return it->name + " = " + formatNumber(it->current) + " " + it->unit + " (min " +
             formatNumber(it->min) + ", max " + formatNumber(it->max) + ")\n";
    }
    if (gains_.empty()) return "(no gains)\n";
    std::vector<std::array<std::string, 5>> rows;
    rows.push_back({"name", "unit", "min", "max", "current"});
    for (const GainInfo& g : gains_) {
      rows.push_back(
          {g.name, g.unit, formatNumber(g.min), formatNumber(g.max), formatNumber(g.current)});
    }
    std::array<std::size_t, 5> width{};
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) {
        width[c] = std::max(width[c], displayWidth(row[c]));
      }
    }
    std::string out;
    for (const auto& row : rows) {
      for (std::size_t c = 0; c + 1 < row.size(); ++c) appendPadded(out, row[c], width[c]);
      out += row.back();
      out += '\n';
    }
    return out;
  }

  // gains set NAME VALUE
  if (words.size() < 4) {
    return usageError(words.size() == 2 ? "'gains set' needs NAME VALUE, got nothing"
                                        : "'gains set' needs NAME VALUE, got only NAME");
  }
  if (words.size() > 4) {
    return usageError("'gains set' takes NAME VALUE, got extra " + quoted(words[4]));
  }
  const std::string_view name = words[2];
  double value = 0.0;
  switch (parseNumber(words[3], value)) {
    case NumberParse::NotANumber:
      return usageError("'gains set' needs a number for VALUE, got " + quoted(words[3]));
    case NumberParse::NotFinite:
      return usageError("'gains set' needs a finite VALUE, got " + quoted(words[3]));
    case NumberParse::Ok:
      break;
  }
  gains_.clear();
  backend_.gains(gains_);
  const auto it =
      std::find_if(gains_.begin(), gains_.end(), [&](const GainInfo& g) { return g.name == name; });
  if (it == gains_.end()) {
    return usageError("unknown gain " + quoted(name) + "; 'gains get' lists them");
  }
  if (!(value >= it->min && value <= it->max)) {
    return usageError("gain " + quoted(name) + " = " + formatNumber(value) + " is out of range [" +
                      formatNumber(it->min) + ", " + formatNumber(it->max) + "] " + it->unit);
  }
  if (auto e = needsArm("gains set")) return *e;
  const std::string command = "gains set " + std::string(name);
  const std::string was = formatNumber(it->current);
  const std::string unit = it->unit;
  ActionResult r = backend_.setGain(name, value);
  if (r.ok && r.message.empty()) {
    r.message = std::string(name) + " = " + formatNumber(value) + " " + unit + " (was " + was + ")";
  }
  return action(command, r);
}

void Shell::appendTerminal(std::string_view reply, std::string& out) const {
  for (const char c : reply) {
    if (c == '\n' && config_.crlf) out.push_back('\r');
    out.push_back(c);
  }
}

std::size_t Shell::feedBytes(std::string_view bytes, std::string& out) {
  const std::string_view newline = config_.crlf ? "\r\n"sv : "\n"sv;
  std::size_t lines = 0;
  for (const char c : bytes) {
    const LineAssembler::Event ev = assembler_.feed(c, config_.echo ? &out : nullptr, newline);
    if (ev == LineAssembler::Event::None) continue;
    ++lines;
    if (ev == LineAssembler::Event::Line) {
      appendTerminal(handleLine(assembler_.line()), out);
    } else {
      appendTerminal(overlong(assembler_.overlongLength()), out);
    }
    out.append(kPrompt);
  }
  return lines;
}

}  // namespace mimetic::firmware::shell
