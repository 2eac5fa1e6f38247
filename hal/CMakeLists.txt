# mimetic::hal — the robot's I/O: the motion-capture UDP stream (issue 3); SocketCAN,
# CANopen CiA 402 and the wrist F/T sensors follow (issue 7). Cyclic calls are noexcept and
# allocation-free; setup throws.
add_library(mimetic_hal
  src/mocap_stream.cpp
  src/udp_socket.cpp
  src/mocap_receiver.cpp
)
add_library(mimetic::hal ALIAS mimetic_hal)
mimetic_precompile(mimetic_hal)
target_include_directories(mimetic_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mimetic_hal PRIVATE mimetic_warnings)
# The CAN channel (issue 7): abstract channel, SocketCAN backend, in-process bus for tests.
target_sources(mimetic_hal PRIVATE
  src/can/can_error.cpp
  src/can/can_channel.cpp
  src/can/socketcan_channel.cpp
  src/can/frame_queue.cpp
  src/can/inprocess_bus.cpp
)
# CANopen / CiA 402 / ATI NETCANOEM codecs and the bus planning (issue 7). The bus file is
# validated with the loader's YamlNode and, optionally, against a RobotModel.
target_sources(mimetic_hal PRIVATE
  src/canopen/cob_id.cpp
  src/canopen/sdo.cpp
  src/canopen/pdo.cpp
  src/canopen/emcy.cpp
  src/canopen/drive_config.cpp
  src/canopen/cia402.cpp
  src/canopen/joint_units.cpp
  src/ft/netcanoem.cpp
  src/bus/bus_load.cpp
  src/bus/can_config.cpp
)
target_link_libraries(mimetic_hal PUBLIC mimetic::model_loader)
# The CANopen master (issue 7): boot and SDO configuration, the CSP cycle per bus, and the
# robot's I/O facade over all buses and the wrist sensors.
target_sources(mimetic_hal PRIVATE
  src/canopen/bus_boot.cpp
  src/canopen/csp_bus.cpp
  src/robot_io.cpp
)
