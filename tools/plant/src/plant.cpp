// The plant: the devices of a bus configuration on one channel per bus.
#include "mimetic/plant/plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <span>
#include <stdexcept>
#include <system_error>

#include "mimetic/hal/canopen/cia402.hpp"
#include "mimetic/plant/hand_contact.hpp"

namespace mimetic::plant {

namespace {

// The 0x60C2 value/exponent pair closest to `periodS`: the largest exponent (coarsest unit,
// from ms down to us) that represents it exactly with a value of 1..255.
void interpolationPeriod(double periodS, std::uint8_t& value, std::int8_t& exponent) {
  for (int e = -3; e >= -6; --e) {
    const double v = periodS / std::pow(10.0, e);
    if (std::abs(v - std::round(v)) < 1e-6 * v && std::round(v) >= 1.0 && std::round(v) <= 255.0) {
      value = static_cast<std::uint8_t>(std::round(v));
      exponent = static_cast<std::int8_t>(e);
      return;
    }
  }
  throw std::invalid_argument("plant: cycle period " + std::to_string(periodS) +
                              " s has no 0x60C2 representation (1..255 x 10^-3..10^-6 s)");
}

}  // namespace

/// One bus: its channel and the sink its devices send through (muted while silent).
struct Plant::Bus final : FrameSink {
  hal::bus::BusSpec spec;
  std::unique_ptr<hal::can::CanChannel> channel;
  bool silent = false;
  BusCounters counters;
  std::vector<std::size_t> drives;   // indices into drives_
  std::vector<std::size_t> sensors;  // indices into sensors_

  // Frames are collected and sent in batches (flush): one sendmmsg per bus and poll on
  // SocketCAN instead of one send per frame, which matters where system calls are slow
  // (user-mode Linux: ~0.15 ms each).
  static constexpr std::size_t kOutboxFrames = 64;
  std::array<hal::can::CanFrame, kOutboxFrames> outbox{};
  std::size_t queued = 0;

