// mimeticd's configuration (firmware/daemon/daemon_config): the shipped files load, relative
// paths resolve against the config's folder, and every error branch names the file, the key
// path and the expected form (STYLE.md practices 8 and 9).
#include <gtest/gtest.h>

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "mimetic/firmware/daemon/daemon_config.hpp"
#include "mimetic/loader/config_error.hpp"
#include "paths.hpp"

namespace dm = mimetic::firmware::daemon;
namespace fs = std::filesystem;
using mimetic::ConfigError;

namespace {

// The required keys, pointing at files the fixture creates.
constexpr const char* kRequired =
    "schema: mimetic-daemon/1\n"
    "robot: robot.yaml\n"
    "can: can.yaml\n"
    "markers: markers.yaml\n"
    "state_dir: state\n";

class DaemonConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "mimetic-daemon-XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    for (const char* name : {"robot.yaml", "can.yaml", "markers.yaml"}) writeFile(name, "{}\n");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string writeFile(const std::string& name, const std::string& text) const {
    const fs::path file = dir_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file.string();
  }

  /// Writes `text` as the config and loads it.
  dm::DaemonConfig load(const std::string& text, dm::LoadOptions options = {}) const {
    return dm::loadDaemonConfig(writeFile("mimeticd.yaml", text), options);
  }

  /// The message of the ConfigError loading `text` throws; checks it names the config file.
  std::string errorOf(const std::string& text) const {
    const std::string file = writeFile("mimeticd.yaml", text);
    try {
      dm::loadDaemonConfig(file);
    } catch (const ConfigError& e) {
      std::string message = e.what();
      EXPECT_EQ(message.rfind(file, 0), 0U) << message;
      return message;
    }
    ADD_FAILURE() << "no ConfigError for:\n" << text;
    return {};
  }

  fs::path dir_;
};

void expectHas(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
}

std::string canonical(const std::string& relative) {
  return fs::weakly_canonical(mimetic::test::source(relative)).string();
}

// ---- the shipped configs ------------------------------------------------------------------

TEST(DaemonConfigShipped, DevelopmentConfigLoadsAndItsPathsExist) {
  const dm::DaemonConfig c = dm::loadDaemonConfig(mimetic::test::source("config/mimeticd.yaml"));
  EXPECT_EQ(fs::weakly_canonical(c.robot).string(), canonical("config/robots/default.yaml"));
  EXPECT_EQ(fs::weakly_canonical(c.can).string(), canonical("config/can/default.yaml"));
  EXPECT_EQ(fs::weakly_canonical(c.markers).string(),
            canonical("config/markers/upper_body_20.yaml"));
  for (const std::string& p : {c.robot, c.can, c.markers}) {
    EXPECT_TRUE(fs::path(p).is_absolute()) << p;
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
  }
  EXPECT_EQ(fs::weakly_canonical(c.stateDir).string(),
            fs::weakly_canonical(mimetic::test::source("build/mimeticd-state")).string());
  EXPECT_EQ(c.recorder.directory, (fs::path(c.stateDir) / "recordings").string());
  EXPECT_EQ(c.shell.device, "");
}

