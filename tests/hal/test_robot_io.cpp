// The whole CAN master (RobotIo: boot, SDO configuration, CSP cycle, wrist sensors) against
// the plant emulator (tools/plant) on in-process buses, on a simulated clock: the default
// robot's 30 drives and 2 sensors boot, enable without a jump, follow a trajectory, and every
// injected fault ends as the right, named drive fault. tests/hil/ runs the same pair as two
// processes on kernel vcan interfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "mimetic/hal/can/inprocess_bus.hpp"
#include "mimetic/hal/canopen/csp_bus.hpp"
#include "mimetic/hal/robot_io.hpp"
#include "mimetic/plant/plant.hpp"
#include "paths.hpp"

namespace mimetic::hal {
namespace {

constexpr std::uint64_t kCycleNs = 2'000'000;

can::InProcessEndpointConfig endpoint(const std::string& name) {
  can::InProcessEndpointConfig c;
  c.name = name;
  c.queueCapacity = 1024;
  c.fd = false;
  return c;
}

// One in-process bus per configured bus, the master's and the plant's channels on it, and a
// simulated clock that advances only when the master waits.
struct Rig {
  bus::CanConfig config;
  std::vector<std::unique_ptr<can::InProcessBus>> buses;
  std::unique_ptr<plant::Plant> plant;
  std::unique_ptr<RobotIo> io;
  std::uint64_t now = 1'000'000'000;

