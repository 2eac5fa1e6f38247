#pragma once
// Helpers of the plant tests: a frame recorder as the devices' sink, and a small bus plan.

#include <vector>

#include "mimetic/hal/can/can_frame.hpp"
#include "mimetic/plant/frame_sink.hpp"

namespace mimetic::plant::test {

/// Records every frame a device emits (tests only: it allocates).
class RecordingSink final : public FrameSink {
 public:
  RecordingSink() { frames.reserve(1024); }
  void emit(const hal::can::CanFrame& frame) noexcept override { frames.push_back(frame); }
  void clear() noexcept { frames.clear(); }
  std::size_t size() const noexcept { return frames.size(); }
  std::vector<hal::can::CanFrame> frames;
};

/// Two buses, three drives, one F/T sensor; master node 127 with a 300 ms consumer timeout.
inline constexpr const char* kSmallPlan = R"(schema: mimetic-can/1
cycle_period_s: 0.002
master: {node_id: 127, heartbeat_ms: 100}
timing: {drive_heartbeat_ms: 100, heartbeat_timeout_ms: 300}
buses:
  - {name: arm, interface: vcan0, bitrate_bps: 1000000}
  - {name: leg, interface: vcan1, bitrate_bps: 1000000}
drives:
  - {joint: elbow, bus: arm, node_id: 1, counts_per_rev: 131072, gear_ratio: 100, rated_torque_Nm: 0.64}
  - {joint: wrist, bus: arm, node_id: 2, counts_per_rev: 131072, gear_ratio: 50, direction: -1, rated_torque_Nm: 0.32}
  - {joint: knee, bus: leg, node_id: 1, counts_per_rev: 131072, gear_ratio: 160, rated_torque_Nm: 1.27}
ft_sensors:
  - {wrist: right, bus: leg, base_id: 5}
)";

}  // namespace mimetic::plant::test
