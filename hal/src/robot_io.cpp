#include "mimetic/hal/robot_io.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

#include "mimetic/hal/can/socketcan_channel.hpp"
#include "mimetic/hal/canopen/emcy.hpp"

namespace mimetic::hal {

using canopen::BootError;

ChannelFactory socketCanChannels() {
  return [](const bus::BusSpec& spec) -> std::unique_ptr<can::CanChannel> {
    can::SocketCanConfig c;
    c.interface = spec.interface;
    c.fd = spec.fd;
    c.errorFrames = true;
    return std::make_unique<can::SocketCanChannel>(c);
  };
}

struct RobotIo::Sensor {
  std::size_t spec = 0;  // index into config_.sensors
  std::size_t bus = 0;
  std::uint8_t baseId = 0;
  unsigned readEvery = 1;
  ft::NetCanOemReader reader{0, ft::FtCalibration{}, 0};
  SensorState state;
  bool pending = false;  // a READ_SG is out
};

struct RobotIo::Bus {
  const bus::BusSpec* spec = nullptr;
  std::unique_ptr<can::CanChannel> channel;
  std::unique_ptr<canopen::CspBus> csp;
  std::vector<double> targets;       // this bus's drives, local order (preallocated)
  std::vector<std::size_t> sensors;  // indices into sensors_
  // The receive batch, kept between ticks: a local array of frames would be zeroed (88 bytes
  // each) on every call, 34 KB of stores a tick over 12 buses.
  std::array<can::CanFrame, 32> batch;
  std::uint64_t unrouted = 0;
  std::uint64_t cycles = 0;
};

namespace {

std::uint64_t nsFromMs(std::uint32_t ms) {
  return static_cast<std::uint64_t>(ms) * 1'000'000u;
}

// A frame of a NETCANOEM sensor with this base id (11-bit id = base << 4 | opcode).
bool isSensorFrame(const can::CanFrame& f, std::uint8_t baseId) noexcept {
  return !f.error && !f.extended && f.id <= 0x7FF && (f.id >> 4) == baseId;
}

std::string hex4(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%04X", v);
  return buf;
}

}  // namespace

canopen::BootTiming plantProcessBootTiming() noexcept {
  canopen::BootTiming t;
  t.bootUpTimeoutNs = 10'000'000'000;  // the plant process may still be starting
  t.sdoTimeoutNs = 2'000'000'000;      // user-mode Linux on a loaded host answers late
  t.operationalTimeoutNs = 3'000'000'000;
  return t;
}

RobotIo::RobotIo(const bus::CanConfig& config, const ChannelFactory& channels,
                 const RobotIoOptions& options)
    : config_(config), options_(options) {
  if (options_.boot.sdoTimeoutNs == 0) options_.boot.sdoTimeoutNs = nsFromMs(config_.sdoTimeoutMs);
  if (options_.ftTimeoutNs == 0) {
    options_.ftTimeoutNs = static_cast<std::uint64_t>(config_.cyclePeriodS * 1.5e9);
  }
  canopen::CspBusParams params;
  params.heartbeatTimeoutNs = nsFromMs(config_.consumerTimeoutMs);
  params.transitionTimeoutNs = nsFromMs(config_.transitionTimeoutMs);
  params.staleLimit = options_.staleLimit;
  params.masterNodeId = config_.masterNodeId;
  params.masterHeartbeatPeriodNs = nsFromMs(config_.masterHeartbeatMs);

  driveRefs_.resize(config_.drives.size());
  for (std::size_t b = 0; b < config_.buses.size(); ++b) {
    auto bus = std::make_unique<Bus>();
    bus->spec = &config_.buses[b];
    bus->channel = channels(*bus->spec);
    std::vector<canopen::CspDriveSpec> drives;
    for (std::size_t d = 0; d < config_.drives.size(); ++d) {
      if (config_.drives[d].bus != bus->spec->name) continue;
      driveRefs_[d] = {b, drives.size()};
      drives.push_back({config_.drives[d].nodeId, config_.drives[d].scale});
    }
    bus->targets.assign(drives.size(), 0.0);
    bus->csp = std::make_unique<canopen::CspBus>(*bus->channel, std::move(drives), params);
    buses_.push_back(std::move(bus));
  }
  for (std::size_t s = 0; s < config_.sensors.size(); ++s) {
    const bus::FtSensorSpec& spec = config_.sensors[s];
    auto sensor = std::make_unique<Sensor>();
    sensor->spec = s;
    sensor->baseId = spec.baseId;
    sensor->readEvery = spec.readEveryCycles == 0 ? 1 : spec.readEveryCycles;
    for (std::size_t b = 0; b < config_.buses.size(); ++b) {
      if (config_.buses[b].name == spec.bus) sensor->bus = b;
    }
    buses_[sensor->bus]->sensors.push_back(s);
    sensors_.push_back(std::move(sensor));
  }
}

RobotIo::~RobotIo() = default;

void RobotIo::configure(const canopen::BootClock& clock) {
  std::vector<canopen::BootBus> boot;
  for (const auto& bus : buses_) {
    canopen::BootBus bb;
    bb.channel = bus->channel.get();
    bb.name = "bus '" + bus->spec->name + "' (" + bus->spec->interface + ")";
    for (const bus::DriveSpec& d : config_.drives) {
      if (d.bus == bus->spec->name) bb.nodes.push_back({d.nodeId, "drive " + d.joint});
    }
    if (!bb.nodes.empty()) boot.push_back(std::move(bb));
  }
  canopen::CspDriveSettings settings;
  settings.heartbeatProducerMs = config_.driveHeartbeatMs;
  settings.masterNodeId = config_.masterNodeId;
  settings.heartbeatConsumerMs = config_.masterNodeId != 0 ? config_.consumerTimeoutMs : 0;
  settings.interpolationPeriodMs =
      static_cast<std::uint8_t>(std::lround(config_.cyclePeriodS * 1000.0));
  canopen::bootDrives(boot, settings, options_.boot, clock);
  for (const auto& bus : buses_) bus->csp->armHeartbeatConsumer(clock.now());

  // The sensors' calibration, one request at a time per sensor.
  for (const auto& sensor : sensors_) {
    Bus& bus = *buses_[sensor->bus];
    const bus::FtSensorSpec& spec = config_.sensors[sensor->spec];
    const std::string who = "F/T sensor " + spec.wrist + " (bus '" + bus.spec->name +
                            "', base id " + std::to_string(spec.baseId) + ")";
    ft::CalibrationReader cal(sensor->baseId);
    while (!cal.done()) {
      std::error_code ec;
      if (!bus.channel->send(cal.request(), ec)) {
        throw BootError(who + ": cannot send '" + cal.stepName() + "': " + ec.message());
      }
      const std::uint64_t start = clock.now();
      const unsigned step = cal.step();
      while (!cal.done() && cal.step() == step) {  // a matrix row takes three replies
        can::CanFrame f;
        if (bus.channel->receive(f, ec)) {
          if (isSensorFrame(f, sensor->baseId)) cal.onFrame(f);
          continue;
        }
        if (clock.now() - start > options_.boot.sdoTimeoutNs) {
          throw BootError(who + ": no reply to '" + cal.stepName() + "' within " +
                          std::to_string(options_.boot.sdoTimeoutNs / 1'000'000) +
                          " ms: check its power, base id and bit rate");
        }
        clock.idle();
      }
    }
    sensor->reader = ft::NetCanOemReader(sensor->baseId, cal.calibration(), options_.ftTimeoutNs);
    if (clock.log) {
      clock.log(who + ": calibration read (serial " + std::string(cal.serial().data()) + ")");
    }
  }
}

void RobotIo::receive(std::uint64_t nowNs) noexcept {
  for (std::size_t b = 0; b < buses_.size(); ++b) receiveBus(b, nowNs);
  checkDeadlines(nowNs);
}

void RobotIo::receiveBus(std::size_t busIndex, std::uint64_t nowNs) noexcept {
  Bus& bus = *buses_[busIndex];
  std::array<can::CanFrame, 32>& batch = bus.batch;
  for (;;) {
    std::error_code ec;
    const std::size_t n = bus.channel->receiveBatch(batch, ec);
    for (std::size_t i = 0; i < n; ++i) {
      const can::CanFrame& f = batch[i];
      bool routed = false;
      for (const std::size_t s : bus.sensors) {
        Sensor& sensor = *sensors_[s];
        if (!isSensorFrame(f, sensor.baseId)) continue;
        routed = true;
        const auto st = sensor.reader.onFrame(f);
        if (sensor.pending && st != ft::NetCanOemReader::Status::Waiting) {
          sensor.pending = false;
          sensor.state.status = st;
          ++sensor.state.reads;
          sensor.state.consecutiveTimeouts = 0;
          sensor.state.fresh = st == ft::NetCanOemReader::Status::Ok;
          if (!sensor.state.fresh) ++sensor.state.errors;
        }
        break;
      }
      if (!routed && !bus.csp->onFrame(f, nowNs)) ++bus.unrouted;
    }
    if (n < batch.size() || ec) break;
  }
}

void RobotIo::checkDeadlines(std::uint64_t nowNs) noexcept {
  for (const auto& sensorPtr : sensors_) {
    Sensor& sensor = *sensorPtr;
    if (sensor.pending && sensor.reader.poll(nowNs) == ft::NetCanOemReader::Status::Timeout) {
      missedRead(sensor);
    }
  }
}

void RobotIo::missedRead(Sensor& sensor) noexcept {
  sensor.pending = false;
  sensor.state.status = ft::NetCanOemReader::Status::Timeout;
  sensor.state.fresh = false;
  ++sensor.state.timeouts;
  if (++sensor.state.consecutiveTimeouts >= options_.ftTimeoutLimit) sensor.state.silent = true;
}

void RobotIo::send(std::span<const double> targets, std::uint64_t nowNs) noexcept {
  for (std::size_t d = 0; d < driveRefs_.size(); ++d) {
    const DriveRef r = driveRefs_[d];
    buses_[r.bus]->targets[r.local] =
        d < targets.size() ? targets[d] : std::numeric_limits<double>::quiet_NaN();
  }
  for (const auto& busPtr : buses_) {
    Bus& bus = *busPtr;
    bus.csp->send(bus.targets, nowNs);
    for (const std::size_t s : bus.sensors) {
      Sensor& sensor = *sensors_[s];
      if (bus.cycles % sensor.readEvery != 0) continue;
      // A read still open when the next is due has missed its cycle: a timeout, whatever the
      // reader's own deadline says (it restarts now).
      if (sensor.pending) missedRead(sensor);
      std::error_code ec;
      sensor.state.fresh = false;
      if (bus.channel->send(sensor.reader.start(nowNs), ec)) sensor.pending = true;
    }
    ++bus.cycles;
  }
}

bool RobotIo::feedbackComplete() const noexcept {
  for (const auto& bus : buses_) {
    if (!bus->csp->feedbackComplete()) return false;
  }
  for (const auto& sensor : sensors_) {
    if (sensor->pending) return false;
  }
  return true;
}

void RobotIo::enable(std::uint64_t nowNs) noexcept {
  for (const auto& bus : buses_) bus->csp->enable(nowNs);
}
void RobotIo::disable(std::uint64_t nowNs) noexcept {
  for (const auto& bus : buses_) bus->csp->disable(nowNs);
}
void RobotIo::clearFaults() noexcept {
  for (const auto& bus : buses_) bus->csp->clearFaults();
  for (const auto& sensor : sensors_) {
    sensor->state.silent = false;
    sensor->state.consecutiveTimeouts = 0;
  }
}

bool RobotIo::healthy() const noexcept {
  for (const auto& bus : buses_) {
    if (!bus->csp->healthy()) return false;
  }
  for (const auto& sensor : sensors_) {
    if (sensor->state.silent) return false;
    const auto st = sensor->state.status;
    if (st == ft::NetCanOemReader::Status::StatusError ||
        st == ft::NetCanOemReader::Status::ProtocolError ||
        st == ft::NetCanOemReader::Status::Saturated) {
      return false;
    }
  }
  return true;
}

bool RobotIo::allEnabled() const noexcept {
  for (const auto& bus : buses_) {
    if (!bus->csp->allEnabled()) return false;
  }
  return true;
}

const canopen::DriveFeedback& RobotIo::feedback(std::size_t drive) const noexcept {
  const DriveRef r = driveRefs_[drive];
  return buses_[r.bus]->csp->feedback(r.local);
}
const canopen::DriveFaults& RobotIo::faults(std::size_t drive) const noexcept {
  const DriveRef r = driveRefs_[drive];
  return buses_[r.bus]->csp->faults(r.local);
}
const canopen::DriveCommand& RobotIo::command(std::size_t drive) const noexcept {
  const DriveRef r = driveRefs_[drive];
  return buses_[r.bus]->csp->command(r.local);
}
const ft::Wrench& RobotIo::wrench(std::size_t sensor) const noexcept {
  return sensors_[sensor]->reader.wrench();
}
const SensorState& RobotIo::sensorState(std::size_t sensor) const noexcept {
  return sensors_[sensor]->state;
}
const ft::NetCanOemReader& RobotIo::sensorReader(std::size_t sensor) const noexcept {
  return sensors_[sensor]->reader;
}
bool RobotIo::tare(std::size_t sensor) noexcept {
  return sensors_[sensor]->reader.tare();
}
const canopen::BusCounters& RobotIo::busCounters(std::size_t bus) const noexcept {
  return buses_[bus]->csp->counters();
}
std::uint64_t RobotIo::unroutedFrames(std::size_t bus) const noexcept {
  return buses_[bus]->unrouted;
}

std::vector<int> RobotIo::pollHandles() const {
  std::vector<int> out;
  for (const auto& bus : buses_) {
    out.push_back(bus->channel->pollHandle());
  }
  return out;
}

int RobotIo::driveIndex(const std::string& joint) const {
  for (std::size_t d = 0; d < config_.drives.size(); ++d) {
    if (config_.drives[d].joint == joint) return static_cast<int>(d);
  }
  return -1;
}

std::string RobotIo::describeFaults() const {
  std::string out;
  for (std::size_t d = 0; d < config_.drives.size(); ++d) {
    const canopen::DriveFaults& f = faults(d);
    if (f.bits == 0) continue;
    const bus::DriveSpec& spec = config_.drives[d];
    out += "drive " + spec.joint + " (bus " + spec.bus + ", node " + std::to_string(spec.nodeId) +
           "):";
    const char* sep = " ";
    for (std::uint16_t bit = 1; bit != 0 && bit <= canopen::drive_fault::kBadCommand;
         bit = static_cast<std::uint16_t>(bit << 1)) {
      if ((f.bits & bit) == 0) continue;
      out += sep;
      out += canopen::driveFaultName(bit);
      if (bit == canopen::drive_fault::kEmergency) {
        out += " " + hex4(f.emcyCode) + " (" + canopen::emcyDescription(f.emcyCode) + ")";
      } else if (bit == canopen::drive_fault::kNmtState) {
        out += std::string(" (") + canopen::toString(f.nmtState) + ")";
      } else if (bit == canopen::drive_fault::kFeedbackStale) {
        out += " (" + std::to_string(feedback(d).staleCycles) + " cycles)";
      }
      sep = ", ";
    }
    out += "\n";
  }
  for (const auto& sensor : sensors_) {
    const SensorState& st = sensor->state;
    const bus::FtSensorSpec& spec = config_.sensors[sensor->spec];
    const bool bad = st.silent || st.status == ft::NetCanOemReader::Status::StatusError ||
                     st.status == ft::NetCanOemReader::Status::ProtocolError ||
                     st.status == ft::NetCanOemReader::Status::Saturated;
    if (!bad) continue;
    out += "F/T sensor " + spec.wrist + " (bus " + spec.bus + ", base id " +
           std::to_string(spec.baseId) + "): ";
    if (st.silent) {
      out += "silent (" + std::to_string(st.consecutiveTimeouts) + " reads without a reply)";
    } else {
      out += ft::toString(st.status);
      if (st.status == ft::NetCanOemReader::Status::StatusError) {
        out += " " + hex4(sensor->reader.statusWord());
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace mimetic::hal
