#pragma once
// The cache-line size used to keep producer and consumer state apart (no false sharing).
// std::hardware_destructive_interference_size is not used: GCC warns that its value may differ
// between compilations (-Winterference-size), and every target we run on has 64-byte lines.

#include <cstddef>

namespace mimetic::firmware::rt {

inline constexpr std::size_t kCacheLineBytes = 64;

}  // namespace mimetic::firmware::rt
