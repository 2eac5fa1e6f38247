# mimetic-plant: the CAN device emulator (issue 7). `mimetic::plant` holds the emulated devices
# (CiA 402 drives, ATI NETCANOEM sensors), the plant that runs them on one channel per bus, the
# text commands and the control socket; the binary opens SocketCAN channels and polls.
add_library(mimetic_plant STATIC
  src/object_dictionary.cpp
  src/cia402_device.cpp
  src/position_loop.cpp
  src/drive_emulator.cpp
  src/netcanoem_replies.cpp
  src/ft_sensor_emulator.cpp
  src/plant.cpp
  src/plant_command.cpp
  src/control_socket.cpp
  src/hand_contact.cpp
)
add_library(mimetic::plant ALIAS mimetic_plant)
mimetic_precompile(mimetic_plant <Eigen/Dense>)
target_include_directories(mimetic_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mimetic_plant PUBLIC mimetic::hal mimetic::control PRIVATE mimetic_warnings)

add_executable(mimetic-plant main.cpp)
target_link_libraries(mimetic-plant PRIVATE mimetic::plant mimetic::model_loader CLI11::CLI11
  mimetic_warnings)
