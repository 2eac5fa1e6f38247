// Robot YAML (config/robots/README.md) + URDF → RobotModel.
#include "mimetic/loader/robot_loader.hpp"

#include <cstdlib>
#include <filesystem>
#include <set>

#include "mimetic/loader/yaml_node.hpp"

#ifndef MIMETIC_DEFAULT_DATA_DIR
#define MIMETIC_DEFAULT_DATA_DIR "../shared/data"
#endif

namespace mimetic {

namespace fs = std::filesystem;

std::string sharedDataDir() {
  if (const char* env = std::getenv("MIMETIC_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return MIMETIC_DEFAULT_DATA_DIR;
}

namespace {

constexpr const char* kSchema = "mimetic-robot/1";

std::string resolvePath(const std::string& yamlPath, const std::string& path) {
  constexpr std::string_view kData = "@data/";
  if (path.rfind(kData, 0) == 0)
    return (fs::path(sharedDataDir()) / path.substr(kData.size())).string();
  if (fs::path(path).is_absolute()) return path;
  return (fs::path(yamlPath).parent_path() / path).lexically_normal().string();
}

// Resolves a joint name listed in a group to its coordinate, refusing what cannot be one.
int controlledCoordinate(const RobotModel& model, const YamlNode& node, const std::string& urdf) {
  const std::string joint = node.asString();
  for (const Link& link : model.links) {
    if (link.jointName != joint) continue;
    if (link.jointType == JointType::Fixed) {
      node.fail("joint '" + joint + "' is fixed in " + urdf + "; groups list movable joints");
    }
    const Coordinate& master = model.coordinates[static_cast<std::size_t>(link.coordinate)];
    if (model.isMimic(link)) {
      node.fail("joint '" + joint + "' is a <mimic> joint following '" + master.name +
                "' and cannot be controlled on its own; list '" + master.name + "' instead");
    }
    return link.coordinate;
  }
  node.fail("no joint '" + joint + "' in " + urdf);
}

int requireLink(const RobotModel& model, const YamlNode& node, const std::string& urdf) {
  const std::string name = node.asString();
  const int index = model.linkIndex(name);
  if (index < 0) node.fail("no link '" + name + "' in " + urdf);
  return index;
}

void readGroups(const YamlNode& root, RobotModel& model, const std::string& urdf) {
  const YamlNode groups = root.at("joint_groups");
  std::set<int> used;
  for (const std::string& groupName : groups.keys()) {
    const YamlNode list = groups.at(groupName);
    JointGroup group{groupName, {}};
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YamlNode item = list.at(i);
      const int c = controlledCoordinate(model, item, urdf);
      if (!used.insert(c).second) {
        item.fail("joint '" + item.asString() + "' is already in another group (or listed twice)");
      }
      group.coordinates.push_back(c);
    }
    model.groups.push_back(std::move(group));
  }
}

std::vector<int> readGroupUnion(const YamlNode& node, const RobotModel& model) {
  std::vector<int> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YamlNode item = node.at(i);
    const JointGroup* g = model.group(item.asString());
    if (g == nullptr) item.fail("no joint group '" + item.asString() + "' in joint_groups");
    out.insert(out.end(), g->coordinates.begin(), g->coordinates.end());
  }
  std::sort(out.begin(), out.end());
  if (std::adjacent_find(out.begin(), out.end()) != out.end()) node.fail("a group is listed twice");
  return out;
}

void readLegs(const YamlNode& root, RobotModel& model, const std::string& urdf) {
  const YamlNode legs = root.at("legs");
  legs.expectOnly({"right", "left"});
  const char* sides[2] = {"right", "left"};
  for (int s = 0; s < 2; ++s) {
    const YamlNode leg = legs.at(sides[s]);
    leg.expectOnly({"group", "sole_link"});
    const JointGroup* g = model.group(leg.at("group").asString());
    if (g == nullptr) leg.at("group").fail("no joint group '" + leg.at("group").asString() + "'");
    if (g->coordinates.size() != 6) {
      leg.at("group").fail("a leg needs 6 joints (hip to ankle), group '" + g->name + "' has " +
                           std::to_string(g->coordinates.size()));
    }
    model.legs[static_cast<std::size_t>(s)].coordinates = g->coordinates;
    model.legs[static_cast<std::size_t>(s)].soleLink =
        requireLink(model, leg.at("sole_link"), urdf);
  }
}

void readMarkers(const YamlNode& root, RobotModel& model, const std::string& urdf) {
  const YamlNode markers = root.at("markers");
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const YamlNode m = markers.at(i);
    m.expectOnly({"name", "link", "offset_m", "stiffness_N_per_m"});
    MarkerPoint point;
    point.name = m.at("name").asString();
    if (model.markerIndex(point.name) >= 0)
      m.at("name").fail("duplicate marker '" + point.name + "'");
    point.link = requireLink(model, m.at("link"), urdf);
    point.offset = m.at("offset_m").asVector3();
    point.stiffness = m.at("stiffness_N_per_m").asNumber(1e-6, 1e6);
    model.markers.push_back(point);
  }
  if (model.markers.empty()) markers.fail("at least one marker is needed");
}

void readHands(const YamlNode& root, RobotModel& model, const std::string& urdf) {
  const YamlNode hands = root.at("hands");
  hands.expectOnly({"right", "left"});
  const char* sides[2] = {"right", "left"};
  for (int s = 0; s < 2; ++s) {
    const YamlNode h = hands.at(sides[s]);
    h.expectOnly({"link", "wrist_marker", "ft_sensor_link", "mass_beyond_sensor_kg",
                  "cog_beyond_sensor_m", "hand_markers"});
    Hand& hand = model.hands[static_cast<std::size_t>(s)];
    hand.link = requireLink(model, h.at("link"), urdf);
    hand.sensorLink = requireLink(model, h.at("ft_sensor_link"), urdf);
    const YamlNode wm = h.at("wrist_marker");
    hand.wristMarker = model.markerIndex(wm.asString());
    if (hand.wristMarker < 0) wm.fail("no marker '" + wm.asString() + "' in markers");
    hand.massBeyondSensor = h.at("mass_beyond_sensor_kg").asNumber(0.0, 50.0);
    hand.cogBeyondSensor = h.at("cog_beyond_sensor_m").asVector3();
    // H of sec. 5.2: listed, or by default the wrist marker and every marker on the hand link.
    hand.handMarkers.clear();
    if (h.has("hand_markers")) {
      const YamlNode list = h.at("hand_markers");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string name = list.at(i).asString();
        const int m = model.markerIndex(name);
        if (m < 0) list.at(i).fail("no marker '" + name + "' in markers");
        hand.handMarkers.push_back(m);
      }
      if (hand.handMarkers.empty()) list.fail("at least one hand marker is needed");
    } else {
      hand.handMarkers.push_back(hand.wristMarker);
      for (std::size_t m = 0; m < model.markers.size(); ++m) {
        if (model.markers[m].link == hand.link && static_cast<int>(m) != hand.wristMarker)
          hand.handMarkers.push_back(static_cast<int>(m));
      }
    }
  }
}

