#pragma once
// The reactions (severities) an alarm can ask for, shared by the monitors (monitors.hpp) and
// the supervisor state machine (supervisor.hpp). Real-time safe: plain values.

#include <cstdint>

namespace mimetic::firmware::supervisor {

/// What an alarm asks for. The numeric order is the severity order (None < Warn < ... < Fault).
enum class Reaction : std::uint8_t {
  None,      ///< nothing raised
  Warn,      ///< log it and keep going
  Degrade,   ///< keep going with a fallback (exclude markers, last valid damping, hold the
             ///< last marker frame); no state change
  SafeStop,  ///< compliant hold (state SafeStop); the operator's Reset goes to Homing
  Fault,     ///< controlled stop, then disable the drives (Stopping -> Fault); Reset from Fault
             ///< goes back to Configuring
};
inline constexpr std::uint8_t kReactionCount = 5;

/// Static name ("None", "Warn", ...). Real-time safe.
const char* toString(Reaction r) noexcept;

/// True when `r` is at least as severe as `threshold`. Real-time safe.
constexpr bool atLeast(Reaction r, Reaction threshold) noexcept {
  return static_cast<std::uint8_t>(r) >= static_cast<std::uint8_t>(threshold);
}

/// The more severe of two reactions. Real-time safe.
constexpr Reaction worse(Reaction a, Reaction b) noexcept {
  return atLeast(a, b) ? a : b;
}

}  // namespace mimetic::firmware::supervisor
