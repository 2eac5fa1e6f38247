// The shell's commands through Shell::handleLine against a fake backend: every command, every
// error branch (unknown command, missing/extra arguments, bad mode, gain bounds / NaN / unknown
// name, arming and its expiry on an injected clock, overlong lines).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mimetic/firmware/build_info.hpp"
#include "mimetic/firmware/shell/shell.hpp"

namespace mimetic::firmware::shell {
namespace {

using namespace std::chrono_literals;

class FakeBackend : public ShellBackend {
 public:
  void describe(Topic topic, std::string& out) override {
    ++describeCalls;
    if (throwOn == topic) throw std::runtime_error("snapshot\nunavailable");
    if (emptyTopic == topic) return;
    out = "fake " + std::string(topicName(topic)) + " 0.25";  // no trailing newline on purpose
  }
  void gains(std::vector<GainInfo>& out) override { out = table; }
  ActionResult setGain(std::string_view name, double value) override {
    lastGainName = name;
    lastGainValue = value;
    ++setGainCalls;
    return ActionResult::success();
  }
  ActionResult setMode(Mode mode) override {
    modes.push_back(mode);
    return refuseMode ? ActionResult::failure("supervisor in FAULT\nreset first")
                      : ActionResult::success();
  }
  ActionResult estop() override {
    ++estops;
    return ActionResult::success("stopped");
  }
  ActionResult reset() override {
    ++resets;
    return ActionResult::success();
  }
  ActionResult recordStart() override {
    ++recordStarts;
    return ActionResult::success("recording to take-3");
  }
  ActionResult recordStop() override {
    ++recordStops;
    return ActionResult::failure("not recording");
  }

  std::vector<GainInfo> table = {{"kp_hip", "N·m/rad", 0.0, 2000.0, 800.0},
                                 {"kd_hip", "N·m·s/rad", 0.5, 50.0, 5.0}};
  std::optional<Topic> throwOn;
  std::optional<Topic> emptyTopic;
  bool refuseMode = false;
  int describeCalls = 0;
  int setGainCalls = 0;
  std::string lastGainName;
  double lastGainValue = 0.0;
  std::vector<Mode> modes;
  int estops = 0;
  int resets = 0;
  int recordStarts = 0;
  int recordStops = 0;
};

class ShellCommands : public ::testing::Test {
 protected:
  ShellConfig config() {
    ShellConfig c;
    c.armDuration = 30s;
    c.maxLineLength = 64;
    return c;
  }

  std::chrono::steady_clock::time_point now{std::chrono::seconds(1000)};
  FakeBackend backend;
  Shell shell{backend, config(), [this] { return now; }};

