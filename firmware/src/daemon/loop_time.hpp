#pragma once
// Nanoseconds of the loop's clocks as seconds (firmware_loop*.cpp).
#include <cstdint>

namespace mimetic::firmware::daemon {

inline double seconds(std::int64_t ns) noexcept {
  return static_cast<double>(ns) * 1e-9;
}

}  // namespace mimetic::firmware::daemon
