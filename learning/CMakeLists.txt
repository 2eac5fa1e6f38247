# mimetic::learning — motion-capture data (readers, marker mapping, features, synthetic
# people, the stream frame format) and the mimesis model (HMMs, issue 6). Pure math and file
# parsing on plain structs; depends on Eigen, mimetic::control and mimetic::model_loader
# (for validated YAML). No threads, no hal.
add_library(mimetic_learning
  src/mocap/marker_sequence.cpp
  src/mocap/marker_set.cpp
  src/mocap/features.cpp
  src/mocap/synthetic_body.cpp
  src/mocap/synthetic_motions.cpp
  src/mocap/synthetic_human.cpp
  src/mocap/recording.cpp
  src/mocap/c3d_reader.cpp
  src/mocap/c3d_writer.cpp
  src/mocap/c3d_parameters.cpp
  src/mocap/trc_reader.cpp
  src/mocap/asf_reader.cpp
  src/mocap/amc_reader.cpp
  src/mocap/asf_kinematics.cpp
  src/mocap/virtual_markers.cpp
  src/imitation/imitation.cpp
  src/imitation/retargeting_calibration.cpp
  src/contact/high_five.cpp
  src/contact/person_geometry.cpp
  src/contact/primitive_references.cpp
  src/interaction/hand_correspondence.cpp
  src/interaction/interaction_primitives.cpp
  src/interaction/paper_interactions.cpp
  src/interaction/motion_layer.cpp
  src/interaction/interaction_tracker.cpp
  src/interaction/rest_detector.cpp
  src/interaction/return_detector.cpp
  src/interaction/active_involvement.cpp
  src/hmm/chain.cpp
  src/hmm/gaussian_hmm.cpp
  src/hmm/full_covariance.cpp
  src/hmm/discrete_hmm.cpp
  src/hmm/model_file.cpp
  src/io/atomic_file.cpp
  src/hmm/generation.cpp
  src/hmm/observations.cpp
  src/hmm/online_recognizer.cpp
  src/hmm/extension.cpp
)
add_library(mimetic::learning ALIAS mimetic_learning)
# Their own file-local require() and kDt: compiled on their own in unity builds.
mimetic_no_unity(src/hmm/discrete_hmm.cpp src/hmm/extension.cpp src/hmm/online_recognizer.cpp
  src/interaction/motion_layer.cpp src/contact/primitive_references.cpp)
mimetic_precompile(mimetic_learning <Eigen/Dense>)
target_include_directories(mimetic_learning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mimetic_learning PUBLIC mimetic::control mimetic::model_loader
  PRIVATE mimetic_warnings)
target_compile_definitions(mimetic_learning PRIVATE
  MIMETIC_SOURCE_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
