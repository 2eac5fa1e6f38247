# mimeticd: the firmware binary (firmware/src/daemon) and the runtime it is made of.
target_sources(mimetic_firmware PRIVATE
  src/daemon/firmware_loop.cpp
  src/daemon/firmware_loop_modes.cpp
  src/daemon/damping_worker.cpp
  src/daemon/symbolic_layer.cpp
  src/daemon/mocap_thread.cpp
  src/daemon/simulation.cpp
  src/daemon/world_thread.cpp
  src/daemon/partner_arm_reach.cpp
  src/daemon/plant_process_world.cpp
  src/daemon/daemon_shell.cpp
  src/daemon/demonstration_recorder.cpp
  src/daemon/session.cpp
  src/daemon/virtual_session.cpp
  src/daemon/daemon.cpp
  ${CMAKE_SOURCE_DIR}/tools/mimetic/plot.cpp  # the project's gnuplot helper (also the CLI's)
)
target_include_directories(mimetic_firmware PRIVATE ${CMAKE_SOURCE_DIR}/tools/mimetic)
target_link_libraries(mimetic_firmware PUBLIC mimetic::control mimetic::learning mimetic::hal
  mimetic::plant)
add_executable(mimeticd src/daemon/main.cpp)
target_link_libraries(mimeticd PRIVATE mimetic::firmware CLI11::CLI11 mimetic_warnings)
target_compile_definitions(mimeticd PRIVATE MIMETIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# mimeticd's configuration (schema mimetic-daemon/1), read with the project's YAML reader.
target_sources(mimetic_firmware PRIVATE src/daemon/daemon_config.cpp)
target_link_libraries(mimetic_firmware PUBLIC mimetic::model_loader)