// The development config documents the schema: the values it states are the defaults.
TEST(DaemonConfigShipped, DevelopmentConfigStatesTheDefaults) {
  const dm::DaemonConfig c = dm::loadDaemonConfig(mimetic::test::source("config/mimeticd.yaml"));
  const dm::DaemonConfig d;
  EXPECT_EQ(c.shell.baud, d.shell.baud);
  EXPECT_EQ(c.shell.armSeconds, d.shell.armSeconds);
  EXPECT_EQ(c.mocap.port, d.mocap.port);
  EXPECT_EQ(c.mocap.bind, d.mocap.bind);
  EXPECT_EQ(c.mocap.allowedSources, d.mocap.allowedSources);
  EXPECT_EQ(c.mocap.labToRobot.translation, d.mocap.labToRobot.translation);
  EXPECT_EQ(c.mocap.labToRobot.yawDeg, d.mocap.labToRobot.yawDeg);
  EXPECT_EQ(c.loop.periodMs, d.loop.periodMs);
  EXPECT_EQ(c.loop.rtPriority, d.loop.rtPriority);
  EXPECT_EQ(c.loop.rtCpu, d.loop.rtCpu);
  EXPECT_EQ(c.loop.reserveRtCpu, d.loop.reserveRtCpu);
  EXPECT_EQ(c.loop.keepCpuAwake, d.loop.keepCpuAwake);
  EXPECT_EQ(c.loop.lockMemory, d.loop.lockMemory);
  EXPECT_EQ(c.loop.overrunFaultAfter, d.loop.overrunFaultAfter);
  EXPECT_EQ(c.loop.setupFailure, d.loop.setupFailure);
  EXPECT_EQ(c.damping.periodMs, d.damping.periodMs);
  EXPECT_EQ(c.damping.staleMs, d.damping.staleMs);
  EXPECT_EQ(c.monitors.mocapDegradedMs, d.monitors.mocapDegradedMs);
  EXPECT_EQ(c.monitors.mocapLostMs, d.monitors.mocapLostMs);
  EXPECT_EQ(c.monitors.staleFeedbackCycles, d.monitors.staleFeedbackCycles);
  EXPECT_EQ(c.monitors.jointLimitMarginRad, d.monitors.jointLimitMarginRad);
  EXPECT_EQ(c.monitors.velocityLimitFactor, d.monitors.velocityLimitFactor);
  EXPECT_EQ(c.monitors.minUsableMarkers, d.monitors.minUsableMarkers);
  EXPECT_EQ(c.homing.speedFraction, d.homing.speedFraction);
  EXPECT_EQ(c.homing.minSeconds, d.homing.minSeconds);
  EXPECT_EQ(c.contact.forceLimitN, d.contact.forceLimitN);
  EXPECT_EQ(c.contact.dMinM, d.contact.dMinM);
  EXPECT_EQ(c.contact.dFreeM, d.contact.dFreeM);
  EXPECT_EQ(c.recorder.seconds, d.recorder.seconds);
  ASSERT_EQ(c.gains.size(), d.gains.size());
  for (std::size_t i = 0; i < c.gains.size(); ++i) {
    EXPECT_EQ(c.gains[i].name, d.gains[i].name);
    EXPECT_EQ(c.gains[i].unit, d.gains[i].unit);
    EXPECT_EQ(c.gains[i].min, d.gains[i].min);
    EXPECT_EQ(c.gains[i].max, d.gains[i].max);
    EXPECT_EQ(c.gains[i].defaultValue, d.gains[i].defaultValue);
  }
}

TEST(DaemonConfigShipped, InstalledConfigParses) {
  const dm::DaemonConfig c = dm::loadDaemonConfig(
      mimetic::test::source("firmware/packaging/mimeticd.yaml"), dm::LoadOptions{false});
  EXPECT_EQ(c.robot, "/etc/mimetic/robots/default.yaml");
  EXPECT_EQ(c.can, "/etc/mimetic/can/default.yaml");
  EXPECT_EQ(c.markers, "/etc/mimetic/markers/upper_body_20.yaml");
  EXPECT_EQ(c.stateDir, "/var/lib/mimetic");
  EXPECT_EQ(c.recorder.directory, "/var/lib/mimetic/recordings");
  EXPECT_EQ(c.shell.device, "/dev/ttyS1");
  EXPECT_EQ(c.loop.setupFailure, mimetic::firmware::rt::SetupFailurePolicy::kFatal);
  EXPECT_EQ(c.loop.rtCpu, 1);
  EXPECT_LE(c.loop.rtPriority, 90);  // LimitRTPRIO of mimeticd.service
}

TEST(DaemonConfigShipped, InstalledConfigNamesMissingFilesWhenChecked) {
  try {
    dm::loadDaemonConfig(mimetic::test::source("firmware/packaging/mimeticd.yaml"));
    if (!fs::exists("/etc/mimetic/robots/default.yaml")) ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    expectHas(e.what(), "robot: expected an existing file");
    expectHas(e.what(), "/etc/mimetic/robots/default.yaml does not exist");
  }
}

// ---- values and defaults ------------------------------------------------------------------

