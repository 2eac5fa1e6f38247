// The bus file (config/can/README.md): parsing, validation, worst-case loads.
#include "mimetic/hal/bus/can_config.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "mimetic/hal/bus/bus_load.hpp"
#include "mimetic/hal/canopen/cob_id.hpp"
#include "mimetic/hal/ft/netcanoem.hpp"
#include "mimetic/loader/yaml_node.hpp"

namespace mimetic::hal::bus {

namespace {

constexpr const char* kSchema = "mimetic-can/1";

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%03X", v);
  return b;
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

long long asInteger(const YamlNode& node, long long min, long long max) {
  const double v = node.asNumber(static_cast<double>(min), static_cast<double>(max));
  if (v != std::floor(v)) node.fail("expected an integer, got " + number(v));
  return static_cast<long long>(v);
}

bool asBool(const YamlNode& node) {
  const std::string s = node.asString();
  if (s == "true") return true;
  if (s == "false") return false;
  node.fail("expected true or false, got '" + s + "'");
}

template <typename T>
T optionalInteger(const YamlNode& map, const char* key, long long min, long long max, T def) {
  return map.has(key) ? static_cast<T>(asInteger(map.at(key), min, max)) : def;
}

void readBuses(const YamlNode& list, CanConfig& cfg) {
  if (list.size() == 0) list.fail("at least one bus is needed");
  std::set<std::string> names;
  std::set<std::string> interfaces;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlNode b = list.at(i);
    b.expectOnly({"name", "interface", "bitrate_bps", "fd", "data_bitrate_bps"});
    BusSpec bus;
    bus.name = b.at("name").asString();
    if (!names.insert(bus.name).second) b.at("name").fail("bus '" + bus.name + "' listed twice");
    bus.interface = b.at("interface").asString();
    if (!interfaces.insert(bus.interface).second) {
      b.at("interface").fail("interface '" + bus.interface + "' is used by another bus");
    }
    bus.bitrateBps = static_cast<std::uint32_t>(asInteger(b.at("bitrate_bps"), 10'000, 1'000'000));
    bus.fd = b.has("fd") && asBool(b.at("fd"));
    if (bus.fd) {
      if (!b.has("data_bitrate_bps")) b.fail("an FD bus needs data_bitrate_bps");
      bus.dataBitrateBps =
          static_cast<std::uint32_t>(asInteger(b.at("data_bitrate_bps"), 10'000, 8'000'000));
      if (bus.dataBitrateBps < bus.bitrateBps) {
        b.at("data_bitrate_bps").fail("the data bit rate must not be below bitrate_bps");
      }
    } else if (b.has("data_bitrate_bps")) {
      b.at("data_bitrate_bps").fail("data_bitrate_bps is for FD buses (set fd: true)");
    }
    cfg.buses.push_back(bus);
  }
}

const BusSpec& requireBus(const CanConfig& cfg, const YamlNode& node) {
  const std::string name = node.asString();
  const BusSpec* bus = cfg.findBus(name);
  if (bus == nullptr) {
    std::string known;
    for (const BusSpec& b : cfg.buses) known += (known.empty() ? "" : ", ") + b.name;
    node.fail("no bus '" + name + "' (buses: " + known + ")");
  }
  return *bus;
}

bool isControlled(const RobotModel& robot, const std::string& joint) {
  for (int c : robot.controlled) {
    if (robot.coordinates[static_cast<std::size_t>(c)].name == joint) return true;
  }
  return false;
}

void readDrives(const YamlNode& list, CanConfig& cfg, const RobotModel* robot) {
  std::map<std::string, std::map<unsigned, std::string>> nodesOnBus;
  std::set<std::string> joints;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlNode d = list.at(i);
    d.expectOnly({"joint", "bus", "node_id", "counts_per_rev", "gear_ratio", "direction",
                  "offset_rad", "rated_torque_Nm"});
    DriveSpec drive;
    drive.joint = d.at("joint").asString();
    if (!joints.insert(drive.joint).second) {
      d.at("joint").fail("joint '" + drive.joint + "' already has a drive");
    }
    if (robot != nullptr && !isControlled(*robot, drive.joint)) {
      d.at("joint").fail("no controlled joint '" + drive.joint + "' in robot '" + robot->name +
                         "'");
    }
    drive.bus = requireBus(cfg, d.at("bus")).name;
    drive.nodeId = static_cast<std::uint8_t>(
        asInteger(d.at("node_id"), canopen::kMinNodeId, canopen::kMaxNodeId));
    if (drive.nodeId == cfg.masterNodeId) {
      d.at("node_id").fail("node id " + std::to_string(drive.nodeId) +
                           " is the master's (master.node_id)");
    }
    auto [it, fresh] = nodesOnBus[drive.bus].emplace(drive.nodeId, drive.joint);
    if (!fresh) {
      d.at("node_id").fail("node id " + std::to_string(drive.nodeId) + " is already used on bus '" +
                           drive.bus + "' by joint '" + it->second + "'");
    }
    drive.scale.countsPerRev = d.at("counts_per_rev").asNumber(1.0, 1e9);
    drive.scale.gearRatio = d.at("gear_ratio").asNumber(1e-3, 1e5);
    drive.scale.direction = optionalInteger<int>(d, "direction", -1, 1, 1);
    if (drive.scale.direction == 0) d.at("direction").fail("expected 1 or -1, got 0");
    drive.scale.offsetRad = d.has("offset_rad") ? d.at("offset_rad").asNumber(-100.0, 100.0) : 0.0;
    drive.scale.ratedTorqueNm =
        d.has("rated_torque_Nm") ? d.at("rated_torque_Nm").asNumber(0.0, 1e4) : 0.0;
    cfg.drives.push_back(drive);
  }
  if (robot != nullptr) {
    for (int c : robot->controlled) {
      const std::string& joint = robot->coordinates[static_cast<std::size_t>(c)].name;
      if (joints.count(joint) == 0) {
        list.fail("controlled joint '" + joint + "' of robot '" + robot->name + "' has no drive");
      }
    }
  }
}

// The CANopen identifiers in use on a bus (the connection set this firmware configures).
std::map<std::uint32_t, std::string> canopenIdsOnBus(const CanConfig& cfg, const std::string& bus) {
  using namespace canopen;
  std::map<std::uint32_t, std::string> ids{{kNmtId, "NMT"}, {kSyncId, "SYNC"}};
  for (const DriveSpec& d : cfg.drives) {
    if (d.bus != bus) continue;
    const std::uint8_t n = d.nodeId;
    const std::string who = " of " + d.joint;
    ids.emplace(emcyId(n), "EMCY" + who);
    ids.emplace(tpdoId(1, n), "TPDO1" + who);
    ids.emplace(tpdoId(2, n), "TPDO2" + who);
    ids.emplace(rpdoId(1, n), "RPDO1" + who);
    ids.emplace(sdoTxId(n), "SDO tx" + who);
    ids.emplace(sdoRxId(n), "SDO rx" + who);
    ids.emplace(heartbeatId(n), "heartbeat" + who);
  }
  if (cfg.masterNodeId != 0) ids.emplace(heartbeatId(cfg.masterNodeId), "master heartbeat");
  return ids;
}

void readSensors(const YamlNode& list, CanConfig& cfg) {
  std::set<std::string> wrists;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlNode s = list.at(i);
    s.expectOnly({"wrist", "bus", "base_id", "read_every_cycles"});
    FtSensorSpec sensor;
    sensor.wrist = s.at("wrist").asString();
    if (sensor.wrist != "right" && sensor.wrist != "left") {
      s.at("wrist").fail("expected right or left, got '" + sensor.wrist + "'");
    }
    if (!wrists.insert(sensor.wrist).second) {
      s.at("wrist").fail("the " + sensor.wrist + " wrist already has a sensor");
    }
    sensor.bus = requireBus(cfg, s.at("bus")).name;
    sensor.baseId = static_cast<std::uint8_t>(asInteger(s.at("base_id"), 0, ft::kMaxBaseId));
    sensor.readEveryCycles = optionalInteger<unsigned>(s, "read_every_cycles", 1, 1000, 1u);
    for (const FtSensorSpec& other : cfg.sensors) {
      if (other.bus == sensor.bus && other.baseId == sensor.baseId) {
        s.at("base_id").fail("base id " + std::to_string(sensor.baseId) +
                             " is already used on bus '" + sensor.bus + "' by the " + other.wrist +
                             " sensor");
      }
    }
    cfg.sensors.push_back(sensor);
  }
  // Identifier collisions with the CANopen devices on the same bus (checked after all drives).
  for (std::size_t i = 0; i < cfg.sensors.size(); ++i) {
    const FtSensorSpec& sensor = cfg.sensors[i];
    const auto ids = canopenIdsOnBus(cfg, sensor.bus);
    const std::uint32_t first = static_cast<std::uint32_t>(sensor.baseId) << 4;
    for (std::uint32_t id = first; id < first + 16; ++id) {
      const auto hit = ids.find(id);
      if (hit != ids.end()) {
        list.at(i).at("base_id").fail("base id " + std::to_string(sensor.baseId) +
                                      " uses identifiers " + hex(first) + ".." + hex(first + 15) +
                                      ", which include " + hex(id) + " (" + hit->second +
                                      ") on bus '" + sensor.bus + "'");
      }
    }
  }
}

void readMaster(const YamlNode& m, CanConfig& cfg) {
  m.expectOnly({"node_id", "heartbeat_ms"});
  cfg.masterNodeId = static_cast<std::uint8_t>(asInteger(m.at("node_id"), 0, canopen::kMaxNodeId));
  cfg.masterHeartbeatMs = optionalInteger<std::uint16_t>(m, "heartbeat_ms", 0, 65535, 0);
}

void readTiming(const YamlNode& t, CanConfig& cfg) {
  t.expectOnly(
      {"drive_heartbeat_ms", "heartbeat_timeout_ms", "sdo_timeout_ms", "transition_timeout_ms"});
  cfg.driveHeartbeatMs =
      static_cast<std::uint16_t>(asInteger(t.at("drive_heartbeat_ms"), 1, 65535));
  cfg.consumerTimeoutMs =
      static_cast<std::uint16_t>(asInteger(t.at("heartbeat_timeout_ms"), 1, 65535));
  if (cfg.consumerTimeoutMs <= cfg.driveHeartbeatMs) {
    t.at("heartbeat_timeout_ms")
        .fail("must exceed drive_heartbeat_ms (" + std::to_string(cfg.driveHeartbeatMs) + ")");
  }
  cfg.sdoTimeoutMs = optionalInteger<std::uint32_t>(t, "sdo_timeout_ms", 1, 60'000, 100u);
  cfg.transitionTimeoutMs =
      optionalInteger<std::uint32_t>(t, "transition_timeout_ms", 1, 60'000, 500u);
}

std::string loadProblem(const CanConfig& cfg, const BusSpec& bus, const BusLoad& load) {
  char head[200];
  std::snprintf(head, sizeof head,
                "bus '%s' (%s): worst-case load %.1f %% of the %.1f ms cycle exceeds %.0f %% "
                "(%.1f frames, %.1f us at %u kbit/s); its frames per cycle:",
                bus.name.c_str(), bus.interface.c_str(), 100.0 * load.load, cfg.cyclePeriodS * 1e3,
                100.0 * kMaxBusLoad, load.framesPerCycle, load.busySeconds * 1e6,
                bus.bitrateBps / 1000);
  std::string text = head;
  for (const PlannedFrame& f : load.frames) {
    char line[160];
    std::snprintf(line, sizeof line, " %s %s %u B x%.3g %.1f us;", f.name.c_str(),
                  hex(f.id).c_str(), f.bytes, f.perCycle, f.seconds * 1e6);
    text += line;
  }
  text.pop_back();
  return text + ". Move devices to another bus.";
}

CanConfig parse(const YamlNode& root, const RobotModel* robot) {
  root.expectOnly(
      {"schema", "cycle_period_s", "master", "timing", "buses", "drives", "ft_sensors"});
  if (root.at("schema").asString() != kSchema) {
    root.at("schema").fail(std::string("expected '") + kSchema + "'");
  }
  CanConfig cfg;
  cfg.file = root.file();
  cfg.cyclePeriodS = root.at("cycle_period_s").asNumber(1e-4, 1.0);
  if (root.has("master")) readMaster(root.at("master"), cfg);
  readTiming(root.at("timing"), cfg);
  readBuses(root.at("buses"), cfg);
  readDrives(root.at("drives"), cfg, robot);
  if (root.has("ft_sensors")) readSensors(root.at("ft_sensors"), cfg);
  cfg.loads = computeBusLoads(cfg);
  const YamlNode buses = root.at("buses");
  for (std::size_t i = 0; i < cfg.buses.size(); ++i) {
    if (cfg.loads[i].load > kMaxBusLoad) {
      buses.at(i).fail(loadProblem(cfg, cfg.buses[i], cfg.loads[i]));
    }
  }
  return cfg;
}

}  // namespace

const BusSpec* CanConfig::findBus(const std::string& name) const noexcept {
  for (const BusSpec& b : buses) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

CanConfig loadCanConfig(const std::string& path, const RobotModel* robot) {
  return parse(YamlNode::loadFile(path), robot);
}

CanConfig loadCanConfigString(const std::string& text, const std::string& name,
                              const RobotModel* robot) {
  return parse(YamlNode::loadString(text, name), robot);
}

std::vector<BusLoad> computeBusLoads(const CanConfig& cfg) {
  using namespace canopen;
  std::vector<BusLoad> loads;
  for (const BusSpec& bus : cfg.buses) {
    BusLoad load;
    load.bus = bus.name;
    const auto nominal = static_cast<double>(bus.bitrateBps);
    const auto data = static_cast<double>(bus.fd ? bus.dataBitrateBps : bus.bitrateBps);
    auto add = [&](std::string name, std::uint32_t id, unsigned bytes, bool fd, double perCycle) {
      PlannedFrame f{
          std::move(name), id, bytes, fd, perCycle, frameSeconds(bytes, fd, fd, nominal, data)};
      load.framesPerCycle += perCycle;
      load.busySeconds += perCycle * f.seconds;
      load.frames.push_back(std::move(f));
    };
    const double cycleMs = cfg.cyclePeriodS * 1e3;
    add("SYNC", kSyncId, 0, bus.fd, 1.0);
    for (const DriveSpec& d : cfg.drives) {
      if (d.bus != bus.name) continue;
      ++load.drives;
      add("RPDO1 " + d.joint, rpdoId(1, d.nodeId), 6, bus.fd, 1.0);
      add("TPDO1 " + d.joint, tpdoId(1, d.nodeId), 6, bus.fd, 1.0);
      add("TPDO2 " + d.joint, tpdoId(2, d.nodeId), 6, bus.fd, 1.0);
      add("heartbeat " + d.joint, heartbeatId(d.nodeId), 1, bus.fd, cycleMs / cfg.driveHeartbeatMs);
    }
    if (cfg.masterNodeId != 0 && cfg.masterHeartbeatMs != 0) {
      add("master heartbeat", heartbeatId(cfg.masterNodeId), 1, bus.fd,
          cycleMs / cfg.masterHeartbeatMs);
    }
    for (const FtSensorSpec& s : cfg.sensors) {
      if (s.bus != bus.name) continue;
      ++load.sensors;
      const double rate = 1.0 / s.readEveryCycles;
      add("F/T " + s.wrist + " READ_SG", ft::netCanOemId(s.baseId, ft::Opcode::ReadSg), 0, false,
          rate);
      add("F/T " + s.wrist + " reply 1", ft::netCanOemId(s.baseId, ft::Opcode::ReadSg), 8, false,
          rate);
      add("F/T " + s.wrist + " reply 2", ft::netCanOemId(s.baseId, ft::Opcode::ReadSgSecond), 6,
          false, rate);
    }
    load.load = load.busySeconds / cfg.cyclePeriodS;
    loads.push_back(std::move(load));
  }
  return loads;
}

std::string formatLoadTable(const CanConfig& cfg) {
  std::string out;
  char line[200];
  std::snprintf(line, sizeof line,
                "CAN buses (%s): worst-case load per %.1f ms cycle, limit %.0f %%\n",
                cfg.file.c_str(), cfg.cyclePeriodS * 1e3, 100.0 * kMaxBusLoad);
  out += line;
  std::snprintf(line, sizeof line, "  %-10s %-8s %-18s %6s %7s %7s %9s %7s\n", "bus", "if",
                "bit rate [kbit/s]", "drives", "sensors", "frames", "busy [us]", "load");
  out += line;
  std::size_t drives = 0;
  std::size_t sensors = 0;
  for (std::size_t i = 0; i < cfg.buses.size(); ++i) {
    const BusSpec& b = cfg.buses[i];
    const BusLoad& l = cfg.loads[i];
    char rate[32];
    if (b.fd) {
      std::snprintf(rate, sizeof rate, "%u/%u FD", b.bitrateBps / 1000, b.dataBitrateBps / 1000);
    } else {
      std::snprintf(rate, sizeof rate, "%u", b.bitrateBps / 1000);
    }
    std::snprintf(line, sizeof line, "  %-10s %-8s %-18s %6u %7u %7.2f %9.1f %6.1f %%\n",
                  b.name.c_str(), b.interface.c_str(), rate, l.drives, l.sensors, l.framesPerCycle,
                  l.busySeconds * 1e6, 100.0 * l.load);
    out += line;
    drives += l.drives;
    sensors += l.sensors;
  }
  std::snprintf(line, sizeof line, "  %zu buses, %zu drives, %zu F/T sensors\n", cfg.buses.size(),
                drives, sensors);
  out += line;
  return out;
}

}  // namespace mimetic::hal::bus
