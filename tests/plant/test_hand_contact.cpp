// The plant's wrist-sensor model with the default robot: the hand's weight beyond the sensor,
// and a contact sphere the palm presses into, seen in the sensor frame; the `contact` command.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "mimetic/control/kinematics.hpp"
#include "mimetic/hal/can/inprocess_bus.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "mimetic/plant/plant.hpp"
#include "mimetic/plant/plant_command.hpp"
#include "paths.hpp"

namespace mimetic::plant {
namespace {

struct RobotPlant {
  RobotModel robot = loadRobot(mimetic::test::source("config/robots/default.yaml"));
  hal::bus::CanConfig config =
      hal::bus::loadCanConfig(mimetic::test::source("config/can/default.yaml"), &robot);
  std::vector<std::unique_ptr<hal::can::InProcessBus>> buses;
  std::unique_ptr<Plant> plant;

  explicit RobotPlant(bool withRobot = true) {
    PlantOptions options;
    options.robot = withRobot ? &robot : nullptr;
    plant = std::make_unique<Plant>(
        config,
        [&](const hal::bus::BusSpec& b) -> std::unique_ptr<hal::can::CanChannel> {
          buses.push_back(std::make_unique<hal::can::InProcessBus>(b.name));
          return std::make_unique<hal::can::InProcessChannel>(*buses.back(),
                                                              hal::can::InProcessEndpointConfig{});
        },
        options);
  }
  Eigen::Vector3d force() const {
    const Wrench& w = plant->sensor("right").wrench();
    return {w[0], w[1], w[2]};
  }
  // The right sensor frame's rotation, from the robot's kinematics at the plant's joints (all
  // drives start at 0; undriven joints at home).
  Eigen::Matrix3d sensorRotation() const {
    KinematicsData data(robot);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.nq());
    forwardKinematics(robot, data, Pose(), q);
    return data.linkPose[static_cast<std::size_t>(robot.hands[0].sensorLink)].R;
  }
};

TEST(HandContact, WithoutContactTheSensorFeelsTheHandsWeight) {
  RobotPlant rp;
  const Hand& hand = rp.robot.hands[0];
  ASSERT_GT(hand.massBeyondSensor, 0.0);
  const Eigen::Vector3d f = rp.force();
  EXPECT_NEAR(f.norm(), hand.massBeyondSensor * 9.81, 1e-9);
  // Straight down in the base frame, whatever the sensor's orientation.
  const Eigen::Vector3d fWorld = rp.sensorRotation() * f;
  EXPECT_NEAR(fWorld.z(), -hand.massBeyondSensor * 9.81, 1e-9);
  EXPECT_NEAR(fWorld.head<2>().norm(), 0.0, 1e-9);
  // The torque is the weight's moment about the sensor origin: cog x F.
  const Wrench& w = rp.plant->sensor("right").wrench();
  const Eigen::Vector3d t(w[3], w[4], w[5]);
  EXPECT_LT((t - hand.cogBeyondSensor.cross(f)).norm(), 1e-9);
}

TEST(HandContact, APalmPressedIntoASphereFeelsTheSpringForceAlongTheNormal) {
  RobotPlant rp;
  const Eigen::Vector3d weight = rp.force();
  const Eigen::Vector3d palm = *rp.plant->palm("right");
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, -0.2, 0.9).normalized();
  ContactBody body;
  body.radius = 0.05;
  body.stiffness = 2000.0;
  body.center = palm - normal * (body.radius - 0.01);  // the palm 1 cm inside
  rp.plant->setContactBody("right", body);
  EXPECT_NEAR(rp.plant->contactDepth("right"), 0.01, 1e-12);
  const Eigen::Vector3d contactWorld = rp.sensorRotation() * (rp.force() - weight);
  EXPECT_LT((contactWorld - 2000.0 * 0.01 * normal).norm(), 1e-9);
  // Out of reach: only the weight again.
  body.center = palm + Eigen::Vector3d(0.0, 0.0, 0.5);
  rp.plant->setContactBody("right", body);
  EXPECT_EQ(rp.plant->contactDepth("right"), 0.0);
  EXPECT_LT((rp.force() - weight).norm(), 1e-12);
  // An injected wrench adds to the model.
  rp.plant->setSensorWrench("right", {1, 2, 3, 0, 0, 0});
  EXPECT_LT((rp.force() - weight - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(HandContact, TheContactCommandNeedsTheRobotAndValidNumbers) {
  RobotPlant rp;
  bool quit = false;
  const Eigen::Vector3d palm = *rp.plant->palm("left");
  const std::string line = "contact left " + std::to_string(palm.x()) + " " +
                           std::to_string(palm.y()) + " " + std::to_string(palm.z()) + " 0.05 1000";
  EXPECT_EQ(handlePlantCommand(*rp.plant, line, quit), "ok");
  EXPECT_NEAR(rp.plant->contactDepth("left"), 0.05, 1e-6);
  EXPECT_EQ(handlePlantCommand(*rp.plant, "contact left off", quit), "ok");
  EXPECT_EQ(rp.plant->contactDepth("left"), 0.0);
  EXPECT_EQ(handlePlantCommand(*rp.plant, "contact left 0 0 1 -0.1 1000", quit),
            "error: contact: RADIUS must be > 0 m");
  EXPECT_EQ(handlePlantCommand(*rp.plant, "contact left 0 0 1 0.1", quit)
                .rfind("error: contact: "
                       "expected",
                       0),
            0u);
  EXPECT_EQ(handlePlantCommand(*rp.plant, "contact middle off", quit)
                .rfind("error: unknown "
                       "wrist 'middle'",
                       0),
            0u);
  RobotPlant bare(/*withRobot=*/false);
  EXPECT_EQ(handlePlantCommand(*bare.plant, "contact left off", quit),
            "error: a contact body needs the robot: start mimetic-plant with --robot");
}

}  // namespace
}  // namespace mimetic::plant
