# mimeticd: the firmware binary (firmware/src/daemon).
add_executable(mimeticd src/daemon/main.cpp)
target_link_libraries(mimeticd PRIVATE mimetic::firmware CLI11::CLI11 mimetic_warnings)
