#include "mimetic/firmware/supervisor/monitors.hpp"

#include <bit>
#include <cmath>
#include <limits>

namespace mimetic::firmware::supervisor {

namespace {

bool positiveFinite(double v) noexcept {
  return std::isfinite(v) && v > 0.0;
}

/// Counts consecutive ticks of `condition`; true once the count reaches `ticks`.
bool debounce(bool condition, std::uint16_t& counter, std::uint16_t ticks) noexcept {
  if (!condition) {
    counter = 0;
    return false;
  }
  if (counter < std::numeric_limits<std::uint16_t>::max()) ++counter;
  return counter >= ticks;
}

/// Age above a limit, a non-finite age counting as above.
bool olderThan(double ageMs, double limitMs) noexcept {
  return !(ageMs <= limitMs);
}

std::uint32_t lowBits(std::size_t n) noexcept {
  return n >= 32 ? 0xFFFFFFFFU : ((1U << n) - 1U);
}

}  // namespace

const char* validate(const MonitorConfig& c) noexcept {
  if (!positiveFinite(c.mocapDegradeMs)) return "mocapDegradeMs: expected a finite value > 0";
  if (!std::isfinite(c.mocapLossLimitMs) || c.mocapLossLimitMs < c.mocapDegradeMs) {
    return "mocapLossLimitMs: expected a finite value >= mocapDegradeMs";
  }
  if (!positiveFinite(c.staleDampingLimitMs)) {
    return "staleDampingLimitMs: expected a finite value > 0";
  }
  if (c.staleFeedbackCycles < 1) return "staleFeedbackCycles: expected >= 1";
  if (!std::isfinite(c.jointLimitMarginRad) || c.jointLimitMarginRad < 0.0) {
    return "jointLimitMarginRad: expected a finite value >= 0";
  }
  if (!positiveFinite(c.velocityLimitFactor)) {
    return "velocityLimitFactor: expected a finite value > 0";
  }
  if (c.minUsableMarkers > 64) return "minUsableMarkers: expected <= 64";
  if (c.jointLimitDebounceTicks < 1) return "jointLimitDebounceTicks: expected >= 1";
  if (c.velocityDebounceTicks < 1) return "velocityDebounceTicks: expected >= 1";
  if (c.ftSaturatedDebounceTicks < 1) return "ftSaturatedDebounceTicks: expected >= 1";
  if (c.ftSilentDebounceTicks < 1) return "ftSilentDebounceTicks: expected >= 1";
  if (c.markerDebounceTicks < 1) return "markerDebounceTicks: expected >= 1";
  return nullptr;
}

const char* toString(AlarmCode code) noexcept {
  switch (code) {
    case AlarmCode::DriveFault:
      return "DriveFault";
    case AlarmCode::DriveEmcy:
      return "DriveEmcy";
    case AlarmCode::HeartbeatLost:
      return "HeartbeatLost";
    case AlarmCode::StaleFeedback:
      return "StaleFeedback";
    case AlarmCode::FtSaturated:
      return "FtSaturated";
    case AlarmCode::FtSilent:
      return "FtSilent";
    case AlarmCode::MocapDegraded:
      return "MocapDegraded";
    case AlarmCode::MocapLost:
      return "MocapLost";
    case AlarmCode::MarkersExcluded:
      return "MarkersExcluded";
    case AlarmCode::TooFewMarkers:
      return "TooFewMarkers";
    case AlarmCode::LoopOverrun:
      return "LoopOverrun";
    case AlarmCode::DampingStale:
      return "DampingStale";
    case AlarmCode::JointNearLimit:
      return "JointNearLimit";
    case AlarmCode::JointBeyondLimit:
      return "JointBeyondLimit";
    case AlarmCode::JointOverspeed:
      return "JointOverspeed";
    case AlarmCode::InvalidFeedback:
      return "InvalidFeedback";
  }
  return "?";
}

void Alarms::raise(AlarmCode code, Reaction reaction, std::uint64_t mask) noexcept {
  Alarm& a = byCode_[static_cast<std::size_t>(code)];
  if (has(code)) {
    a.reaction = worse(a.reaction, reaction);
    a.mask |= mask;
    return;
  }
  a = Alarm{code, reaction, mask};
  raised_ |= bit(code);
}

std::size_t Alarms::count() const noexcept {
  return static_cast<std::size_t>(std::popcount(raised_));
}

Reaction Alarms::worst() const noexcept {
  return get(worstCode()).reaction;
}

AlarmCode Alarms::worstCode() const noexcept {
  std::size_t best = 0;
  Reaction worstSoFar = Reaction::None;
  for (std::size_t i = 0; i < kAlarmCodeCount; ++i) {
    const auto code = static_cast<AlarmCode>(i);
    if (has(code) && !atLeast(worstSoFar, byCode_[i].reaction)) {
      worstSoFar = byCode_[i].reaction;
      best = i;
    }
  }
  return static_cast<AlarmCode>(best);
}

Alarms evaluateMonitors(const MonitorConfig& c, const MonitorInputs& in,
                        MonitorState& st) noexcept {
  Alarms alarms;
  const auto invalid = [&alarms](std::uint64_t mask) {
    alarms.raise(AlarmCode::InvalidFeedback, Reaction::Fault, mask);
  };
  // A count above the arrays' size means the inputs are malformed: raise, skip that group.
  if (in.driveCount > kMaxDrives || in.jointCount > kMaxJoints) invalid(0);
  const std::size_t drives = in.driveCount <= kMaxDrives ? in.driveCount : 0;
  const std::size_t joints = in.jointCount <= kMaxJoints ? in.jointCount : 0;

  // Drives.
  const std::uint32_t driveBits = lowBits(drives);
  if ((in.driveFaultMask & driveBits) != 0) {
    alarms.raise(AlarmCode::DriveFault, Reaction::Fault, in.driveFaultMask & driveBits);
  }
  if ((in.emcyMask & driveBits) != 0) {
    alarms.raise(AlarmCode::DriveEmcy, Reaction::Warn, in.emcyMask & driveBits);
  }
  if ((in.heartbeatLostMask & driveBits) != 0) {
    alarms.raise(AlarmCode::HeartbeatLost, Reaction::Fault, in.heartbeatLostMask & driveBits);
  }
  std::uint64_t stale = 0;
  for (std::size_t d = 0; d < drives; ++d) {
    if (in.staleFeedbackCycles[d] >= c.staleFeedbackCycles) stale |= 1ULL << d;
  }
  if (stale != 0) alarms.raise(AlarmCode::StaleFeedback, Reaction::Fault, stale);

  // Wrist F/T: stops only when the current mode relies on them.
  const Reaction ftReaction = in.ftInUse ? Reaction::SafeStop : Reaction::Warn;
  std::uint64_t saturated = 0;
  std::uint64_t silent = 0;
  for (std::size_t w = 0; w < kWristCount; ++w) {
    if (debounce(in.ftSaturated[w], st.ftSaturated[w], c.ftSaturatedDebounceTicks)) {
      saturated |= 1ULL << w;
    }
    if (debounce(in.ftSilent[w], st.ftSilent[w], c.ftSilentDebounceTicks)) silent |= 1ULL << w;
  }
  if (saturated != 0) alarms.raise(AlarmCode::FtSaturated, ftReaction, saturated);
  if (silent != 0) alarms.raise(AlarmCode::FtSilent, ftReaction, silent);

  // Mocap, markers and damping matter only while a controller follows markers.
  if (in.markersInUse) {
    if (olderThan(in.mocapAgeMs, c.mocapLossLimitMs)) {
      alarms.raise(AlarmCode::MocapLost, Reaction::SafeStop);
    } else if (olderThan(in.mocapAgeMs, c.mocapDegradeMs)) {
      alarms.raise(AlarmCode::MocapDegraded, Reaction::Degrade);
    }
    if (in.markerExcludedMask != 0) {
      alarms.raise(AlarmCode::MarkersExcluded, Reaction::Degrade, in.markerExcludedMask);
    }
    if (debounce(in.markersUsable < c.minUsableMarkers, st.tooFewMarkers, c.markerDebounceTicks)) {
      alarms.raise(AlarmCode::TooFewMarkers, Reaction::SafeStop);
    }
    if (olderThan(in.dampingAgeMs, c.staleDampingLimitMs)) {
      alarms.raise(AlarmCode::DampingStale, Reaction::Degrade);
    }
  } else {
    st.tooFewMarkers = 0;
  }

  if (in.loopOverrunFault) alarms.raise(AlarmCode::LoopOverrun, Reaction::Fault);

  // Joints.
  std::uint64_t near = 0;
  std::uint64_t beyond = 0;
  std::uint64_t fast = 0;
  std::uint64_t bad = 0;
  for (std::size_t j = 0; j < joints; ++j) {
    const double q = in.q[j];
    const double lo = in.qMin[j];
    const double hi = in.qMax[j];
    const bool finite = std::isfinite(q) && std::isfinite(in.qd[j]) && std::isfinite(lo) &&
                        std::isfinite(hi) && positiveFinite(in.qdMax[j]);
    if (!finite || lo > hi) {
      bad |= 1ULL << j;
      st.beyondLimit[j] = 0;
      st.overspeed[j] = 0;
      continue;
    }
    const bool outside = q < lo || q > hi;
    if (debounce(outside, st.beyondLimit[j], c.jointLimitDebounceTicks)) beyond |= 1ULL << j;
    if (!outside && (q < lo + c.jointLimitMarginRad || q > hi - c.jointLimitMarginRad)) {
      near |= 1ULL << j;
    }
    const bool tooFast = std::fabs(in.qd[j]) > c.velocityLimitFactor * in.qdMax[j];
    if (debounce(tooFast, st.overspeed[j], c.velocityDebounceTicks)) fast |= 1ULL << j;
  }
  for (std::size_t j = joints; j < kMaxJoints; ++j) {
    st.beyondLimit[j] = 0;
    st.overspeed[j] = 0;
  }
  if (near != 0) alarms.raise(AlarmCode::JointNearLimit, Reaction::Warn, near);
  if (beyond != 0) alarms.raise(AlarmCode::JointBeyondLimit, Reaction::SafeStop, beyond);
  if (fast != 0) alarms.raise(AlarmCode::JointOverspeed, Reaction::SafeStop, fast);
  if (bad != 0) invalid(bad);
  return alarms;
}

}  // namespace mimetic::firmware::supervisor
