// `mimetic-plant`: emulates every CAN device of a bus file (CiA 402 drives, ATI NETCANOEM wrist
// sensors) on the SocketCAN interfaces it names, and takes fault injections from the command
// line (--inject) and a Unix datagram control socket (--control). See plant_command.hpp for
// the commands.
//
//   mimetic-plant --config config/can/default.yaml [--robot config/robots/default.yaml]
//                 [--control PATH] [--inject "CMD"]... [--duration S] [--initial JOINT=RAD]...
//
// With --robot the bus plan is validated against the robot, and each joint starts at the
// robot's home posture (knees bent: not all zero, so a master that does not re-seed its target
// from the measured position makes the joints jump) within its URDF velocity limit; --initial
// overrides single joints. The loop drains every channel without blocking, then waits in poll()
// for the next frame or command (at most 1 ms).
#include <poll.h>
#include <sys/prctl.h>
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/hal/can/socketcan_channel.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "mimetic/plant/control_socket.hpp"
#include "mimetic/plant/plant.hpp"
#include "mimetic/plant/plant_command.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void onSignal(int /*signal*/) {
  g_stop.store(true);
}

std::uint64_t monotonicNs() noexcept {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000u +
         static_cast<std::uint64_t>(t.tv_nsec);
}

void installSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM}) {
    if (::sigaction(s, &action, nullptr) != 0) {
      throw std::system_error(errno, std::generic_category(), "sigaction");
    }
  }
}

// "JOINT=RAD" -> (joint, angle).
std::pair<std::string, double> parseInitial(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw std::invalid_argument("--initial '" + text + "': expected JOINT=RAD");
  }
  double value = 0.0;
  const char* first = text.data() + eq + 1;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec != std::errc{} || end != last || !std::isfinite(value)) {
    throw std::invalid_argument("--initial '" + text + "': '" + text.substr(eq + 1) +
                                "' is not a finite angle in radians");
  }
  return {text.substr(0, eq), value};
}