  void emit(const hal::can::CanFrame& frame) noexcept override {
    if (silent) {
      ++counters.dropped;
      return;
    }
    if (queued == outbox.size()) flush();
    outbox[queued++] = frame;
  }
  void flush() noexcept {
    if (queued == 0) return;
    std::error_code ec;
    const std::size_t sent =
        channel->sendBatch(std::span<const hal::can::CanFrame>(outbox.data(), queued), ec);
    counters.sent += sent;
    counters.sendErrors += queued - sent;
    queued = 0;
  }
};

struct Plant::DriveSlot {
  std::string joint;
  std::size_t bus;
  DriveEmulator drive;
};

struct Plant::SensorSlot {
  std::string wrist;
  std::size_t bus;
  FtSensorEmulator sensor;
  Wrench injected{};                   // setSensorWrench: added to the modelled load
  std::optional<ContactBody> contact;  // with a robot: the body this hand may press into
  double depth = 0.0;                  // the palm's last penetration [m]
};

/// With a robot: the joint angles from the drives and the hands' modelled load.
struct Plant::Model {
  const RobotModel& robot;
  HandContact contact;
  Eigen::VectorXd q;                   // indexed like the robot's q; undriven joints at home
  std::vector<int> coordinateOfDrive;  // -1: the drive's joint is not a robot coordinate
};

std::string unknownNameMessage(const std::string& what, const std::string& name,
                               const std::vector<std::string>& valid) {
  std::string text = "unknown " + what + " '" + name + "' (valid: ";
  if (valid.empty()) text += "none configured";
  for (std::size_t i = 0; i < valid.size(); ++i) text += (i == 0 ? "" : ", ") + valid[i];
  return text + ")";
}

Plant::Plant(const hal::bus::CanConfig& config, const ChannelFactory& factory,
             const PlantOptions& options)
    : maxFramesPerPoll_(options.maxFramesPerPoll) {
  if (!factory) throw std::invalid_argument("plant: no channel factory");
  std::uint8_t periodValue = 2;
  std::int8_t periodExponent = -3;
  interpolationPeriod(config.cyclePeriodS, periodValue, periodExponent);
  // Unknown names in the options are errors, not silently ignored settings.
  std::vector<std::string> joints;
  for (const auto& d : config.drives) joints.push_back(d.joint);
  auto checkJoints = [&](const std::map<std::string, double>& m, const char* what) {
    for (const auto& [joint, value] : m) {
      if (std::find(joints.begin(), joints.end(), joint) == joints.end()) {
        throw std::invalid_argument(std::string(what) + ": " +
                                    unknownNameMessage("joint", joint, joints));
      }
      if (!std::isfinite(value)) {
        throw std::invalid_argument(std::string(what) + " of joint '" + joint + "' is not finite");
      }
    }
  };
  checkJoints(options.initialJointRad, "initial angle");
  checkJoints(options.maxVelocityRadPerS, "velocity limit");

  for (const auto& spec : config.buses) {
    auto bus = std::make_unique<Bus>();
    bus->spec = spec;
    bus->channel = factory(spec);
    if (!bus->channel) throw std::invalid_argument("plant: no channel for bus '" + spec.name + "'");
    buses_.push_back(std::move(bus));
  }
  for (const auto& d : config.drives) {
    DriveParams p;
    p.node = d.nodeId;
    p.scale = d.scale;
    p.dynamics = options.dynamics;
    if (const auto it = options.initialJointRad.find(d.joint);
        it != options.initialJointRad.end()) {
      p.initialJointRad = it->second;
    }
    if (const auto it = options.maxVelocityRadPerS.find(d.joint);
        it != options.maxVelocityRadPerS.end()) {
      p.dynamics.maxVelocityRadPerS = it->second;
    }
    p.factoryHeartbeatMs = config.driveHeartbeatMs;
    p.factoryPeriodValue = periodValue;
    p.factoryPeriodIndex = periodExponent;
    const std::size_t bus = busIndex(d.bus);
    try {
      drives_.push_back(std::make_unique<DriveSlot>(DriveSlot{d.joint, bus, DriveEmulator(p)}));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("joint '" + d.joint + "': " + e.what());
    }
    buses_[bus]->drives.push_back(drives_.size() - 1);
  }
  for (const auto& s : config.sensors) {
    FtSensorParams p;
    p.baseId = s.baseId;
    const std::size_t bus = busIndex(s.bus);
    sensors_.push_back(
        std::make_unique<SensorSlot>(SensorSlot{s.wrist, bus, FtSensorEmulator(p), {}, {}, 0.0}));
    buses_[bus]->sensors.push_back(sensors_.size() - 1);
  }
  if (options.robot != nullptr) {
    model_ = std::make_unique<Model>(
        Model{*options.robot, HandContact(*options.robot), options.robot->home, {}});
    if (model_->q.size() != options.robot->nq())
      model_->q = Eigen::VectorXd::Zero(options.robot->nq());
    for (const auto& d : drives_) {
      model_->coordinateOfDrive.push_back(options.robot->coordinateIndex(d->joint));
    }
    for (const auto& s : sensors_) {
      if (s->wrist != "right" && s->wrist != "left") {
        throw std::invalid_argument("sensor wrist '" + s->wrist + "': right or left");
      }
    }
    updateModel();
  }
}

Plant::~Plant() = default;

void Plant::updateModel() noexcept {
  if (!model_) return;
  for (std::size_t d = 0; d < drives_.size(); ++d) {
    const int c = model_->coordinateOfDrive[d];
    if (c >= 0) model_->q[c] = drives_[d]->drive.positionRad();
  }
  for (const auto& s : sensors_) {
    const Side side = s->wrist == "right" ? Side::Right : Side::Left;
    Wrench w = model_->contact.sensorWrench(side, model_->q, s->contact, &s->depth);
    for (std::size_t i = 0; i < w.size(); ++i) w[i] += s->injected[i];
    s->sensor.setWrench(w);
  }
}

void Plant::setContactBody(const std::string& wrist, const std::optional<ContactBody>& body) {
  SensorSlot& slot = *sensors_[sensorIndex(wrist)];
  if (!model_) {
    throw std::invalid_argument("a contact body needs the robot: start mimetic-plant with --robot");
  }
  if (body && (!(body->radius > 0.0) || !(body->stiffness > 0.0) || !body->center.allFinite())) {
    throw std::invalid_argument("contact body: finite centre, radius > 0 m, stiffness > 0 N/m");
  }
  slot.contact = body;
  updateModel();
}

double Plant::contactDepth(const std::string& wrist) const {
  return sensors_[sensorIndex(wrist)]->depth;
}

const Eigen::Vector3d* Plant::palm(const std::string& wrist) const {
  if (!model_) return nullptr;
  return &model_->contact.palm(sensors_[sensorIndex(wrist)]->wrist == "right" ? Side::Right
                                                                              : Side::Left);
}

const Eigen::VectorXd* Plant::jointPositions() const noexcept {
  return model_ ? &model_->q : nullptr;
}

void Plant::poll(std::uint64_t nowNs) noexcept {
  for (std::size_t b = 0; b < buses_.size(); ++b) receiveBus(b, nowNs);
  runTimers(nowNs);
}

void Plant::receiveBus(std::size_t index, std::uint64_t nowNs) noexcept {
  Bus& bus = *buses_[index];
  std::array<hal::can::CanFrame, 64> batch;
  std::size_t taken = 0;
  while (taken < maxFramesPerPoll_) {
    std::error_code ec;
    const std::size_t want = std::min(batch.size(), maxFramesPerPoll_ - taken);
    const std::size_t n = bus.channel->receiveBatch(std::span(batch.data(), want), ec);
    if (ec) ++bus.counters.receiveErrors;
    for (std::size_t i = 0; i < n; ++i) {
      const hal::can::CanFrame& frame = batch[i];
      if (frame.error) {
        ++bus.counters.errorFrames;
        continue;
      }
      ++bus.counters.received;
      for (std::size_t d : bus.drives) drives_[d]->drive.onFrame(frame, nowNs, bus);
      for (std::size_t s : bus.sensors) sensors_[s]->sensor.onFrame(frame, bus);
    }
    taken += n;
    if (n < want || ec) break;
  }
  bus.flush();
}

void Plant::runTimers(std::uint64_t nowNs) noexcept {
  updateModel();  // the sensors feel the hands where the drives have moved them
  for (const auto& busPtr : buses_) {
    Bus& bus = *busPtr;
    for (std::size_t d : bus.drives) drives_[d]->drive.poll(nowNs, bus);
    bus.flush();
  }
}

// -------------------------------------------------------------------------------------------
// lookup

std::size_t Plant::busIndex(const std::string& name) const {
  // The valid names are listed only for the error: a successful lookup allocates nothing.
  for (std::size_t i = 0; i < buses_.size(); ++i) {
    if (buses_[i]->spec.name == name) return i;
  }
  std::vector<std::string> valid;
  for (const auto& e : buses_) valid.push_back(e->spec.name);
  throw std::invalid_argument(unknownNameMessage("bus", name, valid));
}

std::size_t Plant::driveIndex(const std::string& joint) const {
  // The valid names are listed only for the error: a successful lookup allocates nothing.
  for (std::size_t i = 0; i < drives_.size(); ++i) {
    if (drives_[i]->joint == joint) return i;
  }
  std::vector<std::string> valid;
  for (const auto& e : drives_) valid.push_back(e->joint);
  throw std::invalid_argument(unknownNameMessage("joint", joint, valid));
}

std::size_t Plant::sensorIndex(const std::string& wrist) const {
  // The valid names are listed only for the error: a successful lookup allocates nothing.
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    if (sensors_[i]->wrist == wrist) return i;
  }
  std::vector<std::string> valid;
  for (const auto& e : sensors_) valid.push_back(e->wrist);
  throw std::invalid_argument(unknownNameMessage("wrist", wrist, valid));
}