TEST_F(DaemonConfigTest, RequiredKeysAloneGiveTheDefaults) {
  const dm::DaemonConfig c = load(kRequired);
  const dm::DaemonConfig d;
  EXPECT_EQ(c.robot, (dir_ / "robot.yaml").string());
  EXPECT_EQ(c.stateDir, (dir_ / "state").string());
  EXPECT_EQ(c.recorder.directory, (dir_ / "state" / "recordings").string());
  EXPECT_EQ(c.shell.device, "");
  EXPECT_EQ(c.shell.baud, 115200);
  EXPECT_EQ(c.mocap.port, 7001);
  EXPECT_EQ(c.mocap.bind, "0.0.0.0");
  EXPECT_EQ(c.loop.periodMs, 2.0);
  EXPECT_EQ(c.loop.rtPriority, 80);
  EXPECT_EQ(c.loop.setupFailure, mimetic::firmware::rt::SetupFailurePolicy::kWarning);
  ASSERT_EQ(c.gains.size(), 4U);
  EXPECT_EQ(c.gains[0].name, "hand_spring_n_per_m");
  EXPECT_EQ(c.gains[0].defaultValue, 48000.0);
  EXPECT_EQ(c.gains[3].name, "damping_ratio");
  EXPECT_EQ(c.contact.dMinM, d.contact.dMinM);
}

TEST_F(DaemonConfigTest, ReadsEveryKindOfValue) {
  const dm::DaemonConfig c =
      load(std::string(kRequired) +
           "shell: {device: /dev/ttyUSB0, baud: 921600, arm_seconds: 60}\n"
           "mocap:\n"
           "  port: 9000\n"
           "  bind: 192.168.10.2\n"
           "  allowed_sources: [192.168.10.5, 10.0.0.1]\n"
           "  lab_to_robot: {translation: [1, -2, 0.5], yaw_deg: -90}\n"
           "loop: {rt_priority: 0, rt_cpu: 3, lock_memory: false,\n"
           "       setup_failure: fatal, period_ms: 1, phase_ms: 0.25}\n"
           "homing: {speed_fraction: 1}\n"
           "gains: [{name: damping_ratio, unit: \"1\", min: 0.5, max: 1, default: 0.9}]\n");
  EXPECT_EQ(c.shell.device, "/dev/ttyUSB0");
  EXPECT_EQ(c.shell.baud, 921600);
  EXPECT_EQ(c.shell.armSeconds, 60.0);
  EXPECT_EQ(c.mocap.port, 9000);
  EXPECT_EQ(c.mocap.bind, "192.168.10.2");
  EXPECT_EQ(c.mocap.allowedSources, (std::vector<std::string>{"192.168.10.5", "10.0.0.1"}));
  EXPECT_EQ(c.mocap.labToRobot.translation, Eigen::Vector3d(1, -2, 0.5));
  EXPECT_EQ(c.mocap.labToRobot.yawDeg, -90.0);
  EXPECT_EQ(c.loop.rtPriority, 0);
  EXPECT_EQ(c.loop.rtCpu, 3);
  EXPECT_FALSE(c.loop.lockMemory);
  EXPECT_EQ(c.loop.setupFailure, mimetic::firmware::rt::SetupFailurePolicy::kFatal);
  EXPECT_EQ(c.loop.periodMs, 1.0);
  EXPECT_EQ(c.loop.phaseMs, 0.25);
  EXPECT_EQ(c.homing.speedFraction, 1.0);
  ASSERT_EQ(c.gains.size(), 1U);
  EXPECT_EQ(c.gains[0].name, "damping_ratio");
  EXPECT_EQ(c.gains[0].defaultValue, 0.9);
}