  explicit Rig(plant::PlantOptions options = {}, RobotIoOptions ioOptions = {})
      : config(bus::loadCanConfig(test::source("config/can/default.yaml"))) {
    for (const bus::BusSpec& b : config.buses) {
      buses.push_back(std::make_unique<can::InProcessBus>(b.name));
    }
    plant = std::make_unique<plant::Plant>(
        config,
        [&](const bus::BusSpec& b) -> std::unique_ptr<can::CanChannel> {
          return std::make_unique<can::InProcessChannel>(*busOf(b), endpoint("plant-" + b.name));
        },
        options);
    io = std::make_unique<RobotIo>(
        config,
        [&](const bus::BusSpec& b) -> std::unique_ptr<can::CanChannel> {
          return std::make_unique<can::InProcessChannel>(*busOf(b), endpoint("master-" + b.name));
        },
        ioOptions);
  }
  can::InProcessBus* busOf(const bus::BusSpec& b) {
    for (std::size_t i = 0; i < config.buses.size(); ++i) {
      if (config.buses[i].name == b.name) return buses[i].get();
    }
    return nullptr;
  }
  canopen::BootClock clock() {
    canopen::BootClock c;
    c.now = [this] { return now; };
    c.idle = [this] {
      now += 100'000;
      plant->poll(now);
    };
    return c;
  }
  void boot() { io->configure(clock()); }
  // One control cycle: the master's send, the devices' answer, the master's receive (so the
  // feedback flags describe this cycle when it returns).
  void cycle(const std::vector<double>& targets) {
    io->send(targets, now);
    now += kCycleNs / 2;
    plant->poll(now);
    now += kCycleNs / 2;
    plant->poll(now);
    io->receive(now);
  }
  std::vector<double> measured() const {
    std::vector<double> q;
    for (std::size_t d = 0; d < io->driveCount(); ++d) q.push_back(io->feedback(d).position);
    return q;
  }
  // Enables every drive, holding the measured positions; returns the cycles it took.
  int enableAll(int maxCycles = 200) {
    io->enable(now);
    for (int k = 0; k < maxCycles; ++k) {
      cycle(measured());
      if (io->allEnabled()) return k + 1;
    }
    return -1;
  }
};

TEST(RobotIo, BootsTheDefaultRobotAndEnablesEveryDrive) {
  Rig rig;
  const std::uint64_t start = rig.now;
  rig.boot();
  EXPECT_EQ(rig.io->driveCount(), 30U);
  EXPECT_EQ(rig.io->sensorCount(), 2U);
  for (std::size_t d = 0; d < rig.io->driveCount(); ++d) {
    const std::string& joint = rig.config.drives[d].joint;
    EXPECT_EQ(rig.plant->drive(joint).nmtState(), canopen::NmtState::Operational) << joint;
    // The mapping, heartbeat and mode the master configured, as the drive holds them.
    EXPECT_EQ(rig.plant->drive(joint).objects().get(0x6061, 0), 8U) << joint;
  }
  EXPECT_LT(rig.now - start, 2'000'000'000U)
      << "boot took " << static_cast<double>(rig.now - start) / 1e6 << " ms";
  const int cycles = rig.enableAll();
  ASSERT_GT(cycles, 0) << rig.io->describeFaults();
  EXPECT_LE(cycles, 6);  // shutdown, switch on, enable operation, one cycle each (+ delivery)
  EXPECT_TRUE(rig.io->healthy()) << rig.io->describeFaults();
  EXPECT_TRUE(rig.io->describeFaults().empty());
}

TEST(RobotIo, EnablingNeverMovesAJointAndTheTrajectoryIsFollowed) {
  plant::PlantOptions options;
  options.initialJointRad = {{"r_elbow_p", -1.2}, {"l_knee_p", 0.7}, {"waist_y", 0.3}};
  Rig rig(options);
  rig.boot();
  ASSERT_GT(rig.enableAll(), 0) << rig.io->describeFaults();
  const int elbow = rig.io->driveIndex("r_elbow_p");
  ASSERT_GE(elbow, 0);
  EXPECT_NEAR(rig.io->feedback(static_cast<std::size_t>(elbow)).position, -1.2, 1e-4);
  EXPECT_NEAR(rig.plant->drive("l_knee_p").positionRad(), 0.7, 1e-4);  // held, not pulled to 0
  // A slow sine on every joint around where it stands: the drives follow within the lag of
  // their position loop (wn 60 rad/s: 0.3 rad/s / 60 rad/s ~ 5 mrad), every cycle fresh.
  const std::vector<double> q0 = rig.measured();
  double worst = 0.0;
  int stale = 0;
  for (int k = 0; k < 1000; ++k) {
    std::vector<double> q = q0;
    const double t = k * 0.002;
    for (double& v : q) v += 0.1 * std::sin(3.0 * t);
    rig.cycle(q);
    for (std::size_t d = 0; d < rig.io->driveCount(); ++d) {
      if (!rig.io->feedback(d).fresh) ++stale;
    }
    if (k > 100) {
      const double lagged = q0[static_cast<std::size_t>(elbow)] + 0.1 * std::sin(3.0 * (t - 0.002));
      worst = std::max(worst, std::abs(rig.plant->drive("r_elbow_p").positionRad() - lagged));
    }
  }
  EXPECT_EQ(stale, 0);
  EXPECT_LT(worst, 0.01);
  EXPECT_TRUE(rig.io->healthy()) << rig.io->describeFaults();
}

TEST(RobotIo, AnInjectedDriveFaultIsReportedWithTheJointsNameAndCode) {
  Rig rig;
  rig.boot();
  ASSERT_GT(rig.enableAll(), 0);
  rig.plant->injectDriveFault("l_wrist_y", 0x2310);
  rig.cycle(rig.measured());
  rig.cycle(rig.measured());
  const int d = rig.io->driveIndex("l_wrist_y");
  EXPECT_NE(rig.io->faults(static_cast<std::size_t>(d)).bits & canopen::drive_fault::kEmergency, 0);
  EXPECT_EQ(rig.io->faults(static_cast<std::size_t>(d)).emcyCode, 0x2310);
  const std::string text = rig.io->describeFaults();
  EXPECT_NE(text.find("drive l_wrist_y (bus l_elbow, node 2)"), std::string::npos) << text;
  EXPECT_NE(text.find("EMCY 0x2310"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;  // only that drive
  // Clearing and enabling again resets the drive's fault (rising edge of controlword bit 7).
  rig.io->clearFaults();
  EXPECT_GT(rig.enableAll(), 0) << rig.io->describeFaults();
}

TEST(RobotIo, HeartbeatLossIsDetectedWithinTheConsumerTime) {
  Rig rig;
  rig.boot();
  ASSERT_GT(rig.enableAll(), 0);
  rig.plant->setHeartbeatStopped("r_knee_p", true);
  const std::uint64_t stoppedAt = rig.now;
  const std::size_t d = static_cast<std::size_t>(rig.io->driveIndex("r_knee_p"));
  int cycles = 0;
  while (rig.io->faults(d).bits == 0 && cycles < 1000) {
    rig.cycle(rig.measured());
    ++cycles;
  }
  EXPECT_EQ(rig.io->faults(d).bits, canopen::drive_fault::kHeartbeatLost);
  // The last heartbeat came at most one producer period before the stop; the latch comes at
  // the first cycle past the consumer time (300 ms) after it.
  const double ms = static_cast<double>(rig.io->faults(d).firstFaultNs - stoppedAt) / 1e6;
  EXPECT_LE(ms, rig.config.consumerTimeoutMs + 2.0);
  EXPECT_GE(ms, rig.config.consumerTimeoutMs - rig.config.driveHeartbeatMs - 2.0);
  EXPECT_NE(rig.io->describeFaults().find("drive r_knee_p"), std::string::npos);
}

TEST(RobotIo, ASdoAbortAtConfigureNamesTheDriveTheObjectAndTheCode) {
  Rig rig;
  rig.plant->injectSdoAbort("r_elbow_p", 0x6060, 0, 0x06090030);
  try {
    rig.boot();
    FAIL() << "the boot succeeded despite the abort";
  } catch (const canopen::BootError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bus 'r_elbow' (can3)"), std::string::npos) << m;
    EXPECT_NE(m.find("drive r_elbow_p (node 1)"), std::string::npos) << m;
    EXPECT_NE(m.find("0x6060"), std::string::npos) << m;
    EXPECT_NE(m.find("0x06090030"), std::string::npos) << m;
    EXPECT_NE(m.find("invalid value for parameter"), std::string::npos) << m;
  }
}

TEST(RobotIo, ASilentDriveAtBootIsNamed) {
  Rig rig;
  rig.plant->setBusSilent("l_shank", true);
  try {
    rig.boot();
    FAIL() << "the boot succeeded without the l_shank drives";
  } catch (const canopen::BootError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no boot-up message"), std::string::npos) << m;
    for (const char* joint : {"l_knee_p", "l_ankle_p", "l_ankle_r"}) {
      EXPECT_NE(m.find(std::string("drive ") + joint), std::string::npos) << m;
    }
    EXPECT_EQ(m.find("r_knee_p"), std::string::npos) << m;
  }
}

TEST(RobotIo, TheWristWrenchMatchesTheInjectedOneAfterTare) {
  Rig rig;
  rig.boot();
  ASSERT_GT(rig.enableAll(), 0);
  rig.cycle(rig.measured());
  rig.cycle(rig.measured());
  // The emulated sensors carry a gauge bias: before the tare the zero wrench reads non-zero.
  const ft::Wrench before = rig.io->wrench(0);
  double offset = 0.0;
  for (double v : before) offset = std::max(offset, std::abs(v));
  EXPECT_GT(offset, 0.1);
  ASSERT_TRUE(rig.io->tare(0));
  const ft::Wrench w{12.0, -3.5, 20.0, 0.4, -0.25, 0.1};
  rig.plant->setSensorWrench(rig.config.sensors[0].wrist, w);
  rig.cycle(rig.measured());
  rig.cycle(rig.measured());
  ASSERT_TRUE(rig.io->sensorState(0).fresh);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(rig.io->wrench(0)[i], w[i], 0.02 + 1e-3 * std::abs(w[i])) << "axis " << i;
  }
  // Saturation is reported and makes the I/O unhealthy, naming the sensor.
  rig.plant->setSensorSaturated(rig.config.sensors[0].wrist, true);
  rig.cycle(rig.measured());
  rig.cycle(rig.measured());
  EXPECT_EQ(rig.io->sensorState(0).status, ft::NetCanOemReader::Status::Saturated);
  EXPECT_FALSE(rig.io->healthy());
  EXPECT_NE(rig.io->describeFaults().find("F/T sensor " + rig.config.sensors[0].wrist),
            std::string::npos);
}

TEST(RobotIo, ASilentBusMakesItsDrivesStaleAndItsSensorSilent) {
  Rig rig;
  rig.boot();
  ASSERT_GT(rig.enableAll(), 0);
  rig.plant->setBusSilent("r_wrist", true);  // r_wrist_r, r_wrist_p and the right F/T sensor
  for (int k = 0; k < 5; ++k) rig.cycle(rig.measured());
  for (const char* joint : {"r_wrist_r", "r_wrist_p"}) {
    const std::size_t d = static_cast<std::size_t>(rig.io->driveIndex(joint));
    EXPECT_NE(rig.io->faults(d).bits & canopen::drive_fault::kFeedbackStale, 0) << joint;
  }
  EXPECT_EQ(rig.io->faults(static_cast<std::size_t>(rig.io->driveIndex("r_elbow_p"))).bits, 0);
  std::size_t right = 0;
  for (std::size_t s = 0; s < rig.config.sensors.size(); ++s) {
    if (rig.config.sensors[s].bus == "r_wrist") right = s;
  }
  EXPECT_TRUE(rig.io->sensorState(right).silent);
  EXPECT_NE(rig.io->describeFaults().find("silent"), std::string::npos);
}

TEST(RobotIo, TheCycleAllocatesNothing) {
  Rig rig;
  rig.boot();
  ASSERT_GT(rig.enableAll(), 0);
  std::vector<double> q = rig.measured();
  std::size_t allocations = 0;
  for (int k = 0; k < 500; ++k) {
    const std::size_t before = test::threadAllocationCount();
    rig.io->receive(rig.now);
    rig.io->send(q, rig.now);
    allocations += test::threadAllocationCount() - before;
    rig.now += kCycleNs;
    rig.plant->poll(rig.now);  // the plant is not under test here
  }
  EXPECT_EQ(allocations, 0U);
  EXPECT_TRUE(rig.io->healthy()) << rig.io->describeFaults();
}

}  // namespace
}  // namespace mimetic::hal
