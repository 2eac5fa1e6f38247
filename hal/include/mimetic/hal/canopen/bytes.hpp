#pragma once
// Little- and big-endian field access on a frame's data bytes. Real-time safe.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mimetic::hal::canopen {

using FrameData = std::array<std::uint8_t, 64>;

constexpr std::uint32_t getLe(const FrameData& d, std::size_t at, std::size_t bytes) noexcept {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v |= static_cast<std::uint32_t>(d[at + i]) << (8 * i);
  return v;
}
constexpr void putLe(FrameData& d, std::size_t at, std::size_t bytes, std::uint32_t v) noexcept {
  for (std::size_t i = 0; i < bytes; ++i) d[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
constexpr std::uint32_t getBe(const FrameData& d, std::size_t at, std::size_t bytes) noexcept {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v = (v << 8) | d[at + i];
  return v;
}
constexpr void putBe(FrameData& d, std::size_t at, std::size_t bytes, std::uint32_t v) noexcept {
  for (std::size_t i = 0; i < bytes; ++i)
    d[at + i] = static_cast<std::uint8_t>(v >> (8 * (bytes - 1 - i)));
}

}  // namespace mimetic::hal::canopen
