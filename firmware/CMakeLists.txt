# mimetic::firmware — the runtime of mimeticd (issue 9): real-time plumbing (rt/), the supervisor
# state machine and its monitors (supervisor/), the serial diagnostics shell (shell/), and the
# daemon that ties them to the HAL, the controllers and the learning layer. `mimeticd` is the
# binary; the library exists so the tests link the same code.
add_library(mimetic_firmware STATIC src/build_info.cpp)
add_library(mimetic::firmware ALIAS mimetic_firmware)
mimetic_precompile(mimetic_firmware <Eigen/Dense>)
target_include_directories(mimetic_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mimetic_firmware PRIVATE mimetic_warnings)
target_compile_definitions(mimetic_firmware PRIVATE MIMETIC_VERSION="${PROJECT_VERSION}")
# Each part lists its own sources (one file per part, so parts grow independently).
include(src/rt/sources.cmake OPTIONAL)
include(src/supervisor/sources.cmake OPTIONAL)
include(src/shell/sources.cmake OPTIONAL)
include(src/daemon/sources.cmake OPTIONAL)