// Optional (defaults of ImpedanceConfig and JointImpedance otherwise): the joint impedance of
// sec. 5.1, a default for every joint and overrides by joint name.
void readImpedance(const YamlNode& root, RobotModel& model) {
  ImpedanceConfig& imp = model.impedance;
  imp.joint.assign(static_cast<std::size_t>(model.nq()), JointImpedance{});
  if (!root.has("impedance")) return;
  const YamlNode in = root.at("impedance");
  in.expectOnly({"default", "joints", "damping_ratio", "damping", "max_deviation_rad",
                 "velocity_limit_scale"});
  auto readJoint = [](const YamlNode& node, JointImpedance& j) {
    node.expectOnly({"stiffness_Nm_per_rad", "max_torque_Nm", "inertia_Nm_s2_per_rad"});
    if (node.has("stiffness_Nm_per_rad"))
      j.stiffness = node.at("stiffness_Nm_per_rad").asNumber(1e-3, 1e6);
    if (node.has("max_torque_Nm")) j.maxTorque = node.at("max_torque_Nm").asNumber(1e-3, 1e4);
    if (node.has("inertia_Nm_s2_per_rad"))
      j.inertia = node.at("inertia_Nm_s2_per_rad").asNumber(1e-4, 1e3);
  };
  JointImpedance base;
  if (in.has("default")) readJoint(in.at("default"), base);
  imp.joint.assign(static_cast<std::size_t>(model.nq()), base);
  if (in.has("joints")) {
    const YamlNode joints = in.at("joints");
    for (const std::string& name : joints.keys()) {
      const int c = model.coordinateIndex(name);
      if (c < 0) joints.at(name).fail("no movable, non-mimic joint '" + name + "'");
      readJoint(joints.at(name), imp.joint[static_cast<std::size_t>(c)]);
    }
  }
  if (in.has("damping_ratio")) imp.dampingRatio = in.at("damping_ratio").asNumber(0.0, 10.0);
  if (in.has("damping")) {
    const YamlNode d = in.at("damping");
    const std::string kind = d.asString();
    if (kind == "local") {
      imp.damping = ImpedanceDamping::Local;
    } else if (kind == "secant") {
      imp.damping = ImpedanceDamping::Secant;
    } else {
      d.fail("expected 'local' (eq. 8) or 'secant', got '" + kind + "'");
    }
  }
  if (in.has("max_deviation_rad"))
    imp.maxDeviation = in.at("max_deviation_rad").asNumber(1e-3, 3.2);
  if (in.has("velocity_limit_scale"))
    imp.velocityLimitScale = in.at("velocity_limit_scale").asNumber(1e-3, 1.0);
}

