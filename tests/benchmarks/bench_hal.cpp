// The HAL's CPU cost per 2 ms cycle for the default robot (config/can/default.yaml: 30 drives
// on 12 buses, 2 wrist F/T sensors), and the bus load table of that configuration.
//
//   BM_CodecsPerCycle   the frames alone: 30 RPDO1 + 12 SYNC + 2 READ_SG encoded, 30 TPDO1 +
//                       30 TPDO2 + 2x2 READ_SG replies decoded and converted to joint units
//   BM_RobotIoCycle     RobotIo::receive + send through in-process channels: the same frames
//                       plus routing, freshness, CiA 402 steps and fault checks (the in-process
//                       bus's mutex and queue copy stand in for the socket calls)
// Build with the `release` preset; run build/release/tests/benchmarks/bench_hal.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "mimetic/hal/bus/can_config.hpp"
#include "mimetic/hal/can/inprocess_bus.hpp"
#include "mimetic/hal/canopen/cob_id.hpp"
#include "mimetic/hal/canopen/pdo.hpp"
#include "mimetic/hal/ft/netcanoem.hpp"
#include "mimetic/hal/robot_io.hpp"

#ifndef MIMETIC_SOURCE_DIR
#error "MIMETIC_SOURCE_DIR must be defined"
#endif

namespace {

using namespace mimetic::hal;

const bus::CanConfig& defaultConfig() {
  static const bus::CanConfig config =
      bus::loadCanConfig(std::string(MIMETIC_SOURCE_DIR) + "/config/can/default.yaml");
  return config;
}

void BM_CodecsPerCycle(benchmark::State& state) {
  const bus::CanConfig& config = defaultConfig();
  std::vector<can::CanFrame> tpdos;
  for (const bus::DriveSpec& d : config.drives) {
    tpdos.push_back(canopen::encodeTpdo1(d.nodeId, {0x0027, 123456}));
    tpdos.push_back(canopen::encodeTpdo2(d.nodeId, {5000, -120}));
  }
  ft::Gauges g{100, -200, 300, -400, 500, -600};
  const can::CanFrame sg1 = ft::encodeSgFirst(1, 0, g), sg2 = ft::encodeSgSecond(1, g);
  ft::FtCalibration cal;
  for (int i = 0; i < 6; ++i) cal.matrix[i][i] = 1.0;
  double sink = 0.0;
  for (auto _ : state) {
    for (const bus::DriveSpec& d : config.drives) {
      benchmark::DoNotOptimize(canopen::encodeRpdo1(d.nodeId, {0x000F, 1000}));
    }
    for (std::size_t b = 0; b < config.buses.size(); ++b) {
      benchmark::DoNotOptimize(canopen::syncFrame());
    }
    for (std::size_t i = 0; i < config.drives.size(); ++i) {
      const bus::DriveSpec& d = config.drives[i];
      canopen::Tpdo1 t1;
      canopen::Tpdo2 t2;
      canopen::decodeTpdo1(tpdos[2 * i], d.nodeId, t1);
      canopen::decodeTpdo2(tpdos[2 * i + 1], d.nodeId, t2);
      sink += canopen::countsToRadians(t1.positionActual, d.scale) +
              canopen::countsPerSecondToRadiansPerSecond(t2.velocityActual, d.scale) +
              canopen::perMilleToNewtonMetres(t2.torqueActual, d.scale);
    }
    for (const bus::FtSensorSpec& s : config.sensors) {
      benchmark::DoNotOptimize(ft::readSgRequest(s.baseId));
      std::uint16_t status = 0;
      ft::Gauges out{};
      ft::decodeSgFirst(sg1, 1, status, out);
      ft::decodeSgSecond(sg2, 1, out);
      sink += ft::computeWrench(cal, out, {})[2];
    }
    benchmark::DoNotOptimize(sink);
  }
}
BENCHMARK(BM_CodecsPerCycle);

void BM_RobotIoCycle(benchmark::State& state) {
  const bus::CanConfig& config = defaultConfig();
  std::vector<std::unique_ptr<can::InProcessBus>> buses;
  std::vector<std::unique_ptr<can::InProcessChannel>> devices;  // the drives' side, drained
  for (const bus::BusSpec& b : config.buses) {
    buses.push_back(std::make_unique<can::InProcessBus>(b.name));
    devices.push_back(std::make_unique<can::InProcessChannel>(
        *buses.back(),
        can::InProcessEndpointConfig{b.name + "-devices", 512, false, false, true, {}}));
  }
  std::size_t next = 0;
  RobotIo io(config, [&](const bus::BusSpec&) -> std::unique_ptr<can::CanChannel> {
    return std::make_unique<can::InProcessChannel>(
        *buses[next++], can::InProcessEndpointConfig{"master", 512, false, false, true, {}});
  });
  // Each cycle's feedback, per bus, as the drives and sensors would send it.
  std::vector<std::vector<can::CanFrame>> feedback(config.buses.size());
  for (const bus::DriveSpec& d : config.drives) {
    for (std::size_t b = 0; b < config.buses.size(); ++b) {
      if (config.buses[b].name != d.bus) continue;
      feedback[b].push_back(canopen::encodeTpdo1(d.nodeId, {0x0027, 123456}));
      feedback[b].push_back(canopen::encodeTpdo2(d.nodeId, {5000, -120}));
    }
  }
  const ft::Gauges g{100, -200, 300, -400, 500, -600};
  for (const bus::FtSensorSpec& s : config.sensors) {
    for (std::size_t b = 0; b < config.buses.size(); ++b) {
      if (config.buses[b].name != s.bus) continue;
      feedback[b].push_back(ft::encodeSgFirst(s.baseId, 0, g));
      feedback[b].push_back(ft::encodeSgSecond(s.baseId, g));
    }
  }
  const std::vector<double> targets(config.drives.size(), 0.1);
  std::uint64_t now = 1'000'000;
  io.enable(now);
  can::CanFrame sink;
  std::error_code ec;
  for (auto _ : state) {
    for (std::size_t b = 0; b < buses.size(); ++b) {
      for (const can::CanFrame& f : feedback[b]) buses[b]->inject(f);
    }
    io.receive(now);
    io.send(targets, now);
    state.PauseTiming();
    for (auto& d : devices) {
      while (d->receive(sink, ec)) {
      }
    }
    state.ResumeTiming();
    now += 2'000'000;
  }
  state.counters["frames/cycle"] = benchmark::Counter(static_cast<double>(
      config.drives.size() * 3 + config.buses.size() + config.sensors.size() * 3));
}
BENCHMARK(BM_RobotIoCycle);

}  // namespace

int main(int argc, char** argv) {
  std::printf("%s\n", bus::formatLoadTable(defaultConfig()).c_str());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
