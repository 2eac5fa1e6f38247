#include "mimetic/firmware/build_info.hpp"

namespace mimetic::firmware {

const char* version() noexcept {
  return MIMETIC_VERSION;
}

}  // namespace mimetic::firmware