void readInertia(const YamlNode& root, RobotModel& model) {
  const YamlNode in = root.at("simulated_inertia");
  in.expectOnly({"bandwidth_rad_s", "joint_kg_m2", "joint_overrides_kg_m2", "base_linear_kg",
                 "base_angular_kg_m2"});
  if (in.has("bandwidth_rad_s"))
    model.inertia.bandwidth = in.at("bandwidth_rad_s").asNumber(0.0, 200.0);
  model.inertia.joint =
      Eigen::VectorXd::Constant(model.nq(), in.at("joint_kg_m2").asNumber(1e-6, 1e4));
  if (in.has("joint_overrides_kg_m2")) {
    const YamlNode overrides = in.at("joint_overrides_kg_m2");
    for (const std::string& joint : overrides.keys()) {
      const int c = model.coordinateIndex(joint);
      if (c < 0) overrides.at(joint).fail("no movable, non-mimic joint '" + joint + "'");
      model.inertia.joint[c] = overrides.at(joint).asNumber(1e-6, 1e4);
    }
  }
  model.inertia.baseLinear = in.at("base_linear_kg").asNumber(1e-6, 1e5);
  model.inertia.baseAngular = in.at("base_angular_kg_m2").asNumber(1e-6, 1e5);
}

// Optional: joint -> angle; unlisted joints are 0. Each must lie inside its limits.
void readHome(const YamlNode& root, RobotModel& model) {
  model.home = Eigen::VectorXd::Zero(model.nq());
  if (!root.has("home_posture_rad")) return;
  const YamlNode home = root.at("home_posture_rad");
  for (const std::string& joint : home.keys()) {
    const int c = model.coordinateIndex(joint);
    if (c < 0) home.at(joint).fail("no movable, non-mimic joint '" + joint + "'");
    const Coordinate& co = model.coordinates[static_cast<std::size_t>(c)];
    model.home[c] = home.at(joint).asNumber(co.lower, co.upper);
  }
}

void checkSafetyDistance(const YamlNode& node, const RobotModel& model) {
  for (int c : model.upperBody) {
    const Coordinate& coord = model.coordinates[static_cast<std::size_t>(c)];
    if (std::isfinite(coord.lower) &&
        2.0 * model.jointLimitSafetyDistance >= coord.upper - coord.lower) {
      node.fail("safety distance leaves no free range for joint '" + coord.name + "' (range " +
                std::to_string(coord.upper - coord.lower) + " rad)");
    }
  }
}

}  // namespace

RobotModel loadRobot(const std::string& yamlPath) {
  const YamlNode root = YamlNode::loadFile(yamlPath);
  root.expectOnly({"schema", "name", "urdf", "base_link", "joint_groups", "controlled_groups",
                   "upper_body_groups", "legs", "markers", "hands",
                   "joint_limit_safety_distance_rad", "home_posture_rad", "simulated_inertia",
                   "impedance"});
  if (root.at("schema").asString() != kSchema) {
    root.at("schema").fail("expected '" + std::string(kSchema) + "'");
  }
  const YamlNode urdfNode = root.at("urdf");
  const std::string urdfPath = resolvePath(yamlPath, urdfNode.asString());
  if (!fs::exists(urdfPath)) urdfNode.fail("URDF file '" + urdfPath + "' does not exist");
  RobotModel model = loadUrdfFile(urdfPath);
  const std::string urdfName = fs::path(urdfPath).filename().string();
  model.name = root.at("name").asString();
  model.sourceFile = yamlPath;

  const YamlNode base = root.at("base_link");
  const int baseLink = requireLink(model, base, urdfName);
  if (baseLink != 0) {
    base.fail("'" + base.asString() + "' is not the URDF root link '" + model.links[0].name +
              "'; the floating base must be the root");
  }
  readGroups(root, model, urdfName);
  model.controlled = readGroupUnion(root.at("controlled_groups"), model);
  model.upperBody = readGroupUnion(root.at("upper_body_groups"), model);
  for (int c : model.upperBody) {
    if (!std::binary_search(model.controlled.begin(), model.controlled.end(), c)) {
      root.at("upper_body_groups")
          .fail("joint '" + model.coordinates[static_cast<std::size_t>(c)].name +
                "' is upper body but not in controlled_groups");
    }
  }
  readLegs(root, model, urdfName);
  readMarkers(root, model, urdfName);
  readHands(root, model, urdfName);
  const YamlNode delta = root.at("joint_limit_safety_distance_rad");
  model.jointLimitSafetyDistance = delta.asNumber(1e-4, 0.5);
  checkSafetyDistance(delta, model);
  readInertia(root, model);
  readHome(root, model);
  readImpedance(root, model);
  return model;
}

}  // namespace mimetic
