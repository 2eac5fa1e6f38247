// mimeticd: the firmware that runs on the robot's Linux controller (issue 9).
//   mimeticd --config /etc/mimetic/mimeticd.yaml         the robot (SocketCAN, live mocap)
//   mimeticd --sim [--duration S] [--seed N] [--out DIR]  the simulated robot and partner
//   mimeticd --sim --plant SOCKET --duration S ...        the same against a mimetic-plant
//            process over SocketCAN (hardware-in-loop), in virtual time, lock-step with it
//   mimeticd --check-config [--config FILE]               validate and print the configuration
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "mimetic/firmware/build_info.hpp"
#include "mimetic/firmware/daemon/daemon.hpp"
#include "mimetic/firmware/daemon/daemon_config.hpp"
#include "mimetic/firmware/daemon/virtual_session.hpp"

namespace {

std::atomic<bool> stopRequested{false};

void onSignal(int) {
  stopRequested = true;
}

std::string defaultConfig() {
  if (std::filesystem::exists("/etc/mimetic/mimeticd.yaml")) return "/etc/mimetic/mimeticd.yaml";
  return MIMETIC_SOURCE_DIR "/config/mimeticd.yaml";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mimetic::firmware;
  // One catch for the whole of main (the option setup and the default-config lookup can throw
  // too): every failure is reported as a message and exit code 2, never std::terminate.
  try {
    CLI::App app{"mimeticd: mimetic communication firmware (2 ms loop, supervisor, shell)"};
    bool showVersion = false, checkOnly = false;
    std::string configPath = defaultConfig();
    daemon::RunOptions run;
    app.add_flag("--version", showVersion, "print the firmware version and exit");
    app.add_option("--config", configPath, "daemon configuration (schema mimetic-daemon/1)");
    app.add_flag("--check-config", checkOnly, "validate the configuration, print it and exit");
    app.add_flag("--sim", run.sim, "drive the built-in simulated robot with a simulated partner");
    app.add_option("--duration", run.durationS, "session length [s]; 0 runs until SIGINT/SIGTERM")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--seed", run.seed, "the simulated partner's seed");
    app.add_option("--out", run.outDir, "write summary.txt, interactions.csv and plots here");
    app.add_flag("-v,--verbose", run.verbose, "log the drives' boot");
    std::string plantControl;
    app.add_option("--plant", plantControl,
                   "with --sim: the robot is a mimetic-plant on the configuration's CAN "
                   "interfaces, this its control socket; runs lock-step in virtual time");
    CLI11_PARSE(app, argc, argv);
    if (showVersion) {
      std::printf("mimeticd %s\n", version());
      return 0;
    }
    if (!plantControl.empty()) {
      if (!run.sim || !(run.durationS > 0.0)) {
        std::fprintf(stderr, "mimeticd: --plant needs --sim and a --duration > 0 s\n");
        return 2;
      }
      daemon::VirtualSessionOptions v;
      v.minutes = run.durationS / 60.0;
      v.seed = run.seed;
      v.outDir = run.outDir;
      v.verbose = run.verbose;
      v.plantControl = plantControl;
      const daemon::SessionReport r =
          daemon::runVirtualSession(daemon::loadDaemonConfig(configPath), v);
      return r.finalState == "Fault" ? 1 : 0;
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const daemon::DaemonConfig config = daemon::loadDaemonConfig(configPath);
    if (checkOnly) {
      std::printf("%s", daemon::describe(config).c_str());
      return 0;
    }
    return daemon::runDaemon(config, run, nullptr, &stopRequested);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mimeticd: %s\n", e.what());
    return 2;
  }
}
