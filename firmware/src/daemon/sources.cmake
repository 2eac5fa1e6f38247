# mimeticd: the firmware binary (firmware/src/daemon).
add_executable(mimeticd src/daemon/main.cpp)
target_link_libraries(mimeticd PRIVATE mimetic::firmware CLI11::CLI11 mimetic_warnings)
# mimeticd's configuration (schema mimetic-daemon/1), read with the project's YAML reader.
target_sources(mimetic_firmware PRIVATE src/daemon/daemon_config.cpp)
target_link_libraries(mimetic_firmware PUBLIC mimetic::model_loader)