TEST_F(DaemonConfigTest, RelativePathsResolveAgainstTheConfigFolder) {
  writeFile("sub/can.yaml", "{}\n");
  const std::string file = writeFile("sub/mimeticd.yaml",
                                     "schema: mimetic-daemon/1\n"
                                     "robot: ../robot.yaml\n"
                                     "can: ./can.yaml\n"
                                     "markers: " +
                                         (dir_ / "markers.yaml").string() +
                                         "\n"
                                         "state_dir: ../var/state\n"
                                         "shell: {symlink: run/shell}\n"
                                         "recorder: {directory: rec}\n");
  const fs::path previous = fs::current_path();
  fs::current_path(fs::temp_directory_path());  // not the config's folder
  const dm::DaemonConfig c = dm::loadDaemonConfig(file);
  fs::current_path(previous);
  EXPECT_EQ(c.robot, (dir_ / "robot.yaml").string());
  EXPECT_EQ(c.can, (dir_ / "sub" / "can.yaml").string());
  EXPECT_EQ(c.markers, (dir_ / "markers.yaml").string());
  EXPECT_EQ(c.stateDir, (dir_ / "var" / "state").string());
  EXPECT_EQ(c.shell.symlink, (dir_ / "sub" / "run" / "shell").string());
  EXPECT_EQ(c.recorder.directory, (dir_ / "sub" / "rec").string());
}

TEST_F(DaemonConfigTest, MissingFilesAreNotCheckedWhenTurnedOff) {
  const dm::DaemonConfig c = load(
      "schema: mimetic-daemon/1\nrobot: none.yaml\ncan: none.yaml\nmarkers: none.yaml\n"
      "state_dir: s\n",
      dm::LoadOptions{false});
  EXPECT_EQ(c.robot, (dir_ / "none.yaml").string());
}

TEST_F(DaemonConfigTest, DescribeListsEverySetting) {
  const std::string text = dm::describe(load(kRequired));
  for (const char* part : {"mimeticd configuration from ",
                           "schema",
                           "mimetic-daemon/1",
                           "robot",
                           "state_dir",
                           "shell.device",
                           "shell.baud",
                           "115200 bit/s",
                           "shell.arm_seconds",
                           "mocap.port",
                           "mocap.allowed_sources",
                           "mocap.lab_to_robot.translation",
                           "[0, 0, 0] m",
                           "mocap.lab_to_robot.yaw_deg",
                           "loop.period_ms",
                           "2 ms",
                           "loop.setup_failure",
                           "warning",
                           "loop.lock_memory",
                           "true",
                           "damping.stale_ms",
                           "monitors.min_usable_markers",
                           "homing.speed_fraction",
                           "contact.d_free_m",
                           "0.35 m",
                           "recorder.directory",
                           "gains.hand_spring_n_per_m",
                           "48000 N/m",
                           "may set 1000 .. 60000",
                           "gains.damping_ratio"}) {
    expectHas(text, part);
  }
}

// ---- one test per error branch ------------------------------------------------------------

TEST_F(DaemonConfigTest, MissingConfigFile) {
  const std::string file = (dir_ / "absent.yaml").string();
  try {
    dm::loadDaemonConfig(file);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    expectHas(e.what(), file + ": cannot open the file");
  }
}

TEST_F(DaemonConfigTest, DocumentNotAMap) {
  expectHas(errorOf("- a\n- b\n"), "expected a map of settings");
}

TEST_F(DaemonConfigTest, MissingRequiredKey) {
  const std::string m =
      errorOf("schema: mimetic-daemon/1\nrobot: robot.yaml\nmarkers: markers.yaml\nstate_dir: s\n");
  expectHas(m, "can: missing required key (expected CAN buses and devices");
}

TEST_F(DaemonConfigTest, MissingStateDir) {
  expectHas(errorOf("schema: mimetic-daemon/1\nrobot: robot.yaml\ncan: can.yaml\n"
                    "markers: markers.yaml\n"),
            "state_dir: missing required key");
}

TEST_F(DaemonConfigTest, EmptyRequiredPath) {
  expectHas(errorOf("schema: mimetic-daemon/1\nrobot: \"\"\ncan: can.yaml\nmarkers: markers.yaml\n"
                    "state_dir: s\n"),
            "robot: expected a non-empty path");
}

TEST_F(DaemonConfigTest, MissingSchema) {
  expectHas(errorOf("robot: robot.yaml\n"),
            "schema: missing required key (expected schema: mimetic-daemon/1)");
}

TEST_F(DaemonConfigTest, WrongSchema) {
  const std::string m = errorOf("schema: mimetic-robot/1\nname: default\n");
  expectHas(m, ":1:9: schema: expected 'mimetic-daemon/1', got 'mimetic-robot/1'");
}

