// The plant on in-process buses: devices answer on their own bus only, bus silence, the
// injection API, the lookups and their messages, the options.
#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/hal/can/inprocess_bus.hpp"
#include "mimetic/hal/canopen/emcy.hpp"
#include "mimetic/hal/canopen/sdo.hpp"
#include "mimetic/hal/ft/netcanoem.hpp"
#include "mimetic/plant/plant.hpp"
#include "plant_test_support.hpp"

namespace mimetic::plant {
namespace {

using namespace hal::canopen;
using hal::can::CanFrame;
using hal::can::InProcessBus;
using hal::can::InProcessChannel;
using hal::can::InProcessEndpointConfig;

constexpr std::uint64_t kMs = 1'000'000;

class PlantTest : public ::testing::Test {
 protected:
  hal::bus::CanConfig config = hal::bus::loadCanConfigString(test::kSmallPlan, "plan.yaml");
  std::map<std::string, std::unique_ptr<InProcessBus>> buses;
  std::map<std::string, std::unique_ptr<InProcessChannel>> masters;
  std::unique_ptr<Plant> plant;
  std::uint64_t now = 5'000 * kMs;

  void SetUp() override { build({}); }
  void build(const PlantOptions& options) {
    plant.reset();
    masters.clear();
    buses.clear();
    for (const auto& b : config.buses) {
      buses[b.name] = std::make_unique<InProcessBus>(b.name);
      InProcessEndpointConfig c;
      c.name = "master@" + b.name;
      masters[b.name] = std::make_unique<InProcessChannel>(*buses[b.name], c);
    }
    plant = std::make_unique<Plant>(
        config,
        [this](const hal::bus::BusSpec& spec) {
          InProcessEndpointConfig c;
          c.name = spec.interface;
          return std::make_unique<InProcessChannel>(*buses.at(spec.name), c);
        },
        options);
  }
  std::vector<CanFrame> drain(const std::string& bus) {
    std::vector<CanFrame> frames;
    CanFrame f;
    while (masters.at(bus)->receive(f)) frames.push_back(f);
    return frames;
  }
  /// The master sends `frame` on `bus`; the plant polls; returns what came back.
  std::vector<CanFrame> exchange(const std::string& bus, const CanFrame& frame) {
    drain(bus);
    masters.at(bus)->send(frame);
    plant->poll(now);
    return drain(bus);
  }
};

TEST_F(PlantTest, BuildsEveryDeviceOfThePlan) {
  EXPECT_EQ(plant->busCount(), 2u);
  EXPECT_EQ(plant->driveCount(), 3u);
  EXPECT_EQ(plant->sensorCount(), 1u);
  EXPECT_EQ(plant->drive("wrist").node(), 2);
  EXPECT_EQ(plant->drive("wrist").params().scale.direction, -1);
  EXPECT_EQ(plant->sensor("right").baseId(), 5);
}

TEST_F(PlantTest, EveryDriveBootsOnItsOwnBus) {
  plant->poll(now);
  const auto arm = drain("arm");
  const auto leg = drain("leg");
  ASSERT_EQ(arm.size(), 2u);
  EXPECT_EQ(arm[0].id, 0x701u);
  EXPECT_EQ(arm[1].id, 0x702u);
  ASSERT_EQ(leg.size(), 1u);
  EXPECT_EQ(leg[0].id, 0x701u);
  // A broadcast reset on one bus resets that bus's drives only.
  const auto replies = exchange("leg", nmtFrame(NmtCommand::ResetCommunication, 0));
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].id, 0x701u);
  EXPECT_TRUE(drain("arm").empty());
}

TEST_F(PlantTest, FactoryObjectsComeFromTheConfiguration) {
  plant->poll(now);
  SdoResponse r;
  auto read = [&](const std::string& bus, std::uint8_t node, std::uint16_t index,
                  std::uint8_t sub) {
    const auto replies = exchange(bus, sdoUploadRequest(node, index, sub));
    EXPECT_EQ(replies.size(), 1u);
    EXPECT_EQ(decodeSdoResponse(replies.at(0), node, r), FrameStatus::Ok);
    return r.value;
  };
  EXPECT_EQ(read("arm", 2, 0x1017, 0), 100u);  // drive_heartbeat_ms
  EXPECT_EQ(read("arm", 2, 0x60C2, 1), 2u);    // cycle_period_s 0.002
  EXPECT_EQ(read("arm", 2, 0x60C2, 2), 0xFDu);
  EXPECT_EQ(read("leg", 1, 0x6076, 0), 1270u);
}

