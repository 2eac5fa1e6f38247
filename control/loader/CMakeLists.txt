# mimetic::model_loader — configure-time loading of robot descriptions (YAML + URDF) into
# the immutable mimetic::RobotModel, with errors that name file, key and problem.
add_library(mimetic_model_loader
  src/config_error.cpp
  src/yaml_node.cpp
  src/urdf_tree.cpp
  src/robot_loader.cpp
)
add_library(mimetic::model_loader ALIAS mimetic_model_loader)
mimetic_precompile(mimetic_model_loader <Eigen/Dense> <yaml-cpp/yaml.h>)
target_include_directories(mimetic_model_loader PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mimetic_model_loader
  PUBLIC mimetic::control yaml-cpp
  PRIVATE urdfdom::urdfdom_model mimetic_warnings)
target_compile_definitions(mimetic_model_loader PRIVATE
  MIMETIC_DEFAULT_DATA_DIR="${MIMETIC_DATA_DIR}")