DriveEmulator& Plant::drive(const std::string& joint) {
  return drives_[driveIndex(joint)]->drive;
}
const DriveEmulator& Plant::drive(const std::string& joint) const {
  return drives_[driveIndex(joint)]->drive;
}
FtSensorEmulator& Plant::sensor(const std::string& wrist) {
  return sensors_[sensorIndex(wrist)]->sensor;
}
bool Plant::busSilent(const std::string& bus) const {
  return buses_[busIndex(bus)]->silent;
}
const BusCounters& Plant::counters(const std::string& bus) const {
  return buses_[busIndex(bus)]->counters;
}
std::size_t Plant::driveCount() const noexcept {
  return drives_.size();
}
std::size_t Plant::sensorCount() const noexcept {
  return sensors_.size();
}
std::size_t Plant::busCount() const noexcept {
  return buses_.size();
}

// -------------------------------------------------------------------------------------------
// fault injection

void Plant::injectDriveFault(const std::string& joint, std::uint16_t errorCode) {
  if (errorCode == 0) {
    throw std::invalid_argument("fault code 0x0000 means 'no error': give a non-zero EMCY code");
  }
  DriveSlot& slot = *drives_[driveIndex(joint)];
  slot.drive.injectFault(errorCode, *buses_[slot.bus]);
  buses_[slot.bus]->flush();  // the EMCY goes out now, not with the next poll
}

