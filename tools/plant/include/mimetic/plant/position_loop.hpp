#pragma once
// The emulated drive's position servo in cyclic synchronous position mode: a second-order
// system following the target, integrated once per SYNC with the interpolation period,
//
//   a = wn^2 (target - x) - 2 zeta wn v,   v += a dt (|v| <= vmax),   x += v dt
//
// (semi-implicit Euler, stable for wn dt < 2; wn = 60 rad/s, dt = 2 ms gives wn dt = 0.12).
// Units are the caller's (encoder counts here). Real-time safe.

namespace mimetic::plant {

struct PositionLoopParams {
  double naturalFrequencyRadPerS = 60.0;  ///< wn [rad/s]
  double dampingRatio = 1.0;              ///< zeta (1: critically damped, no overshoot)
  double maxVelocity = 1e9;               ///< |v| limit [units/s]
};

struct PositionLoopState {
  double position = 0.0;      ///< [units]
  double velocity = 0.0;      ///< [units/s]
  double acceleration = 0.0;  ///< of the last step [units/s^2] (after the velocity limit)
  bool limited = false;       ///< the last step hit the velocity limit
};

/// One step of `dt` seconds towards `target`. Real-time safe.
void stepPositionLoop(const PositionLoopParams& params, PositionLoopState& state, double target,
                      double dt) noexcept;

}  // namespace mimetic::plant