int run(const std::string& configPath, const std::string& robotPath, const std::string& controlPath,
        const std::vector<std::string>& injections, double durationS,
        const std::vector<std::string>& initial) {
  using namespace mimetic;
  std::optional<RobotModel> robot;
  if (!robotPath.empty()) robot = loadRobot(robotPath);
  const hal::bus::CanConfig config = hal::bus::loadCanConfig(configPath, robot ? &*robot : nullptr);

  plant::PlantOptions options;
  options.robot = robot ? &*robot : nullptr;  // the wrist sensors feel the hands' weight, contacts
  if (robot) {
    for (const auto& d : config.drives) {
      const int q = robot->coordinateIndex(d.joint);
      if (q < 0) continue;
      const auto& c = robot->coordinates[static_cast<std::size_t>(q)];
      if (q < robot->home.size()) options.initialJointRad[d.joint] = robot->home[q];
      if (c.velocity > 0.0) options.maxVelocityRadPerS[d.joint] = c.velocity;
    }
  }
  for (const std::string& text : initial) {
    const auto [joint, angle] = parseInitial(text);
    if (robot) {
      const int q = robot->coordinateIndex(joint);
      if (q >= 0) {
        const auto& c = robot->coordinates[static_cast<std::size_t>(q)];
        if (angle < c.lower || angle > c.upper) {
          throw std::invalid_argument("--initial " + text + ": outside the joint's limits [" +
                                      std::to_string(c.lower) + ", " + std::to_string(c.upper) +
                                      "] rad");
        }
      }
    }
    options.initialJointRad[joint] = angle;
  }

  std::vector<pollfd> waitSet;  // every channel, then the control socket
  plant::Plant plant(
      config,
      [&waitSet](const hal::bus::BusSpec& spec) -> std::unique_ptr<hal::can::CanChannel> {
        hal::can::SocketCanConfig c;
        c.interface = spec.interface;
        c.fd = spec.fd;
        c.errorFrames = true;
        c.receiveOwnMessages = false;
        c.localLoopback = true;  // the master on this host must see the devices' frames
        c.kernelTimestamps = false;
        auto channel = std::make_unique<hal::can::SocketCanChannel>(c);
        waitSet.push_back({channel->pollHandle(), POLLIN, 0});
        return channel;
      },
      options);

  bool quit = false;
  for (const std::string& command : injections) {
    const std::string reply = plant::handlePlantCommand(plant, command, quit);
    if (reply.rfind("error: ", 0) == 0)
      throw std::invalid_argument("--inject '" + command + "': " + reply.substr(7));
  }
  std::unique_ptr<plant::ControlSocket> control;
  if (!controlPath.empty()) control = std::make_unique<plant::ControlSocket>(controlPath);
  if (control) waitSet.push_back({control->nativeHandle(), POLLIN, 0});
  installSignalHandlers();
  std::printf("mimetic-plant: %zu buses, %zu drives, %zu F/T sensors%s%s\n", plant.busCount(),
              plant.driveCount(), plant.sensorCount(), control ? "; control socket " : "",
              control ? control->path().c_str() : "");
  std::fflush(stdout);

  const std::uint64_t start = monotonicNs();
  const auto durationNs = static_cast<std::uint64_t>(durationS * 1e9);
  std::string command;
  bool firstPass = true;
  while (!quit && !g_stop.load()) {
    const std::uint64_t now = monotonicNs();
    // The buses poll() found readable (all of them on the first pass), then the timers.
    for (std::size_t b = 0; b < plant.busCount(); ++b) {
      if (firstPass || (waitSet[b].revents & POLLIN) != 0) plant.receiveBus(b, now);
    }
    plant.runTimers(now);
    const bool commandPending = control && (firstPass || (waitSet.back().revents & POLLIN) != 0);
    while (commandPending && control->receive(command)) {
      control->reply(plant::handlePlantCommand(plant, command, quit));
    }
    firstPass = false;
    if (durationNs != 0 && now - start >= durationNs) break;
    // Wake on the next frame or command, or after 1 ms for the time-based events (heartbeats
    // every 0x1017 ms, the consumer timeout). Waking on traffic answers a SYNC at once, also
    // inside user-mode Linux, whose timed sleeps wake late by up to 5 ms.
    ::poll(waitSet.data(), waitSet.size(), 1);
  }
  std::printf("mimetic-plant: stopped\n%s\n", plant.status().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"mimetic-plant: emulator of the robot's CAN devices (CiA 402 drives, ATI F/T)"};
    std::string config;
    std::string robot;
    std::string control;
    std::vector<std::string> injections;
    std::vector<std::string> initial;
    double duration = 0.0;
    app.add_option("--config", config, "bus file (config/can/)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--robot", robot, "robot file: validates the plan, home posture as the start")
        ->check(CLI::ExistingFile);
    app.add_option("--control", control, "Unix datagram control socket path");
    app.add_option("--inject", injections, "a command applied at start (repeatable)");
    app.add_option("--duration", duration, "stop after S seconds (0: until SIGINT/SIGTERM/quit)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--initial", initial, "JOINT=RAD: initial joint angle (repeatable)");
    bool exitWithParent = false;
    app.add_flag("--exit-with-parent", exitWithParent,
                 "stop when the process that started the plant ends (test harnesses: an "
                 "orphaned plant would keep answering on the buses)");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    if (exitWithParent) {
      // SIGTERM when the parent dies, handled like any SIGTERM; a parent that died before
      // prctl took effect is caught by the getppid() check.
      const pid_t parent = ::getppid();
      if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) return 1;
    }
    return run(config, robot, control, injections, duration, initial);
  } catch (const std::exception& e) {
    std::cerr << "mimetic-plant: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "mimetic-plant: error: unknown exception\n";
    return 1;
  }
}
