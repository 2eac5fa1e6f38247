#pragma once
// What the hardware-in-loop tests share: the skip-or-fail check for the vcan interfaces, the
// monotonic clock, child processes (can-utils, mimetic-plant) and scratch files. Header-only;
// tests only.
#include <fcntl.h>
#include <net/if.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

extern char** environ;

namespace mimetic::test::hil {

inline constexpr const char* kRunner =
    "tests/hil/run-in-uml.sh BUILD_DIR (or `ctest -L hil`, which runs it)";

/// Skips (or fails, inside the UML guest) unless the interfaces exist on a kernel with CAN.
#define REQUIRE_VCAN(...)                                                                         \
  do {                                                                                            \
    const std::string missing = ::mimetic::test::hil::missingInterfaces({__VA_ARGS__});           \
    if (!missing.empty()) {                                                                       \
      if (std::getenv("MIMETIC_HIL_REQUIRED") != nullptr) {                                       \
        FAIL() << missing << " inside the HIL guest: the guest setup broke";                      \
      }                                                                                           \
      GTEST_SKIP() << missing << ": run the HIL tests through " << ::mimetic::test::hil::kRunner; \
    }                                                                                             \
  } while (false)

inline std::string missingInterfaces(std::initializer_list<const char*> names) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd < 0) return "this kernel has no CAN support (socket(PF_CAN) failed)";
  ::close(fd);
  std::string missing;
  for (const char* n : names) {
    if (::if_nametoindex(n) == 0) missing += std::string(missing.empty() ? "" : ", ") + n;
  }
  return missing.empty() ? missing : "no CAN interface " + missing;
}

inline std::uint64_t monotonicNs() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

class Process {
 public:
  explicit Process(const std::vector<std::string>& argv, const std::string& logPath = "") {
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (!logPath.empty()) {
      posix_spawn_file_actions_addopen(&actions, 1, logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
    }
    const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
      pid_ = -1;
      ADD_FAILURE() << "cannot start " << argv[0] << ": " << std::strerror(rc);
    }
  }
  ~Process() { stop(); }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  /// Waits for the exit; returns the exit status (-1 if killed or not started).
  int wait() {
    if (pid_ < 0) return -1;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  void stop() {
    if (pid_ < 0) return;
    ::kill(pid_, SIGTERM);
    wait();
  }

 private:
  pid_t pid_ = -1;
};

inline int runTool(const std::vector<std::string>& argv) {
  Process p(argv);
  return p.wait();
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string tempPath(const std::string& stem) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/mimetic-hil-" + stem + "-" +
         std::to_string(::getpid()) + ".log";
}

}  // namespace mimetic::test::hil
