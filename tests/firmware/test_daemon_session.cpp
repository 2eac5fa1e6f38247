// mimeticd --sim end to end (daemon.hpp): the firmware boots and configures the emulated drives,
// homes, is put into interaction by the operator, and meets a simulated partner for 30 s of real
// time, while an operator reads the serial shell through its pty. Outcomes, not timing, are
// asserted: the partner's interactions are answered, the robot's hands come to the partner's,
// forces stay below the limit, and nothing faults.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "mimetic/firmware/daemon/daemon.hpp"
#include "mimetic/firmware/daemon/daemon_config.hpp"
#include "paths.hpp"

namespace mimetic::firmware::daemon {
namespace {

namespace fs = std::filesystem;

// Sends `command` to the shell on `pty` and collects what comes back for a while.
std::string ask(int fd, const std::string& command) {
  const std::string line = command + "\n";
  if (write(fd, line.data(), line.size()) < 0) return {};
  std::string out;
  char buf[1024];
  for (int k = 0; k < 20; ++k) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n > 0) out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

TEST(DaemonSession, ASimulatedHighFiveSessionAnswersTouchesAndStaysSafe) {
  DaemonConfig config = loadDaemonConfig(test::source("config/mimeticd.yaml"));
  const fs::path dir = fs::temp_directory_path() / ("mimeticd-session-" + std::to_string(getpid()));
  fs::create_directories(dir);
  config.stateDir = (dir / "state").string();
  config.recorder.directory = (dir / "state" / "recordings").string();
  config.shell.device = "";
  config.shell.symlink = (dir / "shell").string();
  RunOptions run;
  run.sim = true;
  run.durationS = 30.0;
  run.seed = 3;
  run.outDir = (dir / "out").string();

  // The operator at the serial shell, while the session runs.
  std::atomic<bool> done{false};
  std::string status, state, bad;
  std::thread operatorThread([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(180);
    while (!fs::exists(dir / "shell") && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::this_thread::sleep_for(std::chrono::seconds(12));  // into the session
    const int fd = open((dir / "shell").c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) return;
    status = ask(fd, "status");
    state = ask(fd, "state");
    bad = ask(fd, "mode dance");
    close(fd);
    done = true;
  });
  SessionReport r;
  ASSERT_EQ(runDaemon(config, run, &r, nullptr), 0);
  operatorThread.join();

  std::printf(
      "interactions %d, answered %d, right %d, contacts %d of %d, peak force %.1f N, "
      "closest palms median %.3f m, decision latency median %.0f ms\n",
      r.interactions, r.decided, r.answeredRight, r.contacts, r.contactInteractions, r.peakForceMax,
      r.closestPalmMedian, r.decisionLatencyMedianMs);
  EXPECT_GE(r.interactions, 3);   // a rest of 2.5-4 s and about 5 s per interaction
  EXPECT_GE(r.answeredRight, 2);  // the interaction recognized and answered cooperatively
  // The answers' hands come to the partner's (contact itself is not yet made on every answer:
  // issue 8, about a third touch in the simulated world).
  EXPECT_LT(r.closestPalmMedian, 0.15);
  EXPECT_TRUE(r.forceWithinLimit) << r.peakForceMax;
  EXPECT_EQ(r.finalState, "Interaction");  // no alarm stopped the robot
  EXPECT_GT(r.ticks, 12000U);
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.txt"));
  EXPECT_TRUE(fs::exists(dir / "out" / "interactions.csv"));
  // The shell answered through its pty while the loop ran.
  EXPECT_TRUE(done.load());
  EXPECT_NE(status.find("state Interaction"), std::string::npos) << status;
  EXPECT_NE(state.find("Interaction"), std::string::npos) << state;
  EXPECT_NE(bad.find("error:"), std::string::npos) << bad;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mimetic::firmware::daemon