  std::string run(std::string_view line) { return shell.handleLine(line); }
  void arm() { ASSERT_EQ(run("arm"), "armed for 30 s (until 'disarm')\n"); }
};

std::size_t lineCount(const std::string& s) {
  return std::count(s.begin(), s.end(), '\n');
}

TEST_F(ShellCommands, HelpListsEveryCommand) {
  const std::string h = run("help");
  for (const char* name :
       {"help", "status", "state", "joints", "markers", "ft", "bus", "faults", "loop", "primitives",
        "recognize", "record start|stop", "gains get [NAME]", "gains set NAME VALUE",
        "mode imitation|interaction|teaching|idle", "estop", "reset", "arm", "disarm"}) {
    EXPECT_NE(h.find(name), std::string::npos) << "help lacks '" << name << "'";
  }
  EXPECT_NE(h.find("30 s"), std::string::npos) << "help should state the arming time";
  EXPECT_EQ(h.back(), '\n');
}

TEST_F(ShellCommands, EveryTopicAnswersFromTheBackend) {
  for (const char* name :
       {"state", "joints", "markers", "ft", "bus", "faults", "loop", "primitives", "recognize"}) {
    EXPECT_EQ(run(name), "fake " + std::string(name) + " 0.25\n");
  }
  EXPECT_EQ(backend.describeCalls, 9);
}

TEST_F(ShellCommands, StatusShowsVersionArmingAndBackendSummary) {
  EXPECT_EQ(run("status"),
            "mimeticd " + std::string(version()) + "\narmed: no\nfake status 0.25\n");
  arm();
  now += 10s;
  EXPECT_NE(run("status").find("armed: yes (20 s left)\n"), std::string::npos);
}

TEST_F(ShellCommands, EmptyTopicSaysNoData) {
  backend.emptyTopic = Topic::Faults;
  EXPECT_EQ(run("faults"), "(no data)\n");
}

TEST_F(ShellCommands, BlankLinesGiveNoReply) {
  EXPECT_EQ(run(""), "");
  EXPECT_EQ(run("   \t "), "");
  EXPECT_EQ(backend.describeCalls, 0);
}

TEST_F(ShellCommands, SurroundingBlanksAndTabsAreIgnored) {
  EXPECT_EQ(run("  \tjoints \t"), "fake joints 0.25\n");
}

TEST_F(ShellCommands, UnknownCommand) {
  EXPECT_EQ(run("jonts"), "error: unknown command 'jonts' (try 'help')\n");
  EXPECT_EQ(run("Status"), "error: unknown command 'Status' (try 'help')\n");
}

TEST_F(ShellCommands, ControlBytesInAnErrorAreShownAsQuestionMarks) {
  EXPECT_EQ(run("jo\x1b[2Jnts"), "error: unknown command 'jo?[2Jnts' (try 'help')\n");
}

TEST_F(ShellCommands, NoArgumentCommandsRejectExtraArguments) {
  for (const char* cmd : {"help", "status", "state", "joints", "markers", "ft", "bus", "faults",
                          "loop", "primitives", "recognize", "estop", "reset", "arm", "disarm"}) {
    EXPECT_EQ(run(std::string(cmd) + " now"),
              "error: '" + std::string(cmd) + "' takes no arguments, got 'now' (try 'help')\n");
  }
  EXPECT_EQ(backend.describeCalls, 0);
  EXPECT_EQ(backend.estops, 0);
  EXPECT_FALSE(shell.armed());
}

TEST_F(ShellCommands, EveryBadCommandGetsExactlyOneErrorLine) {
  for (const char* bad :
       {"jonts",
        "status x",
        "mode",
        "mode dance",
        "mode idle now",
        "gains",
        "gains put",
        "gains get a b",
        "gains set",
        "gains set kp_hip",
        "gains set kp_hip 1 2",
        "gains set kp_hip abc",
        "gains set kp_hip nan",
        "gains set kp_hip 5000",
        "gains set nope 1",
        "gains get nope",
        "record",
        "record pause",
        "record stop now",
        "reset",
        "mode idle",
        "record start",
        "gains set kp_hip 1",
        "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"}) {
    const std::string reply = run(bad);
    EXPECT_EQ(lineCount(reply), 1U) << bad << " -> " << reply;
    EXPECT_EQ(reply.rfind("error: ", 0), 0U) << bad << " -> " << reply;
    EXPECT_TRUE(reply.ends_with(" (try 'help')\n")) << bad << " -> " << reply;
  }
}

TEST_F(ShellCommands, ModeNeedsArm) {
  EXPECT_EQ(run("mode teaching"), "error: 'mode' needs 'arm' first (try 'help')\n");
  EXPECT_TRUE(backend.modes.empty());
}

TEST_F(ShellCommands, ModeRequestsEachMode) {
  arm();
  EXPECT_EQ(run("mode imitation"), "ok: mode imitation requested\n");
  EXPECT_EQ(run("mode interaction"), "ok: mode interaction requested\n");
  EXPECT_EQ(run("mode teaching"), "ok: mode teaching requested\n");
  EXPECT_EQ(run("mode idle"), "ok: mode idle requested\n");
  EXPECT_EQ(backend.modes,
            (std::vector<Mode>{Mode::Imitation, Mode::Interaction, Mode::Teaching, Mode::Idle}));
}

TEST_F(ShellCommands, ModeArgumentErrors) {
  arm();
  EXPECT_EQ(run("mode dance"),
            "error: 'mode' needs one of imitation|interaction|teaching|idle, got 'dance' (try "
            "'help')\n");
  EXPECT_EQ(run("mode"),
            "error: 'mode' needs one of imitation|interaction|teaching|idle, got nothing (try "
            "'help')\n");
  EXPECT_EQ(run("mode idle now"),
            "error: 'mode' takes one argument, got extra 'now' (try 'help')\n");
  EXPECT_EQ(run("mode IDLE"),
            "error: 'mode' needs one of imitation|interaction|teaching|idle, got 'IDLE' (try "
            "'help')\n");
  EXPECT_TRUE(backend.modes.empty());
}

TEST_F(ShellCommands, BadModeIsReportedBeforeMissingArm) {
  EXPECT_NE(run("mode dance").find("got 'dance'"), std::string::npos);
}

TEST_F(ShellCommands, BackendRefusalIsOneLine) {
  backend.refuseMode = true;
  arm();
  EXPECT_EQ(run("mode teaching"),
            "error: 'mode teaching' refused: supervisor in FAULT reset first\n");
}

TEST_F(ShellCommands, BackendExceptionIsOneErrorLine) {
  backend.throwOn = Topic::Joints;
  EXPECT_EQ(run("joints"), "error: 'joints' failed: snapshot unavailable\n");
}

TEST_F(ShellCommands, GainsGetPrintsTheTable) {
  const std::string t = run("gains get");
  EXPECT_EQ(lineCount(t), 3U) << t;
  EXPECT_EQ(t.rfind("name", 0), 0U) << t;
  for (const char* cell : {"unit", "min", "max", "current", "kp_hip", "N·m/rad", "2000", "800",
                           "kd_hip", "N·m·s/rad", "0.5", "50"}) {
    EXPECT_NE(t.find(cell), std::string::npos) << "table lacks '" << cell << "':\n" << t;
  }
}

TEST_F(ShellCommands, GainsGetAlignsColumnsByDisplayWidth) {
  const std::string t = run("gains get");
  // "current" starts in the same terminal column on every row (UTF-8 '·' is one column).
  std::vector<std::size_t> columns;
  std::size_t lineStart = 0;
  for (const std::string value : {"current", "800", "5"}) {
    const std::size_t lineEnd = t.find('\n', lineStart);
    const std::string row = t.substr(lineStart, lineEnd - lineStart);
    const std::size_t at = row.rfind(value);
    ASSERT_NE(at, std::string::npos) << row;
    const std::string before = row.substr(0, at);
    columns.push_back(std::count_if(before.begin(), before.end(), [](char c) {
      return (static_cast<unsigned char>(c) & 0xc0U) != 0x80U;
    }));
    lineStart = lineEnd + 1;
  }
  EXPECT_EQ(columns[0], columns[1]);
  EXPECT_EQ(columns[0], columns[2]);
}

TEST_F(ShellCommands, GainsGetOne) {
  EXPECT_EQ(run("gains get kd_hip"), "kd_hip = 5 N·m·s/rad (min 0.5, max 50)\n");
}

TEST_F(ShellCommands, GainsGetEmptyTable) {
  backend.table.clear();
  EXPECT_EQ(run("gains get"), "(no gains)\n");
}

TEST_F(ShellCommands, GainsGetErrors) {
  EXPECT_EQ(run("gains get kp_knee"),
            "error: unknown gain 'kp_knee'; 'gains get' lists them (try 'help')\n");
  EXPECT_EQ(run("gains get kp_hip kd_hip"),
            "error: 'gains get' takes at most one NAME, got extra 'kd_hip' (try 'help')\n");
}

TEST_F(ShellCommands, GainsSubcommandErrors) {
  EXPECT_EQ(run("gains"), "error: 'gains' needs one of get|set, got nothing (try 'help')\n");
  EXPECT_EQ(run("gains put"), "error: 'gains' needs one of get|set, got 'put' (try 'help')\n");
}

TEST_F(ShellCommands, GainsSetNeedsArm) {
  EXPECT_EQ(run("gains set kp_hip 900"), "error: 'gains set' needs 'arm' first (try 'help')\n");
  EXPECT_EQ(backend.setGainCalls, 0);
}

TEST_F(ShellCommands, GainsSetPassesTheValue) {
  arm();
  EXPECT_EQ(run("gains set kp_hip 900.5"), "ok: kp_hip = 900.5 N·m/rad (was 800)\n");
  EXPECT_EQ(backend.lastGainName, "kp_hip");
  EXPECT_DOUBLE_EQ(backend.lastGainValue, 900.5);
}

TEST_F(ShellCommands, GainsSetBoundsAreInclusive) {
  arm();
  EXPECT_EQ(run("gains set kd_hip 0.5").rfind("ok: ", 0), 0U);
  EXPECT_DOUBLE_EQ(backend.lastGainValue, 0.5);
  EXPECT_EQ(run("gains set kd_hip 50").rfind("ok: ", 0), 0U);
  EXPECT_DOUBLE_EQ(backend.lastGainValue, 50.0);
  EXPECT_EQ(run("gains set kd_hip +7").rfind("ok: ", 0), 0U);
  EXPECT_DOUBLE_EQ(backend.lastGainValue, 7.0);
  EXPECT_EQ(run("gains set kd_hip 1e1").rfind("ok: ", 0), 0U);
  EXPECT_DOUBLE_EQ(backend.lastGainValue, 10.0);
  EXPECT_EQ(backend.setGainCalls, 4);
}

TEST_F(ShellCommands, GainsSetOutOfRangeNamesTheBounds) {
  arm();
  EXPECT_EQ(run("gains set kp_hip 5000"),
            "error: gain 'kp_hip' = 5000 is out of range [0, 2000] N·m/rad (try 'help')\n");
  EXPECT_EQ(run("gains set kd_hip 0.25"),
            "error: gain 'kd_hip' = 0.25 is out of range [0.5, 50] N·m·s/rad (try 'help')\n");
  EXPECT_EQ(run("gains set kd_hip -1"),
            "error: gain 'kd_hip' = -1 is out of range [0.5, 50] N·m·s/rad (try 'help')\n");
  EXPECT_EQ(backend.setGainCalls, 0);
}

TEST_F(ShellCommands, GainsSetRejectsNonFiniteValues) {
  arm();
  for (const char* v : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999"}) {
    EXPECT_EQ(
        run(std::string("gains set kp_hip ") + v),
        "error: 'gains set' needs a finite VALUE, got '" + std::string(v) + "' (try 'help')\n");
  }
  EXPECT_EQ(backend.setGainCalls, 0);
}

TEST_F(ShellCommands, GainsSetRejectsNonNumericValues) {
  arm();
  for (const char* v : {"abc", "12abc", "1,5", "0x10", "+-5", "+", "--1", "1..2"}) {
    EXPECT_EQ(
        run(std::string("gains set kp_hip ") + v),
        "error: 'gains set' needs a number for VALUE, got '" + std::string(v) + "' (try 'help')\n");
  }
  EXPECT_EQ(backend.setGainCalls, 0);
}

TEST_F(ShellCommands, GainsSetUnknownName) {
  arm();
  EXPECT_EQ(run("gains set kp_knee 1"),
            "error: unknown gain 'kp_knee'; 'gains get' lists them (try 'help')\n");
  EXPECT_EQ(backend.setGainCalls, 0);
}

TEST_F(ShellCommands, GainsSetArgumentCount) {
  arm();
  EXPECT_EQ(run("gains set"), "error: 'gains set' needs NAME VALUE, got nothing (try 'help')\n");
  EXPECT_EQ(run("gains set kp_hip"),
            "error: 'gains set' needs NAME VALUE, got only NAME (try 'help')\n");
  EXPECT_EQ(run("gains set kp_hip 1 2"),
            "error: 'gains set' takes NAME VALUE, got extra '2' (try 'help')\n");
  EXPECT_EQ(backend.setGainCalls, 0);
}

TEST_F(ShellCommands, RecordStartNeedsArmStopDoesNot) {
  EXPECT_EQ(run("record start"), "error: 'record start' needs 'arm' first (try 'help')\n");
  EXPECT_EQ(backend.recordStarts, 0);
  EXPECT_EQ(run("record stop"), "error: 'record stop' refused: not recording\n");
  EXPECT_EQ(backend.recordStops, 1);
  arm();
  EXPECT_EQ(run("record start"), "ok: recording to take-3\n");
  EXPECT_EQ(backend.recordStarts, 1);
}

TEST_F(ShellCommands, RecordArgumentErrors) {
  EXPECT_EQ(run("record"), "error: 'record' needs one of start|stop, got nothing (try 'help')\n");
  EXPECT_EQ(run("record pause"),
            "error: 'record' needs one of start|stop, got 'pause' (try 'help')\n");
  EXPECT_EQ(run("record stop now"),
            "error: 'record stop' takes no further arguments, got 'now' (try 'help')\n");
  EXPECT_EQ(backend.recordStops, 0);
}

TEST_F(ShellCommands, EstopNeverNeedsArmAndDisarms) {
  EXPECT_EQ(run("estop"), "ok: stopped\n");
  EXPECT_EQ(backend.estops, 1);
  arm();
  EXPECT_EQ(run("estop"), "ok: stopped\n");
  EXPECT_EQ(backend.estops, 2);
  EXPECT_FALSE(shell.armed());
}

TEST_F(ShellCommands, ResetNeedsArm) {
  EXPECT_EQ(run("reset"), "error: 'reset' needs 'arm' first (try 'help')\n");
  EXPECT_EQ(backend.resets, 0);
  arm();
  EXPECT_EQ(run("reset"), "ok\n");
  EXPECT_EQ(backend.resets, 1);
}

TEST_F(ShellCommands, ArmExpiresOnTheInjectedClock) {
  arm();
  EXPECT_TRUE(shell.armed());
  now += 29s;
  EXPECT_EQ(run("mode idle"), "ok: mode idle requested\n");
  now += 1s;  // exactly the arming time: expired
  EXPECT_FALSE(shell.armed());
  EXPECT_EQ(run("mode idle"),
            "error: 'mode' needs 'arm' first (the last arm expired) (try 'help')\n");
  EXPECT_EQ(backend.modes.size(), 1U);
  arm();
  EXPECT_EQ(run("mode idle"), "ok: mode idle requested\n");
}

TEST_F(ShellCommands, ArmAgainRestartsTheWindow) {
  arm();
  now += 20s;
  arm();
  now += 20s;
  EXPECT_TRUE(shell.armed());
  EXPECT_EQ(std::chrono::ceil<std::chrono::seconds>(shell.armRemaining()), 10s);
}

TEST_F(ShellCommands, DisarmEndsArming) {
  EXPECT_EQ(run("disarm"), "disarmed (was not armed)\n");
  arm();
  EXPECT_EQ(run("disarm"), "disarmed\n");
  EXPECT_FALSE(shell.armed());
}

TEST_F(ShellCommands, DisarmedResetSaysNeedsArm) {
  arm();
  run("disarm");
  EXPECT_EQ(run("reset"), "error: 'reset' needs 'arm' first (try 'help')\n");
  EXPECT_EQ(backend.resets, 0);
}

TEST_F(ShellCommands, OverlongLineIsRejectedNotTruncated) {
  const std::string line = "status" + std::string(70, ' ');  // would be 'status' if truncated
  EXPECT_EQ(run(line), "error: line too long (76 bytes, limit 64) (try 'help')\n");
  EXPECT_EQ(backend.describeCalls, 0);
  EXPECT_EQ(run("status" + std::string(58, ' ')).rfind("mimeticd ", 0), 0U);  // 64: accepted
}

TEST(ShellConfigChecks, RejectsZeroLineLimit) {
  FakeBackend b;
  ShellConfig c;
  c.maxLineLength = 0;
  EXPECT_THROW(Shell(b, c), std::invalid_argument);
}

TEST(ShellConfigChecks, RejectsNonPositiveArmDuration) {
  FakeBackend b;
  ShellConfig c;
  c.armDuration = 0s;
  EXPECT_THROW(Shell(b, c), std::invalid_argument);
  c.armDuration = -1s;
  EXPECT_THROW(Shell(b, c), std::invalid_argument);
}

TEST(ShellConfigChecks, RejectsEmptyClock) {
  FakeBackend b;
  EXPECT_THROW(Shell(b, ShellConfig{}, Clock{}), std::invalid_argument);
}

TEST(ShellNames, TopicAndModeNames) {
  EXPECT_EQ(topicName(Topic::Ft), "ft");
  EXPECT_EQ(topicName(Topic::Recognize), "recognize");
  EXPECT_EQ(modeName(Mode::Interaction), "interaction");
  EXPECT_EQ(modeName(Mode::Idle), "idle");
}

}  // namespace
}  // namespace mimetic::firmware::shell