void Plant::setHeartbeatStopped(const std::string& joint, bool stopped) {
  drive(joint).setHeartbeatStopped(stopped);
}

void Plant::injectSdoAbort(const std::string& joint, std::uint16_t index, std::uint8_t subIndex,
                           std::uint32_t code) {
  if (!drive(joint).injectSdoAbort(index, subIndex, code)) {
    throw std::length_error("joint '" + joint + "': " + std::to_string(kMaxSdoAbortInjections) +
                            " SDO aborts already pending");
  }
}

void Plant::setSensorSaturated(const std::string& wrist, bool on) {
  sensor(wrist).setSaturated(on);
}

void Plant::setSensorStatusWord(const std::string& wrist, std::uint16_t word) {
  sensor(wrist).setStatusWord(word);
}

void Plant::setSensorWrench(const std::string& wrist, const Wrench& wrench) {
  for (double v : wrench) {
    if (!std::isfinite(v)) throw std::invalid_argument("wrench components must be finite");
  }
  SensorSlot& slot = *sensors_[sensorIndex(wrist)];
  slot.injected = wrench;
  slot.sensor.setWrench(wrench);
  updateModel();  // with a robot: the injected wrench adds to the modelled load
}

void Plant::setBusSilent(const std::string& bus, bool silent) {
  buses_[busIndex(bus)]->silent = silent;
}

// -------------------------------------------------------------------------------------------
// report

std::string Plant::status() const {
  std::string text;
  char line[256];
  for (const auto& b : buses_) {
    const BusCounters& c = b->counters;
    std::snprintf(
        line, sizeof line,
        "bus %s (%.*s)%s: rx %llu, tx %llu, dropped %llu, tx errors %llu, error frames "
        "%llu\n",
        b->spec.name.c_str(), static_cast<int>(b->channel->name().size()),
        b->channel->name().data(), b->silent ? " SILENT" : "",
        static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.sent),
        static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(c.sendErrors),
        static_cast<unsigned long long>(c.errorFrames));
    text += line;
    for (std::size_t i : b->drives) {
      const DriveSlot& d = *drives_[i];
      std::snprintf(line, sizeof line,
                    "  drive %s node %u: %s, %s (0x%04X), q %.5f rad, target %d, position %d "
                    "counts%s\n",
                    d.joint.c_str(), d.drive.node(), hal::canopen::toString(d.drive.nmtState()),
                    hal::canopen::toString(d.drive.cia402State()), d.drive.statusword(),
                    d.drive.positionRad(), d.drive.targetCounts(), d.drive.positionCounts(),
                    d.drive.heartbeatStopped() ? ", heartbeat stopped" : "");
      text += line;
    }
    for (std::size_t i : b->sensors) {
      const SensorSlot& s = *sensors_[i];
      const Wrench& w = s.sensor.wrench();
      std::snprintf(line, sizeof line,
                    "  F/T %s base %u: wrench %.3f %.3f %.3f N %.4f %.4f %.4f Nm, status 0x%04X%s, "
                    "reads %llu\n",
                    s.wrist.c_str(), s.sensor.baseId(), w[0], w[1], w[2], w[3], w[4], w[5],
                    s.sensor.statusWord(), s.sensor.saturated() ? ", saturated" : "",
                    static_cast<unsigned long long>(s.sensor.readCount()));
      text += line;
    }
  }
  if (!text.empty()) text.pop_back();
  return text;
}

}  // namespace mimetic::plant