TEST_F(DaemonConfigTest, UnknownTopLevelKeyListsTheAllowed) {
  const std::string m = errorOf(std::string(kRequired) + "shel: {baud: 9600}\n");
  expectHas(m,
            "shel: unknown key; allowed here: schema, robot, can, markers, state_dir, shell, "
            "mocap, loop, damping, monitors, homing, contact, recorder, gains");
}

TEST_F(DaemonConfigTest, UnknownNestedKeyListsTheAllowed) {
  const std::string m = errorOf(std::string(kRequired) + "loop:\n  perod_ms: 2\n");
  expectHas(m,
            "loop.perod_ms: unknown key; allowed here: period_ms, phase_ms, rt_priority, rt_cpu, "
            "reserve_rt_cpu, "
            "keep_cpu_awake, dodge_interference, lock_memory, overrun_fault_after, setup_failure");
}

TEST_F(DaemonConfigTest, UnknownKeyWithoutValue) {
  expectHas(errorOf(std::string(kRequired) + "loop:\n  perod_ms:\n"),
            "loop: unknown key 'perod_ms'; allowed here: period_ms");
}

TEST_F(DaemonConfigTest, SectionNotAMap) {
  expectHas(errorOf(std::string(kRequired) + "loop: 2\n"),
            "loop: expected a map of settings, got '2'");
}

TEST_F(DaemonConfigTest, NumberOutOfRangeGivesLineKeyAndRange) {
  const std::string m = errorOf(std::string(kRequired) + "loop:\n  period_ms: 0\n");
  expectHas(m, "mimeticd.yaml:7:14: loop.period_ms: expected a number in [0.5, 10], got 0");
}

TEST_F(DaemonConfigTest, NotANumber) {
  expectHas(errorOf(std::string(kRequired) + "damping: {period_ms: fast}\n"),
            "damping.period_ms: expected a number in [10, 500], got 'fast'");
}

TEST_F(DaemonConfigTest, NonInteger) {
  expectHas(errorOf(std::string(kRequired) + "loop: {rt_priority: 2.5}\n"),
            "loop.rt_priority: expected an integer in [0, 99], got 2.5");
}

TEST_F(DaemonConfigTest, PortOutOfRange) {
  expectHas(errorOf(std::string(kRequired) + "mocap: {port: 70000}\n"),
            "mocap.port: expected an integer in [1, 65535], got 70000");
}

TEST_F(DaemonConfigTest, OpenLowerBound) {
  expectHas(errorOf(std::string(kRequired) + "homing: {speed_fraction: 0}\n"),
            "homing.speed_fraction: expected a number in (0, 1], got 0");
}

TEST_F(DaemonConfigTest, ContactForceOutOfRange) {
  expectHas(errorOf(std::string(kRequired) + "contact: {force_limit_n: 250}\n"),
            "contact.force_limit_n: expected a number in [1, 200], got 250");
}

TEST_F(DaemonConfigTest, BadBaud) {
  const std::string m = errorOf(std::string(kRequired) + "shell: {baud: 100000}\n");
  expectHas(m, "shell.baud: expected a standard baud rate (9600, 19200, 38400, 57600, 115200, ");
  expectHas(m, "3500000, 4000000), got 100000");
}

TEST_F(DaemonConfigTest, BaudNotANumber) {
  expectHas(errorOf(std::string(kRequired) + "shell: {baud: fast}\n"),
            "shell.baud: expected a standard baud rate (9600, ");
}

TEST_F(DaemonConfigTest, BadIpv4Bind) {
  expectHas(errorOf(std::string(kRequired) + "mocap: {bind: 192.168.1.256}\n"),
            "mocap.bind: expected a dotted-quad IPv4 address such as 192.168.1.20, got "
            "'192.168.1.256'");
}

TEST_F(DaemonConfigTest, BadIpv4InAllowedSourcesNamesTheIndex) {
  expectHas(errorOf(std::string(kRequired) + "mocap: {allowed_sources: [10.0.0.1, 10.0.0]}\n"),
            "mocap.allowed_sources[1]: expected a dotted-quad IPv4 address");
}

