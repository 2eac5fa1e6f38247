#pragma once
// A CAN frame from an identifier and its data bytes, for the HAL tests.
#include <cstdint>
#include <initializer_list>

#include "mimetic/hal/can/can_frame.hpp"

namespace mimetic::test {

inline hal::can::CanFrame canFrame(std::uint32_t id,
                                   std::initializer_list<std::uint8_t> bytes = {}) {
  hal::can::CanFrame f;
  f.id = id;
  f.length = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

}  // namespace mimetic::test
