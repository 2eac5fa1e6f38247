add_executable(mimetic
  main.cpp
  model_command.cpp
  mocap_command.cpp
  imitate_command.cpp
  train_command.cpp
  recognize_command.cpp
  generate_command.cpp
  experiment_command.cpp
  clip_features.cpp
)
target_link_libraries(mimetic PRIVATE mimetic::firmware mimetic::model_loader mimetic::control mimetic::learning mimetic::hal CLI11::CLI11
  mimetic_warnings)
mimetic_precompile(mimetic <Eigen/Dense> <CLI/CLI.hpp>)
target_compile_definitions(mimetic PRIVATE MIMETIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
