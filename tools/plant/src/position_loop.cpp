// The emulated drive's second-order position loop.
#include "mimetic/plant/position_loop.hpp"

#include <algorithm>

namespace mimetic::plant {

void stepPositionLoop(const PositionLoopParams& p, PositionLoopState& s, double target,
                      double dt) noexcept {
  const double wn = p.naturalFrequencyRadPerS;
  const double a = wn * wn * (target - s.position) - 2.0 * p.dampingRatio * wn * s.velocity;
  const double v = s.velocity + a * dt;
  const double limited = std::clamp(v, -p.maxVelocity, p.maxVelocity);
  s.limited = limited != v;
  s.acceleration = (limited - s.velocity) / dt;
  s.velocity = limited;
  s.position += s.velocity * dt;
}

}  // namespace mimetic::plant
