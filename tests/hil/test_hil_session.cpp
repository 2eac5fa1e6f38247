// Hardware-in-loop session (issue 9): `mimeticd --sim --plant SOCKET` -- the firmware's loop,
// supervisor, symbolic layer, damping design and the simulated partner, exactly as in
// `mimeticd --sim` -- against `mimetic-plant` as a separate process on real kernel vcan
// interfaces (the five CAN FD buses of config/can/fd.yaml: canfd0..canfd4, created by
// tests/hil/uml-init.sh), 30 s of simulated session, then the session's outcome is checked:
// the partner's high fives answered with the cooperative primitive, contact felt by the wrist
// sensors through CAN, the force under the limit, no fault. The loop runs in virtual time,
// lock-step with the plant (each tick waits for every drive's and sensor's answer), because
// inside user-mode Linux a cycle takes milliseconds; the printed figures are the measurement.
// Label `hil`; outside the user-mode Linux guest this skips (REQUIRE_VCAN).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>

#include "hil_support.hpp"
#include "mimetic/plant/control_socket.hpp"

#ifndef MIMETIC_PLANT
#error "MIMETIC_PLANT (the mimetic-plant binary) must be defined"
#endif
#ifndef MIMETIC_DAEMON
#error "MIMETIC_DAEMON (the mimeticd binary) must be defined"
#endif
#ifndef MIMETIC_SOURCE_DIR
#error "MIMETIC_SOURCE_DIR must be defined"
#endif

namespace mimetic::test::hil {
namespace {

namespace fs = std::filesystem;

std::string source(const std::string& relative) {
  return std::string(MIMETIC_SOURCE_DIR) + "/" + relative;
}

// config/mimeticd.yaml with the FD bus plan, absolute paths and a fresh state folder (the
// models are trained there on the first start, as on a freshly installed robot).
std::string writeConfig(const fs::path& dir) {
  std::string text = readFile(source("config/mimeticd.yaml"));
  const auto replaceLine = [&](const std::string& key, const std::string& value) {
    text =
        std::regex_replace(text, std::regex("(^|\n)" + key + ":[^\n]*"), "$1" + key + ": " + value);
  };
  replaceLine("robot", source("config/robots/default.yaml"));
  replaceLine("can", source("config/can/fd.yaml"));
  replaceLine("markers", source("config/markers/upper_body_20.yaml"));
  replaceLine("state_dir", (dir / "state").string());
  text = std::regex_replace(text, std::regex("\n  symlink:[^\n]*"), "\n  symlink: \"\"");
  const fs::path path = dir / "mimeticd.yaml";
  std::ofstream(path) << text;
  return path.string();
}

int number(const std::string& log, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(pattern))) return -1;
  return std::stoi(m[1].str());
}

TEST(HilSession, MimeticdAgainstThePlantProcessAnswersHighFivesWithContact) {
  REQUIRE_VCAN("canfd0", "canfd1", "canfd2", "canfd3", "canfd4");
  const fs::path dir = fs::path(tempPath("session")).replace_extension("");
  fs::create_directories(dir);
  const std::string config = writeConfig(dir);
  const std::string socket = "@mimetic-hil-session-" + std::to_string(::getpid());
  const std::string plantLog = (dir / "plant.log").string();
  Process plant({MIMETIC_PLANT, "--config", source("config/can/fd.yaml"), "--robot",
                 source("config/robots/default.yaml"), "--control", socket, "--exit-with-parent"},
                plantLog);
  bool answering = false;
  for (int k = 0; k < 1000 && !answering; ++k) {
    try {
      answering =
          plant::controlRequest(socket, "status", std::chrono::milliseconds(500)).rfind("ok", 0) ==
          0;
    } catch (const std::exception&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ASSERT_TRUE(answering) << "mimetic-plant did not answer; its log:\n" << readFile(plantLog);

  const std::string daemonLog = (dir / "mimeticd.log").string();
  const std::uint64_t t0 = monotonicNs();
  Process daemon({MIMETIC_DAEMON, "--config", config, "--sim", "--plant", socket, "--duration",
                  "30", "--seed", "5", "--out", (dir / "out").string()},
                 daemonLog);
  const int status = daemon.wait();
  const double wall = static_cast<double>(monotonicNs() - t0) * 1e-9;
  const std::string log = readFile(daemonLog);
  std::printf("%s", log.c_str());
  ASSERT_EQ(status, 0) << "mimeticd failed; the plant's log:\n" << readFile(plantLog);

  const int started = number(log, "interactions started by the partner: (\\d+)");
  const int answered =
      number(log, "with the cooperative answer \\(interaction recognized\\): (\\d+)");
  const int contacts = number(log, "contacts established: (\\d+) of");
  const int incomplete = number(log, "plant process: (\\d+) cycles without all feedback");
  const int failed = number(log, "contact commands \\((\\d+) failed");
  std::printf(
      "HIL measurement: mimeticd --sim --plant, 30 s simulated in %.1f s of wall time over 5 CAN "
      "FD buses: %d interactions, %d answered cooperatively, %d with contact felt\n",
      wall, started, answered, contacts);
  EXPECT_NE(log.find("drives configured over SocketCAN: 30 drives on 5 buses, 2 wrist sensors"),
            std::string::npos);
  EXPECT_NE(log.find("final state Interaction"), std::string::npos);
  EXPECT_GE(started, 2);
  EXPECT_GE(answered, 2);
  EXPECT_GE(contacts, 1);
  EXPECT_NE(log.find("limit 50 N: within"), std::string::npos);
  EXPECT_EQ(incomplete, 0);
  EXPECT_EQ(failed, 0);
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.txt"));
  EXPECT_TRUE(fs::exists(dir / "state" / "models"));
}

}  // namespace
}  // namespace mimetic::test::hil
