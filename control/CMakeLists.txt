# mimetic::control — pure, allocation-free math on plain structs: the robot model,
# SE(3), kinematics and (later) the controllers. Depends on Eigen only.
add_library(mimetic_control
  src/se3.cpp
  src/robot_model.cpp
  src/kinematics.cpp
  src/horn.cpp
  src/damping_design.cpp
  src/marker_controller.cpp
  src/balancer.cpp
  src/standing_base.cpp
  src/impedance.cpp
  src/external_torque.cpp
  src/homing_trajectory.cpp
  src/marker_damping.cpp
  src/contact_motion.cpp
)
add_library(mimetic::control ALIAS mimetic_control)
target_include_directories(mimetic_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mimetic_control PUBLIC Eigen3::Eigen PRIVATE mimetic_warnings)
mimetic_precompile(mimetic_control <Eigen/Dense>)

add_subdirectory(loader)
