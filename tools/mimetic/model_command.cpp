// `mimetic model check`: what a robot engineer wants to see before trusting a description.
#include <Eigen/Core>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "mimetic/control/kinematics.hpp"
#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/loader/robot_loader.hpp"

namespace mimetic::cli {

namespace {

const char* sideName(std::size_t s) {
  return s == 0 ? "right" : "left";
}

void printModel(const RobotModel& m) {
  KinematicsData data(m);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  forwardKinematics(m, data, Pose::identity(), q);
  computeMarkerPositions(m, data);
  computeCenterOfMass(m, data, false);

  int movable = 0;
  int mimic = 0;
  for (const Link& l : m.links) {
    if (l.jointType == JointType::Fixed) continue;
    ++movable;
    if (m.isMimic(l)) ++mimic;
  }
  std::printf("robot %s (%s)\n", m.name.c_str(), m.sourceFile.c_str());
  std::printf("  links %zu, movable joints %d (%d mimic), coordinates nq = %d, nv = %d\n",
              m.links.size(), movable, mimic, m.nq(), m.nv());
  std::printf("  controlled %zu, upper body (marker control) %zu\n", m.controlled.size(),
              m.upperBody.size());
  std::printf("joint groups:\n");
  for (const JointGroup& g : m.groups) {
    std::printf("  %-12s %2zu DOF:", g.name.c_str(), g.coordinates.size());
    for (int c : g.coordinates)
      std::printf(" %s", m.coordinates[static_cast<std::size_t>(c)].name.c_str());
    std::printf("\n");
  }
  std::printf("mass %.3f kg; COG at zero configuration, base frame: (%.4f, %.4f, %.4f) m\n",
              m.totalMass, data.com.x(), data.com.y(), data.com.z());
  std::printf("markers (%zu), position at zero configuration, base frame [m]:\n", m.markers.size());
  for (std::size_t i = 0; i < m.markers.size(); ++i) {
    const MarkerPoint& mk = m.markers[i];
    const Eigen::Vector3d r = data.markerPosition.col(static_cast<Eigen::Index>(i));
    std::printf("  %2zu %-12s on %-16s k = %6.0f N/m  (%7.4f, %7.4f, %7.4f)\n", i, mk.name.c_str(),
                m.links[static_cast<std::size_t>(mk.link)].name.c_str(), mk.stiffness, r.x(), r.y(),
                r.z());
  }
  std::printf("frames:\n");
  for (std::size_t s = 0; s < 2; ++s) {
    const Hand& h = m.hands[s];
    const Eigen::Vector3d p = data.linkPose[static_cast<std::size_t>(h.link)].p;
    std::printf(
        "  %-5s hand %-12s (%7.4f, %7.4f, %7.4f), F/T sensor %s, %.3f kg beyond it, "
        "wrist marker %s\n",
        sideName(s), m.links[static_cast<std::size_t>(h.link)].name.c_str(), p.x(), p.y(), p.z(),
        m.links[static_cast<std::size_t>(h.sensorLink)].name.c_str(), h.massBeyondSensor,
        m.markers[static_cast<std::size_t>(h.wristMarker)].name.c_str());
  }
  for (std::size_t s = 0; s < 2; ++s) {
    const Leg& leg = m.legs[s];
    const Eigen::Vector3d p = data.linkPose[static_cast<std::size_t>(leg.soleLink)].p;
    std::printf("  %-5s sole %-12s (%7.4f, %7.4f, %7.4f), %zu leg joints\n", sideName(s),
                m.links[static_cast<std::size_t>(leg.soleLink)].name.c_str(), p.x(), p.y(), p.z(),
                leg.coordinates.size());
  }
  std::printf(
      "joint-limit safety distance %.3f rad; simulated inertia: base %.2f kg / %.2f kg m^2\n",
      m.jointLimitSafetyDistance, m.inertia.baseLinear, m.inertia.baseAngular);
}

}  // namespace

void addModelCommand(CLI::App& app) {
  CLI::App* model = app.add_subcommand("model", "Robot descriptions");
  model->require_subcommand(1);
  CLI::App* check = model->add_subcommand("check", "Load, validate and summarize a robot YAML");
  auto file = std::make_shared<std::string>();
  check->add_option("robot", *file, "robot YAML, e.g. config/robots/default.yaml")->required();
  auto can = std::make_shared<std::string>();
  check->add_option("--can", *can,
                    "bus file (e.g. config/can/default.yaml): validate it against the robot and "
                    "print the worst-case load of every bus");
  check->callback([file, can]() {
    const RobotModel robot = loadRobot(*file);
    printModel(robot);
    if (!can->empty()) {
      std::fputs(hal::bus::formatLoadTable(hal::bus::loadCanConfig(*can, &robot)).c_str(), stdout);
    }
  });
}

}  // namespace mimetic::cli