TEST_F(PlantTest, InitialAnglesAndVelocityLimitsByJoint) {
  PlantOptions o;
  o.initialJointRad["knee"] = 0.7;
  o.initialJointRad["wrist"] = -0.2;
  o.maxVelocityRadPerS["knee"] = 3.0;
  build(o);
  EXPECT_NEAR(plant->drive("knee").positionRad(), 0.7, 1e-6);
  EXPECT_NEAR(plant->drive("wrist").positionRad(), -0.2, 1e-6);
  EXPECT_GT(plant->drive("wrist").positionCounts(), 0);  // direction -1: -0.2 rad is + counts
  EXPECT_EQ(plant->drive("elbow").positionCounts(), 0);
  EXPECT_EQ(plant->drive("knee").params().dynamics.maxVelocityRadPerS, 3.0);
  o.initialJointRad["ankle"] = 0.1;
  try {
    build(o);
    FAIL() << "an unknown joint in the options must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown joint 'ankle' (valid: elbow, wrist, knee)"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(PlantTest, SensorAnswersThroughThePlant) {
  plant->poll(now);  // the boot-ups
  plant->setSensorWrench("right", {1.0, 2.0, 3.0, 0.1, 0.2, 0.3});
  const auto replies = exchange("leg", hal::ft::readSgRequest(5));
  ASSERT_EQ(replies.size(), 2u);
  std::uint16_t status = 1;
  hal::ft::Gauges g{};
  EXPECT_EQ(hal::ft::decodeSgFirst(replies[0], 5, status, g), FrameStatus::Ok);
  EXPECT_EQ(status, 0);
  EXPECT_EQ(hal::ft::decodeSgSecond(replies[1], 5, g), FrameStatus::Ok);
  EXPECT_EQ(g, plant->sensor("right").gauges());
  EXPECT_TRUE(exchange("arm", hal::ft::readSgRequest(5)).empty());  // not on that bus
}

TEST_F(PlantTest, SilencedBusSendsNothingButItsDevicesKeepTheirState) {
  plant->poll(now);
  drain("arm");
  plant->setBusSilent("arm", true);
  EXPECT_TRUE(plant->busSilent("arm"));
  EXPECT_TRUE(exchange("arm", sdoUploadRequest(1, 0x1000, 0)).empty());
  EXPECT_TRUE(exchange("arm", nmtFrame(NmtCommand::Start, 0)).empty());
  EXPECT_EQ(plant->drive("elbow").nmtState(), NmtState::Operational);  // still listening
  EXPECT_EQ(plant->counters("arm").dropped, 1u);                       // the SDO answer
  now += 200 * kMs;
  plant->poll(now);
  EXPECT_TRUE(drain("arm").empty());  // heartbeats dropped too
  EXPECT_EQ(plant->counters("arm").dropped, 3u);
  // The other bus is unaffected.
  EXPECT_EQ(exchange("leg", sdoUploadRequest(1, 0x1000, 0)).size(), 1u);
  plant->setBusSilent("arm", false);
  EXPECT_EQ(exchange("arm", sdoUploadRequest(1, 0x1000, 0)).size(), 1u);
  EXPECT_EQ(plant->counters("arm").received, 3u);  // SDO, NMT, SDO
}

TEST_F(PlantTest, InjectionsReachTheDevices) {
  plant->poll(now);
  drain("arm");
  plant->injectDriveFault("wrist", 0x4310);
  const auto frames = drain("arm");
  ASSERT_EQ(frames.size(), 1u);
  Emergency e;
  ASSERT_EQ(decodeEmcy(frames[0], e), FrameStatus::Ok);
  EXPECT_EQ(e.node, 2);
  EXPECT_EQ(e.errorCode, 0x4310);
  EXPECT_EQ(plant->drive("wrist").cia402State(), Cia402State::Fault);
  EXPECT_THROW(plant->injectDriveFault("wrist", 0), std::invalid_argument);

  plant->injectSdoAbort("elbow", 0x6060, 0, 0x06060000);
  const auto replies = exchange("arm", sdoDownloadRequest(1, 0x6060, 0, 8, 1));
  ASSERT_EQ(replies.size(), 1u);
  SdoResponse r;
  ASSERT_EQ(decodeSdoResponse(replies[0], 1, r), FrameStatus::Ok);
  EXPECT_EQ(r.kind, SdoResponseKind::Abort);
  EXPECT_EQ(r.abortCode, 0x06060000u);

  plant->setHeartbeatStopped("knee", true);
  EXPECT_TRUE(plant->drive("knee").heartbeatStopped());
  plant->setSensorSaturated("right", true);
  EXPECT_TRUE(plant->sensor("right").saturated());
  plant->setSensorStatusWord("right", 0x8001);
  EXPECT_EQ(plant->sensor("right").statusWord(), 0x8001);
  EXPECT_THROW(plant->setSensorWrench("right", {1.0, NAN, 0, 0, 0, 0}), std::invalid_argument);
  for (std::size_t i = 0; i < kMaxSdoAbortInjections; ++i) {
    plant->injectSdoAbort("knee", 0x1000, 0, 0x08000000);
  }
  EXPECT_THROW(plant->injectSdoAbort("knee", 0x1000, 0, 0x08000000), std::length_error);
}

TEST_F(PlantTest, UnknownNamesAreNamedWithTheValidOnes) {
  auto messageOf = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(messageOf([&] { plant->drive("shoulder"); }),
            "unknown joint 'shoulder' (valid: elbow, wrist, knee)");
  EXPECT_EQ(messageOf([&] { plant->sensor("left"); }), "unknown wrist 'left' (valid: right)");
  EXPECT_EQ(messageOf([&] { plant->setBusSilent("head", true); }),
            "unknown bus 'head' (valid: arm, leg)");
  EXPECT_EQ(messageOf([&] { plant->injectDriveFault("x", 0x1000); }),
            "unknown joint 'x' (valid: elbow, wrist, knee)");
}

TEST_F(PlantTest, StatusReportNamesEveryDevice) {
  plant->poll(now);
  const std::string s = plant->status();
  for (const char* word :
       {"bus arm (vcan0)", "bus leg (vcan1)", "drive elbow node 1", "drive wrist node 2",
        "drive knee node 1", "pre-operational", "Switch on disabled", "F/T right base 5"}) {
    EXPECT_NE(s.find(word), std::string::npos) << word << " in\n" << s;
  }
}

TEST_F(PlantTest, ErrorFramesAreCountedAndIgnored) {
  CanFrame err;
  err.error = true;
  err.id = 0x40;  // bus-off class
  err.length = 8;
  buses.at("arm")->inject(err);
  plant->poll(now);
  EXPECT_EQ(plant->counters("arm").errorFrames, 1u);
  EXPECT_EQ(plant->counters("arm").received, 0u);
}

}  // namespace
}  // namespace mimetic::plant