TEST_F(DaemonConfigTest, AllowedSourcesNotAList) {
  expectHas(errorOf(std::string(kRequired) + "mocap: {allowed_sources: 10.0.0.1}\n"),
            "mocap.allowed_sources: expected a list of IPv4 addresses");
}

TEST_F(DaemonConfigTest, Ipv4Forms) {
  for (const char* good : {"0.0.0.0", "255.255.255.255", "10.0.0.1", "192.168.100.20"}) {
    EXPECT_EQ(load(std::string(kRequired) + "mocap: {bind: \"" + good + "\"}\n").mocap.bind, good);
  }
  for (const char* bad : {"", "1.2.3", "1.2.3.4.5", "01.2.3.4", "1.2.3.a", "256.1.1.1", " 1.2.3.4",
                          "1..2.3", "1.2.3.4.", "1234.1.1.1", "-1.2.3.4", "::1"}) {
    expectHas(errorOf(std::string(kRequired) + "mocap: {bind: \"" + bad + "\"}\n"),
              "mocap.bind: expected a dotted-quad IPv4 address");
  }
}

TEST_F(DaemonConfigTest, TranslationOfWrongLength) {
  expectHas(errorOf(std::string(kRequired) + "mocap: {lab_to_robot: {translation: [1, 2]}}\n"),
            "mocap.lab_to_robot.translation: expected a list of 3 numbers [x, y, z] in m, got a "
            "list of 2");
}

TEST_F(DaemonConfigTest, TranslationElementOutOfRange) {
  expectHas(
      errorOf(std::string(kRequired) + "mocap: {lab_to_robot: {translation: [0, 0, 1000]}}\n"),
      "mocap.lab_to_robot.translation[2]: expected a number in [-100, 100], got 1000");
}

TEST_F(DaemonConfigTest, DMinNotBelowDFreeNamesBoth) {
  const std::string m = errorOf(std::string(kRequired) + "contact: {d_min_m: 0.4}\n");
  expectHas(m,
            "contact.d_min_m: expected contact.d_min_m < contact.d_free_m, got d_min_m 0.4 m "
            ">= d_free_m 0.35 m");
}

TEST_F(DaemonConfigTest, MocapLostBelowDegradedNamesBoth) {
  const std::string m = errorOf(std::string(kRequired) + "monitors: {mocap_lost_ms: 20}\n");
  expectHas(m,
            "monitors.mocap_lost_ms: expected monitors.mocap_lost_ms >= "
            "monitors.mocap_degraded_ms, got mocap_lost_ms 20 ms < mocap_degraded_ms 30 ms");
}

TEST_F(DaemonConfigTest, DampingStaleNotAbovePeriodNamesBoth) {
  const std::string m =
      errorOf(std::string(kRequired) + "damping: {period_ms: 200, stale_ms: 200}\n");
  expectHas(m, "damping.stale_ms: expected damping.stale_ms > damping.period_ms");
}

TEST_F(DaemonConfigTest, LoopPhaseNotBelowThePeriodNamesBoth) {
  const std::string m = errorOf(std::string(kRequired) + "loop: {period_ms: 1, phase_ms: 1}\n");
  expectHas(m,
            "loop.phase_ms: expected loop.phase_ms < loop.period_ms, got phase_ms 1 ms >= "
            "period_ms 1 ms");
}

TEST_F(DaemonConfigTest, GainDefaultOutsideBounds) {
  const std::string m =
      errorOf(std::string(kRequired) +
              "gains:\n  - {name: force_limit_n, unit: N, min: 1, max: 10, default: 11}\n");
  expectHas(m, "gains[0].default: expected a number in [1, 10] (this gain's min and max), got 11");
}

TEST_F(DaemonConfigTest, GainMaxBelowMin) {
  expectHas(errorOf(std::string(kRequired) +
                    "gains:\n  - {name: force_limit_n, unit: N, min: 10, max: 1, default: 5}\n"),
            "gains[0].max: expected max >= min (10), got 1");
}

