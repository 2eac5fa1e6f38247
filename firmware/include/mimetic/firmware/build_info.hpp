#pragma once
// What build of the firmware this is: printed by `mimeticd --version`, the shell's `status`
// and the black-box recorder's file header, so a recording names the code that wrote it.

namespace mimetic::firmware {

/// The project version (CMake's PROJECT_VERSION), e.g. "0.1.0". Static storage; real-time safe.
const char* version() noexcept;

}  // namespace mimetic::firmware
