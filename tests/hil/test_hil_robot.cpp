// Hardware-in-loop: the firmware's CAN master (RobotIo) against the `mimetic-plant` emulator as
// a separate process, both on the default robot's twelve buses as real kernel vcan interfaces
// (can0..can11, created by tests/hil/uml-init.sh), with can-utils as the independent peer:
// candump records the traffic, cansend injects frames. Label `hil`; outside the user-mode
// Linux guest these skip (REQUIRE_VCAN).
//
// Timing inside user-mode Linux is coarse (wake-ups late by up to 5 ms), so the cycle here is
// lock-step: send, then wait until every drive's and sensor's feedback arrived. These tests
// check protocol behaviour, never jitter; the measured rates are printed as "HIL measurement".
#include <gtest/gtest.h>
#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hil_support.hpp"
#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/hal/canopen/csp_bus.hpp"
#include "mimetic/hal/robot_io.hpp"
#include "mimetic/plant/control_socket.hpp"

#ifndef MIMETIC_PLANT
#error "MIMETIC_PLANT (the mimetic-plant binary) must be defined"
#endif
#ifndef MIMETIC_SOURCE_DIR
#error "MIMETIC_SOURCE_DIR must be defined"
#endif

namespace mimetic::hal {
namespace {

using test::hil::monotonicNs;
using test::hil::Process;
using test::hil::readFile;
using test::hil::tempPath;

#define REQUIRE_ROBOT_BUSES()                                                                  \
  REQUIRE_VCAN("can0", "can1", "can2", "can3", "can4", "can5", "can6", "can7", "can8", "can9", \
               "can10", "can11")

std::string defaultCanConfig() {
  return std::string(MIMETIC_SOURCE_DIR) + "/config/can/default.yaml";
}

// `mimetic-plant` on the default configuration, its control socket in the abstract namespace
// (no socket file: the guest's root is the host's filesystem).
class PlantProcess {
 public:
  explicit PlantProcess(const std::vector<std::string>& extra = {})
      : socket_("@mimetic-hil-plant-" + std::to_string(::getpid())), log_(tempPath("plant")) {
    std::vector<std::string> argv{MIMETIC_PLANT, "--config", defaultCanConfig(),
                                  "--control",   socket_,    "--exit-with-parent"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    process_ = std::make_unique<Process>(argv, log_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      try {
        if (plant::controlRequest(socket_, "status", std::chrono::milliseconds(500))
                .rfind("ok", 0) == 0) {
          return;
        }
      } catch (const std::exception&) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << "mimetic-plant did not answer on its control socket; its log:\n"
                  << readFile(log_);
  }
  ~PlantProcess() {
    try {
      plant::controlRequest(socket_, "quit", std::chrono::milliseconds(500));
    } catch (const std::exception&) {
    }
    process_->stop();
  }
  PlantProcess(const PlantProcess&) = delete;
  PlantProcess& operator=(const PlantProcess&) = delete;

  std::string command(const std::string& line) {
    return plant::controlRequest(socket_, line, std::chrono::milliseconds(2000));
  }
  std::string log() const { return readFile(log_); }

 private:
  std::string socket_;
  std::string log_;
  std::unique_ptr<Process> process_;
};

RobotIoOptions hilOptions() {
  RobotIoOptions o;
  o.boot = plantProcessBootTiming();
  o.ftTimeoutNs = 500'000'000;  // lock-step: a reply is late, never lost
  return o;
}

// Where the lock-step time goes (printed as a measurement).
struct Profile {
  std::uint64_t sendNs = 0, receiveNs = 0, pollNs = 0, receives = 0;
};
Profile g_profile;

// Lock-step cycle: send, then receive until every drive and sensor answered (or give up),
// waiting in poll() on the buses' sockets between receives.
bool lockstep(RobotIo& io, const std::vector<double>& q, std::uint64_t timeoutNs = 500'000'000) {
  std::vector<pollfd> waitSet;
  for (const int fd : io.pollHandles()) waitSet.push_back({fd, POLLIN, 0});
  const std::uint64_t t0 = monotonicNs();
  io.send(q, t0);
  g_profile.sendNs += monotonicNs() - t0;
  const std::uint64_t deadline = monotonicNs() + timeoutNs;
  for (;;) {
    const std::uint64_t t2 = monotonicNs();
    const int ready = ::poll(waitSet.data(), waitSet.size(), 1);
    g_profile.pollNs += monotonicNs() - t2;
    // Only the readable buses: an empty receive is a system call, and system calls are what
    // user-mode Linux makes slow (about 0.15 ms each here).
    const std::uint64_t t1 = monotonicNs();
    for (std::size_t b = 0; ready > 0 && b < waitSet.size(); ++b) {
      if ((waitSet[b].revents & POLLIN) != 0) io.receiveBus(b, t1);
    }
    io.checkDeadlines(t1);
    g_profile.receiveNs += monotonicNs() - t1;
    ++g_profile.receives;
    if (io.feedbackComplete()) return true;
    if (monotonicNs() > deadline) return false;
  }
}

std::vector<double> measured(const RobotIo& io) {
  std::vector<double> q;
  for (std::size_t d = 0; d < io.driveCount(); ++d) q.push_back(io.feedback(d).position);
  return q;
}

// Boots, enables and returns the cycles enabling took (-1: never).
int bootAndEnable(RobotIo& io) {
  io.configure(canopen::systemBootClock());
  io.clearFaults();  // a drive may come up in Fault; the boot is the time to reset it
  io.enable(monotonicNs());
  for (int k = 0; k < 500; ++k) {
    lockstep(io, measured(io));
    if (io.allEnabled()) return k + 1;
  }
  return -1;
}

// One candump line "(1702.123456) can2 201#0F00E2400100" -> {id, data hex}.
struct DumpLine {
  std::uint32_t id = 0;
  std::string data;
};
std::vector<DumpLine> parseCandump(const std::string& text) {
  std::vector<DumpLine> out;
  std::istringstream in(text);
  std::string stamp, iface, frame;
  while (in >> stamp >> iface >> frame) {
    const auto hash = frame.find('#');
    if (hash == std::string::npos) continue;
    out.push_back({static_cast<std::uint32_t>(std::stoul(frame.substr(0, hash), nullptr, 16)),
                   frame.substr(hash + 1)});
  }
  return out;
}

TEST(HilRobot, AllDrivesEnableAnd5000CyclesRunWithFreshFeedback) {
  REQUIRE_ROBOT_BUSES();
  // candump (can-utils) on r_shoulder's bus can2 (nodes 1..3), before anything is sent.
  const std::string dumpPath = tempPath("candump-can2");
  Process candump({"candump", "-L", "-r", "4194304", "can2"}, dumpPath);
  PlantProcess plantProcess({"--initial", "r_shoulder_p=0.4", "--initial", "l_elbow_p=-0.9"});
  const bus::CanConfig config = bus::loadCanConfig(defaultCanConfig());
  RobotIo io(config, socketCanChannels(), hilOptions());
  const std::uint64_t bootStart = monotonicNs();
  const int enableCycles = bootAndEnable(io);
  const double bootMs = static_cast<double>(monotonicNs() - bootStart) / 1e6;
  ASSERT_GT(enableCycles, 0) << io.describeFaults() << plantProcess.log();
  EXPECT_TRUE(io.healthy()) << io.describeFaults();
  // Re-seeded: the joints are where the plant started them, not pulled to zero.
  EXPECT_NEAR(io.feedback(static_cast<std::size_t>(io.driveIndex("r_shoulder_p"))).position, 0.4,
              1e-3);
  EXPECT_NEAR(io.feedback(static_cast<std::size_t>(io.driveIndex("l_elbow_p"))).position, -0.9,
              1e-3);

  const std::vector<double> q0 = measured(io);
  g_profile = {};
  // MIMETIC_HIL_CYCLES shortens the run by hand (e.g. to profile); the test's bar is 5000.
  const char* cyclesEnv = std::getenv("MIMETIC_HIL_CYCLES");
  const int kCycles = cyclesEnv != nullptr ? std::atoi(cyclesEnv) : 5000;
  int incomplete = 0;
  const std::uint64_t start = monotonicNs();
  for (int k = 0; k < kCycles; ++k) {
    std::vector<double> q = q0;
    for (double& v : q) v += 0.05 * std::sin(2.0 * 0.002 * k);
    if (!lockstep(io, q)) ++incomplete;
  }
  const double seconds = static_cast<double>(monotonicNs() - start) / 1e9;
  std::printf(
      "HIL measurement: per lock-step cycle: send %.2f ms, receive %.2f ms in %.1f "
      "calls, waiting in poll %.2f ms\n",
      static_cast<double>(g_profile.sendNs) / 1e6 / kCycles,
      static_cast<double>(g_profile.receiveNs) / 1e6 / kCycles,
      static_cast<double>(g_profile.receives) / kCycles,
      static_cast<double>(g_profile.pollNs) / 1e6 / kCycles);
  EXPECT_EQ(incomplete, 0);
  EXPECT_TRUE(io.healthy()) << io.describeFaults();
  for (std::size_t d = 0; d < io.driveCount(); ++d) {
    EXPECT_EQ(io.feedback(d).staleTotal, 0U) << config.drives[d].joint;
  }
  // The joints followed the commanded motion (the drives' position loop lags a few mrad).
  const std::size_t elbow = static_cast<std::size_t>(io.driveIndex("r_elbow_p"));
  EXPECT_NEAR(io.feedback(elbow).position, q0[elbow] + 0.05 * std::sin(2.0 * 0.002 * (kCycles - 1)),
              0.01);
  std::printf(
      "HIL measurement: boot + enable of %zu drives and %zu sensors %.0f ms (%d enable "
      "cycles); %d lock-step cycles in %.1f s (%.0f cycles/s, %zu frames per cycle)\n",
      io.driveCount(), io.sensorCount(), bootMs, enableCycles, kCycles, seconds, kCycles / seconds,
      config.drives.size() * 3 + config.buses.size() + config.sensors.size() * 3);

  // candump's record of can2: in every cycle the three RPDO1s (0x201..0x203) precede the SYNC,
  // and every SYNC is answered by each drive's TPDO1 and TPDO2.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  candump.stop();
  const std::vector<DumpLine> dump = parseCandump(readFile(dumpPath));
  std::map<std::uint32_t, int> count;
  int syncs = 0, orderViolations = 0;
  std::vector<std::uint32_t> rpdosSinceSync;
  for (const DumpLine& l : dump) {
    ++count[l.id];
    if (l.id >= 0x201 && l.id <= 0x203) rpdosSinceSync.push_back(l.id);
    if (l.id == 0x080) {
      ++syncs;
      const std::vector<std::uint32_t> expected{0x201, 0x202, 0x203};
      if (rpdosSinceSync != expected) ++orderViolations;
      rpdosSinceSync.clear();
    }
  }
  EXPECT_GE(syncs, kCycles);
  EXPECT_EQ(orderViolations, 0);
  for (std::uint32_t node = 1; node <= 3; ++node) {
    EXPECT_EQ(count[0x200 + node], syncs) << "RPDO1 of node " << node;
    EXPECT_EQ(count[0x180 + node], syncs) << "TPDO1 of node " << node;
    EXPECT_EQ(count[0x280 + node], syncs) << "TPDO2 of node " << node;
  }
  EXPECT_GT(count[0x77F], 0) << "the master's heartbeat (node 127)";
  EXPECT_EQ(count[0x000], 6) << "NMT: reset communication and start, per node";
  std::printf("HIL measurement: candump on can2 recorded %zu frames, %d SYNCs\n", dump.size(),
              syncs);
}

TEST(HilRobot, CansendEmcyAndGarbageGiveTheRightFaultsAndNoCrash) {
  REQUIRE_ROBOT_BUSES();
  PlantProcess plantProcess;
  const bus::CanConfig config = bus::loadCanConfig(defaultCanConfig());
  RobotIo io(config, socketCanChannels(), hilOptions());
  ASSERT_GT(bootAndEnable(io), 0) << io.describeFaults();
  // EMCY of r_elbow_p (can3, node 1): code 0x2310 (continuous over-current), register 0x03.
  // A TPDO1 of r_wrist_r (can4, node 1) one byte long. An unknown id on can5.
  Process emcy({"cansend", "can3", "081#1023030000000000"});
  Process garbage({"cansend", "can4", "181#01"});
  Process unknown({"cansend", "can5", "6A5#DEADBEEF"});
  const std::vector<double> q = measured(io);
  for (int k = 0; k < 200; ++k) lockstep(io, q);  // the cycle goes on meanwhile
  EXPECT_EQ(emcy.wait(), 0);
  EXPECT_EQ(garbage.wait(), 0);
  EXPECT_EQ(unknown.wait(), 0);
  for (int k = 0; k < 20; ++k) lockstep(io, q);

  const std::size_t elbow = static_cast<std::size_t>(io.driveIndex("r_elbow_p"));
  const std::size_t wrist = static_cast<std::size_t>(io.driveIndex("r_wrist_r"));
  EXPECT_EQ(io.faults(elbow).bits, canopen::drive_fault::kEmergency);
  EXPECT_EQ(io.faults(elbow).emcyCode, 0x2310);
  EXPECT_EQ(io.faults(wrist).bits, canopen::drive_fault::kBadFrame);
  int faulted = 0;
  for (std::size_t d = 0; d < io.driveCount(); ++d) faulted += io.faults(d).bits != 0;
  EXPECT_EQ(faulted, 2) << io.describeFaults();
  std::size_t can5 = 0;
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    if (config.buses[b].interface == "can5") can5 = b;
  }
  EXPECT_EQ(io.busCounters(can5).unexpectedFrames + io.unroutedFrames(can5), 1U);
  const std::string text = io.describeFaults();
  EXPECT_NE(text.find("drive r_elbow_p (bus r_elbow, node 1): EMCY 0x2310"), std::string::npos)
      << text;
  EXPECT_NE(text.find("drive r_wrist_r (bus r_wrist, node 1): malformed PDO"), std::string::npos)
      << text;
  // The others kept running: fresh feedback on every other drive.
  for (std::size_t d = 0; d < io.driveCount(); ++d) {
    if (d != elbow && d != wrist) {
      EXPECT_TRUE(io.feedback(d).fresh) << config.drives[d].joint;
    }
  }
}

TEST(HilRobot, HeartbeatLossIsDetectedWithinTheConsumerTime) {
  REQUIRE_ROBOT_BUSES();
  PlantProcess plantProcess;
  const bus::CanConfig config = bus::loadCanConfig(defaultCanConfig());
  RobotIo io(config, socketCanChannels(), hilOptions());
  ASSERT_GT(bootAndEnable(io), 0) << io.describeFaults();
  const std::vector<double> q = measured(io);
  for (int k = 0; k < 50; ++k) lockstep(io, q);
  EXPECT_EQ(plantProcess.command("heartbeat stop l_hip_p"), "ok");
  const std::size_t d = static_cast<std::size_t>(io.driveIndex("l_hip_p"));
  std::uint64_t worstCycleNs = 0;
  const std::uint64_t deadline = monotonicNs() + 5'000'000'000;
  while (io.faults(d).bits == 0 && monotonicNs() < deadline) {
    const std::uint64_t t0 = monotonicNs();
    lockstep(io, q);
    worstCycleNs = std::max(worstCycleNs, monotonicNs() - t0);
  }
  ASSERT_EQ(io.faults(d).bits, canopen::drive_fault::kHeartbeatLost) << io.describeFaults();
  // Latched at the first cycle after the consumer time passed since the last heartbeat.
  const std::uint64_t timeoutNs = config.consumerTimeoutMs * 1'000'000ULL;
  const std::uint64_t sinceLast = io.faults(d).firstFaultNs - io.faults(d).lastHeartbeatNs;
  EXPECT_GT(sinceLast, timeoutNs);
  EXPECT_LE(sinceLast, timeoutNs + worstCycleNs + 1'000'000);
  std::printf(
      "HIL measurement: heartbeat loss latched %.1f ms after the last heartbeat "
      "(consumer time %u ms, longest lock-step cycle %.1f ms)\n",
      static_cast<double>(sinceLast) / 1e6, config.consumerTimeoutMs,
      static_cast<double>(worstCycleNs) / 1e6);
}

TEST(HilRobot, ASdoAbortAtConfigureIsAClearError) {
  REQUIRE_ROBOT_BUSES();
  PlantProcess plantProcess({"--inject", "sdo-abort l_shoulder_y 6060:00 06090030"});
  RobotIo io(bus::loadCanConfig(defaultCanConfig()), socketCanChannels(), hilOptions());
  try {
    io.configure(canopen::systemBootClock());
    FAIL() << "configured despite the injected abort";
  } catch (const canopen::BootError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bus 'l_shoulder' (can5): drive l_shoulder_y (node 3)"), std::string::npos)
        << m;
    EXPECT_NE(m.find("0x6060:00"), std::string::npos) << m;
    EXPECT_NE(m.find("0x06090030"), std::string::npos) << m;
  }
}

TEST(HilRobot, TheWristWrenchWithBiasRemovedMatchesTheInjectedOne) {
  REQUIRE_ROBOT_BUSES();
  PlantProcess plantProcess;
  const bus::CanConfig config = bus::loadCanConfig(defaultCanConfig());
  RobotIo io(config, socketCanChannels(), hilOptions());
  ASSERT_GT(bootAndEnable(io), 0) << io.describeFaults();
  const std::vector<double> q = measured(io);
  for (int k = 0; k < 5; ++k) lockstep(io, q);
  for (std::size_t s = 0; s < io.sensorCount(); ++s) ASSERT_TRUE(io.tare(s));
  EXPECT_EQ(plantProcess.command("wrench right 12 -3.5 20 0.4 -0.25 0.1"), "ok");
  EXPECT_EQ(plantProcess.command("wrench left -8 6 -15 -0.3 0.2 0.05"), "ok");
  for (int k = 0; k < 5; ++k) lockstep(io, q);
  const std::map<std::string, ft::Wrench> injected{{"right", {12, -3.5, 20, 0.4, -0.25, 0.1}},
                                                   {"left", {-8, 6, -15, -0.3, 0.2, 0.05}}};
  for (std::size_t s = 0; s < io.sensorCount(); ++s) {
    const ft::Wrench& want = injected.at(config.sensors[s].wrist);
    ASSERT_TRUE(io.sensorState(s).fresh) << config.sensors[s].wrist;
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(io.wrench(s)[i], want[i], 0.02 + 1e-3 * std::abs(want[i]))
          << config.sensors[s].wrist << " axis " << i;
    }
  }
  EXPECT_TRUE(io.healthy()) << io.describeFaults();
}

}  // namespace
}  // namespace mimetic::hal