TEST_F(DaemonConfigTest, DuplicateGain) {
  const std::string m =
      errorOf(std::string(kRequired) +
              "gains:\n"
              "  - {name: force_limit_n, unit: N, min: 1, max: 9, default: 5}\n"
              "  - {name: damping_ratio, unit: \"1\", min: 0.5, max: 1, default: 1}\n"
              "  - {name: force_limit_n, unit: N, min: 1, max: 20, default: 9}\n");
  expectHas(m,
            "gains[2].name: duplicate gain 'force_limit_n' (also gains[0]); expected unique names");
}

TEST_F(DaemonConfigTest, GainBadName) {
  expectHas(errorOf(std::string(kRequired) +
                    "gains:\n  - {name: Hand Spring, unit: N, min: 0, max: 1, default: 0}\n"),
            "gains[0].name: expected one of the gains mimeticd applies (hand_spring_n_per_m, "
            "wrist_spring_n_per_m, force_limit_n, damping_ratio), got 'Hand Spring'");
}

TEST_F(DaemonConfigTest, GainMissingKey) {
  expectHas(errorOf(std::string(kRequired) +
                    "gains:\n  - {name: force_limit_n, min: 0, max: 1, default: 0}\n"),
            "gains[0].unit: missing required key");
}

TEST_F(DaemonConfigTest, GainTheLoopDoesNotHaveOrInAnotherUnit) {
  expectHas(errorOf(std::string(kRequired) +
                    "gains:\n  - {name: kp_hip, unit: Nm/rad, min: 0, max: 1, default: 0}\n"),
            "gains[0].name: expected one of the gains mimeticd applies");
  expectHas(errorOf(std::string(kRequired) +
                    "gains:\n  - {name: hand_spring_n_per_m, unit: N/mm, min: 1, max: 60, "
                    "default: 48}\n"),
            "gains[0].unit: expected N/m, the unit of hand_spring_n_per_m, got 'N/mm'");
}

TEST_F(DaemonConfigTest, GainUnknownKey) {
  expectHas(errorOf(std::string(kRequired) +
                    "gains:\n  - {name: k, unit: N, min: 0, max: 1, default: 0, step: 1}\n"),
            "gains[0].step: unknown key; allowed here: name, unit, min, max, default");
}

TEST_F(DaemonConfigTest, GainsNotAList) {
  expectHas(errorOf(std::string(kRequired) + "gains: {k: 1}\n"),
            "gains: expected a list of gains, got a map");
}

TEST_F(DaemonConfigTest, MissingFileIsNamed) {
  const std::string m = errorOf(
      "schema: mimetic-daemon/1\nrobot: robot.yaml\ncan: can.yaml\nmarkers: nope.yaml\n"
      "state_dir: s\n");
  expectHas(m,
            "markers: expected an existing file (human marker set, schema mimetic-markers/1), "
            "but " +
                (dir_ / "nope.yaml").string() + " does not exist");
}

TEST_F(DaemonConfigTest, DirectoryInsteadOfFile) {
  fs::create_directories(dir_ / "robots");
  expectHas(errorOf("schema: mimetic-daemon/1\nrobot: robots\ncan: can.yaml\n"
                    "markers: markers.yaml\nstate_dir: s\n"),
            "robot: expected an existing file (robot YAML, schema mimetic-robot/1), but " +
                (dir_ / "robots").string() + " is not a regular file");
}

TEST_F(DaemonConfigTest, NonBoolForABool) {
  expectHas(errorOf(std::string(kRequired) + "loop: {lock_memory: yes}\n"),
            "loop.lock_memory: expected true or false, got 'yes'");
  expectHas(errorOf(std::string(kRequired) + "loop: {lock_memory: 1}\n"),
            "loop.lock_memory: expected true or false, got '1'");
  expectHas(errorOf(std::string(kRequired) + "loop: {lock_memory: [true]}\n"),
            "loop.lock_memory: expected true or false, got a list");
}

TEST_F(DaemonConfigTest, BadChoice) {
  expectHas(errorOf(std::string(kRequired) + "loop: {setup_failure: ignore}\n"),
            "loop.setup_failure: expected one of fatal, warning, got 'ignore'");
}

TEST_F(DaemonConfigTest, YamlSyntaxError) {
  expectHas(errorOf(std::string(kRequired) + "loop: {period_ms: 2\n"), "YAML syntax error");
}

}  // namespace
