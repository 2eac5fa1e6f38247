#pragma once
// The serial diagnostics shell of mimeticd (issue 9): parses one command line and answers it from
// a ShellBackend. Runs in a non-real-time thread; never touches the 2 ms loop directly.
//
// Commands: help, status, state, joints, markers, ft, bus, faults, loop, primitives, recognize,
// record start|stop, gains get [NAME], gains set NAME VALUE,
// mode imitation|interaction|teaching|idle, estop, reset, arm, disarm.
// Commands that move the robot or change gains (mode, gains set, reset, record start) need `arm`
// first; arming lasts ShellConfig::armDuration on the injected clock, or until `disarm` or
// `estop`. `estop` never needs arming. Every bad command gets exactly one line
// "error: <what is wrong> (try 'help')"; a command the backend refuses gets one line
// "error: '<command>' refused: <reason>". Not thread-safe: one thread drives a Shell.

#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mimetic/firmware/shell/backend.hpp"
#include "mimetic/firmware/shell/line_assembler.hpp"

namespace mimetic::firmware::shell {

/// The prompt written after every reply.
inline constexpr std::string_view kPrompt = "mimetic> ";

/// Monotonic time source (injected so tests can expire arming without sleeping).
using Clock = std::function<std::chrono::steady_clock::time_point()>;

struct ShellConfig {
  /// How long `arm` allows robot-moving commands (> 0).
  std::chrono::steady_clock::duration armDuration = std::chrono::seconds(30);
  /// Longest accepted command line in bytes (> 0); longer lines are rejected, not truncated.
  std::size_t maxLineLength = 256;
  /// Echo typed characters back (terminals such as picocom do not echo locally).
  bool echo = true;
  /// Terminal line ending for byte output: "\r\n" if true (raw terminals), "\n" if false.
  bool crlf = true;
};

class Shell {
 public:
  /// Throws std::invalid_argument if `config` is out of range (armDuration or maxLineLength
  /// not positive). `backend` must outlive the shell.
  Shell(
      ShellBackend& backend, ShellConfig config,
      Clock clock = [] { return std::chrono::steady_clock::now(); });

  /// Runs one command line (without its line ending) and returns the reply: zero or more lines,
  /// each ending in '\n' ("" for an empty or blank line). Leading/trailing blanks are ignored;
  /// words are separated by spaces or tabs. Never throws except std::bad_alloc (backend
  /// exceptions become an error line).
  std::string handleLine(std::string_view line);

  /// Feeds raw terminal bytes. Appends to `out` the echo (if enabled), each reply with the
  /// configured line ending, and a prompt after each completed line. Returns how many lines
  /// were completed (including empty and overlong ones).
  std::size_t feedBytes(std::string_view bytes, std::string& out);

  /// True while an `arm` is in force (now < armed-until).
  bool armed() const;
  /// Time left on the current arming (zero when not armed).
  std::chrono::steady_clock::duration armRemaining() const;

  const ShellConfig& config() const noexcept { return config_; }

 private:
  std::string runCommand(const std::vector<std::string_view>& words);
  std::string topic(Topic t);
  std::string help() const;
  std::string gainsCommand(const std::vector<std::string_view>& words);
  std::string modeCommand(const std::vector<std::string_view>& words);
  std::string recordCommand(const std::vector<std::string_view>& words);
  std::string action(std::string_view command, const ActionResult& result) const;
  std::optional<std::string> needsArm(std::string_view command) const;
  std::string overlong(std::size_t length) const;
  void appendTerminal(std::string_view reply, std::string& out) const;

  ShellBackend& backend_;
  ShellConfig config_;
  Clock clock_;
  LineAssembler assembler_;
  std::optional<std::chrono::steady_clock::time_point> armedUntil_;
  std::vector<GainInfo> gains_;  // reused by `gains`
};

}  // namespace mimetic::firmware::shell
