// The plant's text commands: every command parses, every malformed one gives its one-line
// error; handlePlantCommand against a plant; the control socket round trip.
#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <memory>
#include <thread>

#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/hal/can/inprocess_bus.hpp"
#include "mimetic/plant/control_socket.hpp"
#include "mimetic/plant/plant_command.hpp"
#include "plant_test_support.hpp"

namespace mimetic::plant {
namespace {

using K = PlantCommand::Kind;

TEST(PlantCommandParser, EveryCommandParses) {
  PlantCommand c = parsePlantCommand("fault r_elbow_p 2310");
  EXPECT_EQ(c.kind, K::Fault);
  EXPECT_EQ(c.target, "r_elbow_p");
  EXPECT_EQ(c.code, 0x2310);
  EXPECT_EQ(parsePlantCommand("fault j 0x8130").code, 0x8130);
  EXPECT_EQ(parsePlantCommand("heartbeat stop j").kind, K::HeartbeatStop);
  c = parsePlantCommand("  heartbeat   resume j\n");
  EXPECT_EQ(c.kind, K::HeartbeatResume);
  EXPECT_EQ(c.target, "j");
  c = parsePlantCommand("sdo-abort j 0x6060:00 06090030");
  EXPECT_EQ(c.kind, K::SdoAbort);
  EXPECT_EQ(c.index, 0x6060);
  EXPECT_EQ(c.subIndex, 0);
  EXPECT_EQ(c.abortCode, 0x06090030u);
  c = parsePlantCommand("sdo-abort j 1016:1 0x08000000");
  EXPECT_EQ(c.index, 0x1016);
  EXPECT_EQ(c.subIndex, 1);
  c = parsePlantCommand("saturate right on");
  EXPECT_EQ(c.kind, K::Saturate);
  EXPECT_TRUE(c.on);
  EXPECT_FALSE(parsePlantCommand("saturate right off").on);
  c = parsePlantCommand("ft-status left 8020");
  EXPECT_EQ(c.kind, K::FtStatus);
  EXPECT_EQ(c.code, 0x8020);
  c = parsePlantCommand("wrench right 1 -2.5 3e1 0.1 -0.2 0");
  EXPECT_EQ(c.kind, K::SetWrench);
  EXPECT_EQ(c.wrench, (Wrench{1.0, -2.5, 30.0, 0.1, -0.2, 0.0}));
  c = parsePlantCommand("silence r_wrist on");
  EXPECT_EQ(c.kind, K::Silence);
  EXPECT_EQ(c.target, "r_wrist");
  EXPECT_EQ(parsePlantCommand("status").kind, K::Status);
  EXPECT_EQ(parsePlantCommand("quit\r\n").kind, K::Quit);
}

struct Bad {
  const char* line;
  const char* message;
};

TEST(PlantCommandParser, EveryMalformedCommandHasItsError) {
  const Bad cases[] = {
      {"",
       "empty command (commands: fault, heartbeat, sdo-abort, saturate, ft-status, wrench, "
       "contact, silence, status, quit)"},
      {"contact right 0 0", "contact: expected 'contact WRIST X Y Z RADIUS STIFFNESS' or "},
      {"contact right 0 0 1 0.1 -5", "contact: STIFFNESS must be > 0 N/m"},
      {"contact right 0 0 one 0.1 5", "contact: Z 'one'"},
      {"   \n", "empty command"},
      {"fualt j 1", "unknown command 'fualt' (commands: fault,"},
      {"fault j", "fault: expected 'fault JOINT CODE', got 1 argument"},
      {"fault j 1 2", "fault: expected 'fault JOINT CODE', got 3 arguments"},
      {"fault j xyz", "fault: CODE 'xyz' is not a hexadecimal number"},
      {"fault j 0x", "fault: CODE '0x' is not a hexadecimal number"},
      {"fault j -1", "fault: CODE '-1' is not a hexadecimal number"},
      {"fault j 12345", "fault: CODE '12345' exceeds 0xFFFF"},
      {"fault j 0", "fault: CODE 0 means 'no error'"},
      {"heartbeat j", "heartbeat: expected 'heartbeat stop|resume JOINT', got 1 argument"},
      {"heartbeat pause j", "heartbeat: expected 'stop' or 'resume', got 'pause'"},
      {"sdo-abort j 6060 06090030", "sdo-abort: INDEX:SUB '6060' has no ':SUB'"},
      {"sdo-abort j 6060:00", "sdo-abort: expected 'sdo-abort JOINT INDEX:SUB CODE', got 2"},
      {"sdo-abort j :00 1", "sdo-abort: INDEX '' is not a hexadecimal number"},
      {"sdo-abort j 10000:00 1", "sdo-abort: INDEX '10000' exceeds 0xFFFF"},
      {"sdo-abort j 6060:100 1", "sdo-abort: SUB '100' exceeds 0xFF"},
      {"sdo-abort j 6060:0g 1", "sdo-abort: SUB '0g' is not a hexadecimal number"},
      {"sdo-abort j 6060:00 123456789", "sdo-abort: CODE '123456789' exceeds 0xFFFFFFFF"},
      {"sdo-abort j 6060:00 0", "sdo-abort: CODE 0 is not an abort code"},
      {"saturate right", "saturate: expected 'saturate WRIST on|off', got 1 argument"},
      {"saturate right yes", "saturate: expected 'on' or 'off', got 'yes'"},
      {"ft-status right", "ft-status: expected 'ft-status WRIST WORD', got 1 argument"},
      {"ft-status right 1ffff", "ft-status: WORD '1ffff' exceeds 0xFFFF"},
      {"wrench right 1 2 3", "wrench: expected 'wrench WRIST FX FY FZ TX TY TZ', got 4"},
      {"wrench right 1 2 x 0 0 0", "wrench: FZ 'x' is not a number"},
      {"wrench right 1 2 3 0 0 1N", "wrench: TZ '1N' is not a number"},
      {"wrench right inf 2 3 0 0 0", "wrench: FX 'inf' is not finite"},
      {"wrench right 1 2 3 nan 0 0", "wrench: TX 'nan' is not finite"},
      {"silence bus", "silence: expected 'silence BUS on|off', got 1 argument"},
      {"silence bus maybe", "silence: expected 'on' or 'off', got 'maybe'"},
      {"status now", "status: expected 'status', got 1 argument"},
      {"quit 1", "quit: expected 'quit', got 1 argument"},
  };
  for (const Bad& b : cases) {
    try {
      parsePlantCommand(b.line);
      ADD_FAILURE() << "'" << b.line << "' parsed";
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(b.message, 0), 0u) << "'" << b.line << "': " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    }
  }
}

class PlantCommandTest : public ::testing::Test {
 protected:
  hal::bus::CanConfig config = hal::bus::loadCanConfigString(test::kSmallPlan, "plan.yaml");
  hal::can::InProcessBus arm{"arm"};
  hal::can::InProcessBus leg{"leg"};
  Plant plant{config, [this](const hal::bus::BusSpec& spec) {
                return std::make_unique<hal::can::InProcessChannel>(
                    spec.name == "arm" ? arm : leg, hal::can::InProcessEndpointConfig{});
              }};
};

TEST_F(PlantCommandTest, HandleAppliesOrReportsTheError) {
  bool quit = false;
  EXPECT_EQ(handlePlantCommand(plant, "fault elbow 2310", quit), "ok");
  EXPECT_EQ(plant.drive("elbow").lastEmcyCode(), 0x2310);
  EXPECT_EQ(handlePlantCommand(plant, "heartbeat stop knee", quit), "ok");
  EXPECT_TRUE(plant.drive("knee").heartbeatStopped());
  EXPECT_EQ(handlePlantCommand(plant, "heartbeat resume knee", quit), "ok");
  EXPECT_FALSE(plant.drive("knee").heartbeatStopped());
  EXPECT_EQ(handlePlantCommand(plant, "sdo-abort wrist 6060:00 06090030", quit), "ok");
  EXPECT_EQ(handlePlantCommand(plant, "saturate right on", quit), "ok");
  EXPECT_TRUE(plant.sensor("right").saturated());
  EXPECT_EQ(handlePlantCommand(plant, "ft-status right 8001", quit), "ok");
  EXPECT_EQ(plant.sensor("right").statusWord(), 0x8001);
  EXPECT_EQ(handlePlantCommand(plant, "wrench right 1 2 3 0.1 0.2 0.3", quit), "ok");
  EXPECT_EQ(plant.sensor("right").wrench()[2], 3.0);
  EXPECT_EQ(handlePlantCommand(plant, "silence leg on", quit), "ok");
  EXPECT_TRUE(plant.busSilent("leg"));
  EXPECT_EQ(handlePlantCommand(plant, "fault nope 2310", quit),
            "error: unknown joint 'nope' (valid: elbow, wrist, knee)");
  EXPECT_EQ(handlePlantCommand(plant, "saturate left on", quit),
            "error: unknown wrist 'left' (valid: right)");
  EXPECT_EQ(handlePlantCommand(plant, "silence torso on", quit),
            "error: unknown bus 'torso' (valid: arm, leg)");
  EXPECT_EQ(handlePlantCommand(plant, "fault elbow", quit),
            "error: fault: expected 'fault JOINT CODE', got 1 argument");
  const std::string status = handlePlantCommand(plant, "status", quit);
  EXPECT_EQ(status.rfind("ok\n", 0), 0u);
  EXPECT_NE(status.find("bus leg (inproc) SILENT"), std::string::npos) << status;
  EXPECT_FALSE(quit);
  EXPECT_EQ(handlePlantCommand(plant, "quit", quit), "ok");
  EXPECT_TRUE(quit);
}

TEST_F(PlantCommandTest, ControlSocketRoundTrip) {
  const std::string path =
      ::testing::TempDir() + "mimetic-plant-test-" + std::to_string(::getpid()) + ".sock";
  bool quit = false;
  {
    ControlSocket socket(path);
    std::string none;
    EXPECT_FALSE(socket.receive(none));  // non-blocking
    // The server side runs in a thread here only because controlRequest waits for the reply.
    std::thread server([&] {
      std::string command;
      for (int served = 0; served < 2;) {
        if (socket.receive(command)) {
          socket.reply(handlePlantCommand(plant, command, quit));
          ++served;
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
      }
    });
    EXPECT_EQ(controlRequest(path, "saturate right on"), "ok");
    EXPECT_EQ(controlRequest(path, "saturate lfet on"),
              "error: unknown wrist 'lfet' (valid: right)");
    server.join();
    EXPECT_TRUE(plant.sensor("right").saturated());
    // A stale socket file is replaced, anything else is refused.
    EXPECT_NO_THROW(ControlSocket{path + ".2"});
  }
  EXPECT_NE(::access(path.c_str(), F_OK), 0) << "the socket file is removed";
  EXPECT_THROW(ControlSocket{::testing::TempDir()}, std::system_error);  // a directory
  EXPECT_THROW(ControlSocket{std::string(200, 'x')}, std::invalid_argument);
  EXPECT_THROW(controlRequest(path, "status", std::chrono::milliseconds(50)), std::system_error);
}

TEST_F(PlantCommandTest, ControlSocketInTheAbstractNamespaceLeavesNoFile) {
  const std::string name = "@mimetic-plant-test-" + std::to_string(::getpid());
  bool quit = false;
  {
    ControlSocket socket(name);
    std::thread server([&] {
      std::string command;
      while (!socket.receive(command)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      socket.reply(handlePlantCommand(plant, command, quit));
    });
    EXPECT_EQ(controlRequest(name, "saturate right on"), "ok");
    server.join();
    EXPECT_NE(::access(name.c_str(), F_OK), 0) << "no file named like the abstract socket";
  }
  // Closed: nobody listens under that name any more.
  EXPECT_THROW(controlRequest(name, "status", std::chrono::milliseconds(50)), std::system_error);
}

}  // namespace
}  // namespace mimetic::plant
