// Every refusal of a bad robot YAML, one test per branch; each message names the file,
// the key path and what is wrong.
#include <gtest/gtest.h>

#include "expect_error.hpp"
#include "mimetic/loader/robot_loader.hpp"
#include "mini_robot.hpp"
#include "paths.hpp"

namespace mimetic {
namespace {

using test::replaced;

class RobotYaml : public ::testing::Test {
 protected:
  void SetUp() override { test::writeScratch("yaml/mini.urdf", test::miniUrdf()); }
  std::string good() const { return test::miniYaml("mini.urdf"); }
  void expectError(const std::string& yaml, std::initializer_list<const char*> fragments) {
    const std::string path = test::writeScratch("yaml/robot.yaml", yaml);
    test::expectConfigError([&] { loadRobot(path); }, fragments);
  }
};

TEST_F(RobotYaml, GoodFileLoads) {
  const RobotModel m = loadRobot(test::writeScratch("yaml/robot.yaml", good()));
  EXPECT_EQ(m.markers.size(), 5u);
  EXPECT_EQ(m.upperBody.size(), 5u);
  EXPECT_EQ(m.controlled.size(), 17u);
  EXPECT_DOUBLE_EQ(m.inertia.joint[m.coordinateIndex("waist")], 2.0);
  EXPECT_DOUBLE_EQ(m.inertia.joint[m.coordinateIndex("neck")], 0.5);
  EXPECT_EQ(m.hands[0].wristMarker, m.markerIndex("wrist"));
  EXPECT_EQ(m.legs[1].soleLink, m.linkIndex("l_sole"));
}

TEST_F(RobotYaml, SyntaxError) {
  expectError(good() + "  bad: [\n", {"robot.yaml:", "YAML syntax error"});
}

TEST_F(RobotYaml, WrongSchema) {
  expectError(replaced(good(), "mimetic-robot/1", "mimetic-robot/9"),
              {"robot.yaml:1:", "schema", "expected 'mimetic-robot/1'"});
}

TEST_F(RobotYaml, UnknownTopLevelKey) {
  expectError(replaced(good(), "markers:", "marker:"), {"robot.yaml:", "marker", "unknown key"});
}

TEST_F(RobotYaml, MissingRequiredKey) {
  expectError(replaced(good(), "joint_limit_safety_distance_rad: 0.05\n", ""),
              {"robot.yaml", "joint_limit_safety_distance_rad", "missing required key"});
}

TEST_F(RobotYaml, UrdfFileMissing) {
  expectError(replaced(good(), "urdf: mini.urdf", "urdf: nothere.urdf"),
              {"robot.yaml:3:", "urdf", "does not exist"});
}

TEST_F(RobotYaml, BaseLinkNotTheRoot) {
  expectError(replaced(good(), "base_link: base", "base_link: torso"),
              {"base_link", "not the URDF root link 'base'"});
}

TEST_F(RobotYaml, BaseLinkUnknown) {
  expectError(replaced(good(), "base_link: base", "base_link: pelvis"),
              {"base_link", "no link 'pelvis' in mini.urdf"});
}

TEST_F(RobotYaml, GroupWithUnknownJoint) {
  expectError(replaced(good(), "head: [neck]", "head: [nekc]"),
              {"joint_groups.head[0]", "no joint 'nekc' in mini.urdf"});
}

TEST_F(RobotYaml, GroupWithFixedJoint) {
  expectError(replaced(good(), "head: [neck]", "head: [neck, hand_fix]"),
              {"joint_groups.head[1]", "is fixed"});
}

TEST_F(RobotYaml, MimicJointWhereAControlledJointIsExpected) {
  expectError(
      replaced(good(), "right_hand: [grip]", "right_hand: [grip_mimic]"),
      {"joint_groups.right_hand[0]", "<mimic> joint following 'grip'", "list 'grip' instead"});
}

TEST_F(RobotYaml, JointInTwoGroups) {
  expectError(replaced(good(), "head: [neck]", "head: [neck, waist]"),
              {"joint_groups.head[1]", "already in another group"});
}

TEST_F(RobotYaml, ControlledGroupUnknown) {
  expectError(replaced(good(), "controlled_groups: [waist,", "controlled_groups: [wiast,"),
              {"controlled_groups[0]", "no joint group 'wiast'"});
}

TEST_F(RobotYaml, UpperBodyNotControlled) {
  expectError(replaced(good(), "upper_body_groups: [waist, head, right_arm]",
                       "upper_body_groups: [waist, head, right_arm, right_hand]"),
              {"upper_body_groups", "'grip' is upper body but not in controlled_groups"});
}

TEST_F(RobotYaml, LegWithWrongJointCount) {
  expectError(replaced(good(), "left: {group: left_leg,", "left: {group: head,"),
              {"legs.left.group", "a leg needs 6 joints"});
}

TEST_F(RobotYaml, MarkerOnMissingLink) {
  expectError(replaced(good(), "{name: head, link: head,", "{name: head, link: skull,"),
              {"markers[1].link", "no link 'skull' in mini.urdf"});
}

TEST_F(RobotYaml, DuplicateMarker) {
  expectError(replaced(good(), "{name: elbow,", "{name: head,"),
              {"markers[2].name", "duplicate marker 'head'"});
}

TEST_F(RobotYaml, MarkerStiffnessNotPositive) {
  expectError(replaced(good(), "stiffness_N_per_m: 800", "stiffness_N_per_m: -800"),
              {"markers[1].stiffness_N_per_m", "out of range"});
}

TEST_F(RobotYaml, MarkerStiffnessNotANumber) {
  expectError(replaced(good(), "stiffness_N_per_m: 800", "stiffness_N_per_m: stiff"),
              {"markers[1].stiffness_N_per_m", "expected a number"});
}

TEST_F(RobotYaml, MarkerOffsetWrongLength) {
  expectError(replaced(good(), "offset_m: [0.08, 0, 0.1]", "offset_m: [0.08, 0]"),
              {"markers[1].offset_m", "3 numbers"});
}

TEST_F(RobotYaml, MarkerUnknownKey) {
  expectError(replaced(good(), "{name: head, link: head,", "{name: head, lnk: head,"),
              {"markers[1].lnk", "unknown key"});
}

TEST_F(RobotYaml, HandWristMarkerUnknown) {
  expectError(replaced(good(), "wrist_marker: wrist, ft_sensor_link",
                       "wrist_marker: wirst, ft_sensor_link"),
              {"hands.right.wrist_marker", "no marker 'wirst'"});
}

TEST_F(RobotYaml, HandSensorLinkMissing) {
  expectError(replaced(good(), "ft_sensor_link: ft_sensor,", "ft_sensor_link: ft,"),
              {"hands.right.ft_sensor_link", "no link 'ft'"});
}

TEST_F(RobotYaml, HandMassNegative) {
  expectError(replaced(good(), "mass_beyond_sensor_kg: 0.5", "mass_beyond_sensor_kg: -0.5"),
              {"hands.right.mass_beyond_sensor_kg", "out of range"});
}

TEST_F(RobotYaml, SafetyDistanceOutOfRange) {
  expectError(replaced(good(), "joint_limit_safety_distance_rad: 0.05",
                       "joint_limit_safety_distance_rad: 2"),
              {"joint_limit_safety_distance_rad", "out of range"});
}

TEST_F(RobotYaml, SafetyDistanceLeavesNoFreeRange) {
  expectError(replaced(good(), "joint_limit_safety_distance_rad: 0.05",
                       "joint_limit_safety_distance_rad: 0.1"),
              {"joint_limit_safety_distance_rad", "no free range for joint 'extend'"});
}

TEST_F(RobotYaml, InertiaOverrideForUnknownJoint) {
  expectError(replaced(good(), "{waist: 2.0}", "{wast: 2.0}"),
              {"simulated_inertia.joint_overrides_kg_m2.wast", "no movable"});
}

TEST_F(RobotYaml, InertiaNotPositive) {
  expectError(replaced(good(), "base_linear_kg: 20", "base_linear_kg: 0"),
              {"simulated_inertia.base_linear_kg", "out of range"});
}

TEST_F(RobotYaml, HomePostureIsReadAndDefaultsToZero) {
  const RobotModel m = loadRobot(
      test::writeScratch("yaml/robot.yaml", good() + "home_posture_rad: {shoulder: 0.4}\n"));
  EXPECT_DOUBLE_EQ(m.home[m.coordinateIndex("shoulder")], 0.4);
  EXPECT_DOUBLE_EQ(m.home[m.coordinateIndex("neck")], 0.0);
}

TEST_F(RobotYaml, HomePostureOutsideTheLimits) {
  expectError(good() + "home_posture_rad: {neck: 1.2}\n",
              {"home_posture_rad.neck", "out of range [-0.8, 0.8]"});
}

TEST_F(RobotYaml, HomePostureOfUnknownJoint) {
  expectError(good() + "home_posture_rad: {nek: 0.1}\n", {"home_posture_rad.nek", "no movable"});
}

TEST_F(RobotYaml, BandwidthOutOfRange) {
  expectError(
      replaced(good(), "simulated_inertia:\n", "simulated_inertia:\n  bandwidth_rad_s: -5\n"),
      {"simulated_inertia.bandwidth_rad_s", "out of range"});
}

TEST_F(RobotYaml, ImpedanceDefaultsAndOverrides) {
  const RobotModel plain = loadRobot(test::writeScratch("yaml/robot.yaml", good()));
  ASSERT_EQ(plain.impedance.joint.size(), static_cast<std::size_t>(plain.nq()));
  EXPECT_DOUBLE_EQ(plain.impedance.joint[0].stiffness, 100.0);  // JointImpedance defaults
  EXPECT_EQ(plain.impedance.damping, ImpedanceDamping::Local);
  const RobotModel m = loadRobot(test::writeScratch(
      "yaml/robot.yaml",
      good() + "impedance:\n  default: {stiffness_Nm_per_rad: 50, max_torque_Nm: 5}\n"
               "  joints: {shoulder: {inertia_Nm_s2_per_rad: 0.3}}\n  damping: secant\n"
               "  max_deviation_rad: 0.3\n"));
  const JointImpedance& sh =
      m.impedance.joint[static_cast<std::size_t>(m.coordinateIndex("shoulder"))];
  EXPECT_DOUBLE_EQ(sh.stiffness, 50.0);
  EXPECT_DOUBLE_EQ(sh.maxTorque, 5.0);
  EXPECT_DOUBLE_EQ(sh.inertia, 0.3);
  EXPECT_DOUBLE_EQ(m.impedance.joint[static_cast<std::size_t>(m.coordinateIndex("neck"))].inertia,
                   1.0);
  EXPECT_EQ(m.impedance.damping, ImpedanceDamping::Secant);
  EXPECT_DOUBLE_EQ(m.impedance.maxDeviation, 0.3);
}

TEST_F(RobotYaml, ImpedanceUnknownKey) {
  expectError(good() + "impedance:\n  stiffnes: 3\n", {"impedance", "stiffnes", "unknown key"});
}

TEST_F(RobotYaml, ImpedanceUnknownDamping) {
  expectError(good() + "impedance:\n  damping: viscous\n",
              {"impedance.damping", "expected 'local' (eq. 8) or 'secant', got 'viscous'"});
}

TEST_F(RobotYaml, ImpedanceOfUnknownJoint) {
  expectError(good() + "impedance:\n  joints: {elbw: {max_torque_Nm: 3}}\n",
              {"impedance.joints.elbw", "no movable"});
}

TEST_F(RobotYaml, ImpedanceStiffnessOutOfRange) {
  expectError(good() + "impedance:\n  default: {stiffness_Nm_per_rad: -1}\n",
              {"impedance.default.stiffness_Nm_per_rad", "out of range"});
}

TEST_F(RobotYaml, HandMarkersDefaultAndUnknown) {
  const RobotModel m = loadRobot(test::writeScratch("yaml/robot.yaml", good()));
  ASSERT_FALSE(m.hands[0].handMarkers.empty());
  EXPECT_EQ(m.hands[0].handMarkers.front(), m.hands[0].wristMarker);
  expectError(
      replaced(good(), "wrist_marker: wrist,", "wrist_marker: wrist, hand_markers: [wrst],"),
      {"hands.right.hand_markers[0]", "no marker 'wrst'"});
}

TEST_F(RobotYaml, DataPathResolvesThroughEnvironment) {
  const std::string urdf = test::writeScratch("data/robots/m.urdf", test::miniUrdf());
  setenv("MIMETIC_DATA_DIR",
         (urdf.substr(0, urdf.size() - std::string("robots/m.urdf").size())).c_str(), 1);
  const RobotModel m = loadRobot(test::writeScratch(
      "yaml/robot.yaml", replaced(good(), "urdf: mini.urdf", "urdf: \"@data/robots/m.urdf\"")));
  unsetenv("MIMETIC_DATA_DIR");
  EXPECT_EQ(m.urdfFile, urdf);
}

}  // namespace
}  // namespace mimetic
