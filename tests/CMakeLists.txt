# Tests: one GoogleTest binary per module. ctest labels:
#   unit      self-contained, no external data
#   realdata  reads ../shared/data (MIMETIC_DATA_DIR); skips with a printed reason if absent
#   hil       hardware-in-loop on a kernel vcan inside user-mode Linux (issue 7)
#   integration  whole-daemon sessions (dev build only in tools/test-all.sh)
#   slow      long statistical runs, also unit or realdata (dev build only)
#   package   the Debian package and the systemd unit, also unit (dev build only)
find_package(GTest REQUIRED)
find_package(orocos_kdl REQUIRED)
include(GoogleTest)

# Orocos KDL, the kinematics oracle, in a shared library of its own: Debian's libkdl is built for
# baseline x86-64 (Eigen aligned to 16 bytes) and its headers hold Eigen objects that libkdl
# allocates, while release builds our code with -march=native (64 bytes on AVX-512). The one TU
# that includes KDL gets libkdl's Eigen alignment and hidden symbols (its Eigen instantiations
# never merge with ours); everything else sees plain data only (support/kdl_oracle.hpp).
add_library(mimetic_kdl_oracle SHARED support/kdl_oracle.cpp)
target_include_directories(mimetic_kdl_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(mimetic_kdl_oracle PRIVATE MIMETIC_KDL_ORACLE_BUILD
  EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MAX_STATIC_ALIGN_BYTES=16)
set_target_properties(mimetic_kdl_oracle PROPERTIES CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(mimetic_kdl_oracle PRIVATE ${orocos_kdl_LIBRARIES} Eigen3::Eigen
  urdfdom::urdfdom_model mimetic_warnings)
# Executables linking the oracle keep their Eigen code from libkdl (support/kdl_oracle_exe.map).
target_link_options(mimetic_kdl_oracle INTERFACE
  "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/support/kdl_oracle_exe.map")
set_property(TARGET mimetic_kdl_oracle PROPERTY INTERFACE_LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/support/kdl_oracle_exe.map)

add_library(mimetic_test_support STATIC
  support/alloc_guard.cpp
  support/paths.cpp
  support/mini_robot.cpp
  support/robots.cpp
  support/kdl_compare.cpp
)
target_include_directories(mimetic_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(mimetic_test_support PUBLIC mimetic::control mimetic::model_loader
  mimetic_kdl_oracle urdfdom::urdfdom_model GTest::gtest PRIVATE mimetic_warnings)
target_compile_definitions(mimetic_test_support PRIVATE
  MIMETIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" MIMETIC_TEST_DATA_DIR="${MIMETIC_DATA_DIR}")
# Every test binary reuses this one precompiled header (with MIMETIC_PCH): compiled once.
mimetic_precompile(mimetic_test_support <Eigen/Dense> <gtest/gtest.h>)

# How the GoogleTest binaries become ctest tests. 0 (dev): one ctest test per gtest test, found
# after the build (gtest_discover_tests). N > 0 (the asan preset): each binary runs as N shards
# (GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX): an instrumented process takes about 0.2 s to start,
# which over a thousand tests is minutes of CPU. A failing shard prints which of its tests failed.
set(MIMETIC_TEST_SHARDS 0 CACHE STRING "0: a ctest test per gtest test; N: each test binary as N shards")

# mimetic_add_test(NAME LABEL sources... [WHOLE_SUITES suite...] [SLOW_SUITES suite...])
# Each test of the binary is a ctest test of its own (or runs in one of its shards), except the
# suites in WHOLE_SUITES: each of those runs as one ctest test (one process), so the trained models
# its tests share (function-local statics) are trained once rather than once per test (under ASan
# a training takes about 20 s). SLOW_SUITES run whole too and are also labelled `slow`: the long
# statistical runs (recognition tables, real clips through the whole controller, the interaction
# experiment's full-size trainings) whose code the shorter tests exercise; the ASan pass of
# tools/test-all.sh leaves them out (under ASan, ActiveInvolvement took 266 s, MotionLayer 162 s).
function(mimetic_add_test name label)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "WHOLE_SUITES;SLOW_SUITES")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  if(MIMETIC_PCH)
    target_precompile_headers(${name} REUSE_FROM mimetic_test_support)
  endif()
  target_link_libraries(${name} PRIVATE mimetic_test_support GTest::gtest_main mimetic_warnings)
  set(skipped "\\[  SKIPPED \\]")
  set(whole "")
  foreach(suite IN LISTS arg_WHOLE_SUITES arg_SLOW_SUITES)
    set(labels ${label})
    if(suite IN_LIST arg_SLOW_SUITES)
      list(APPEND labels slow)
    endif()
    add_test(NAME ${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    set_tests_properties(${suite} PROPERTIES LABELS "${labels}" SKIP_REGULAR_EXPRESSION "${skipped}")
    list(APPEND whole "${suite}.*")
  endforeach()
  set(rest "")
  if(whole)
    list(JOIN whole ":" patterns)
    set(rest "-${patterns}")
  endif()
  if(MIMETIC_TEST_SHARDS GREATER 0)
    math(EXPR last "${MIMETIC_TEST_SHARDS} - 1")
    foreach(shard RANGE ${last})
      set(test ${name}.shard${shard})
      if(rest)
        add_test(NAME ${test} COMMAND ${name} --gtest_filter=${rest})
      else()
        add_test(NAME ${test} COMMAND ${name})
      endif()
      # No SKIP_REGULAR_EXPRESSION: one skipped test would mark the whole shard skipped.
      set_tests_properties(${test} PROPERTIES LABELS ${label} ENVIRONMENT
        "GTEST_TOTAL_SHARDS=${MIMETIC_TEST_SHARDS};GTEST_SHARD_INDEX=${shard}")
    endforeach()
  else()
    set(filter "")
    if(rest)
      set(filter TEST_FILTER "${rest}")
    endif()
    gtest_discover_tests(${name} ${filter} PROPERTIES LABELS ${label}
      SKIP_REGULAR_EXPRESSION "${skipped}" DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

mimetic_add_test(test_control unit
  control/test_se3.cpp
  control/test_kinematics.cpp
  control/test_horn.cpp
  control/test_kdl_oracle.cpp
  control/test_no_alloc.cpp
  control/test_marker_controller.cpp
  control/test_balancer.cpp
  control/test_impedance.cpp
  control/test_external_torque.cpp
  control/test_hand_spring.cpp
  control/test_homing.cpp
  control/test_contact_motion.cpp
  control/test_standing_base.cpp
)
mimetic_add_test(test_loader unit
  loader/test_yaml_node.cpp
  loader/test_urdf_errors.cpp
  loader/test_robot_yaml_errors.cpp
)
mimetic_add_test(test_mocap unit
  learning/test_c3d.cpp
  learning/test_trc.cpp
  learning/test_asf_amc.cpp
  learning/test_marker_set.cpp
  learning/test_features.cpp
  learning/test_synthetic_human.cpp
)
target_link_libraries(test_mocap PRIVATE mimetic::learning)
mimetic_no_unity(learning/test_asf_amc.cpp learning/test_features.cpp
  learning/test_synthetic_human.cpp)
mimetic_add_test(test_hmm unit
  learning/test_hmm.cpp
  learning/test_hmm_synthetic.cpp
  learning/test_hmm_generation.cpp
  learning/test_hmm_full_covariance.cpp
  learning/test_online_recognizer.cpp
  learning/test_hmm_extension.cpp
  learning/test_discrete_hmm.cpp
  learning/test_model_file.cpp
  SLOW_SUITES HmmSynthetic
)
target_link_libraries(test_hmm PRIVATE mimetic::learning)
mimetic_no_unity(learning/test_hmm_generation.cpp learning/test_discrete_hmm.cpp
  learning/test_online_recognizer.cpp)
mimetic_add_test(test_realdata_mocap realdata
  learning/test_realdata_c3d.cpp
  learning/test_realdata_text_formats.cpp
)
target_link_libraries(test_realdata_mocap PRIVATE mimetic::learning)
mimetic_add_test(test_hal unit
  hal/test_mocap_stream.cpp
  hal/test_mocap_receiver.cpp
  hal/test_can_channel.cpp
  hal/test_frame_queue.cpp
  hal/test_csp_bus.cpp
)
target_link_libraries(test_hal PRIVATE mimetic::hal)
# CANopen / CiA 402 / ATI NETCANOEM codecs and bus planning (issue 7): pure, no sockets.
mimetic_add_test(test_canopen unit
  hal/test_canopen_codecs.cpp
  hal/test_canopen_cia402.cpp
  hal/test_canopen_units.cpp
  hal/test_ft_netcanoem.cpp
  hal/test_bus_config.cpp
)
target_link_libraries(test_canopen PRIVATE mimetic::hal)
mimetic_add_test(test_tools unit
  tools/test_mocap_cli.cpp
  tools/test_hmm_cli.cpp
)
target_link_libraries(test_tools PRIVATE mimetic::hal mimetic::learning)
target_compile_definitions(test_tools PRIVATE MIMETIC_TOOL="$<TARGET_FILE:mimetic>")
add_dependencies(test_tools mimetic)
mimetic_add_test(test_realdata_imitation realdata
  learning/test_realdata_imitation.cpp
  SLOW_SUITES Clips/RealImitation
)
target_link_libraries(test_realdata_imitation PRIVATE mimetic::learning)
mimetic_add_test(test_contact unit
  learning/test_high_five.cpp
  learning/test_primitive_references.cpp
)
# Mimetic communication (issue 8): hand correspondence, interaction primitives, the strategy.
mimetic_add_test(test_interaction unit
  learning/test_hand_correspondence.cpp
  learning/test_interaction_primitives.cpp
  learning/test_motion_layer.cpp
  learning/test_interaction_tracker.cpp
  learning/test_rest_detector.cpp
  learning/test_return_detector.cpp
  learning/test_active_involvement.cpp
  SLOW_SUITES MotionLayer ActiveInvolvement
)
target_link_libraries(test_interaction PRIVATE mimetic::learning)
set_target_properties(test_interaction PROPERTIES UNITY_BUILD OFF)  # a helper clash in each file
target_link_libraries(test_contact PRIVATE mimetic::learning)
mimetic_add_test(test_realdata_hmm realdata
  learning/test_realdata_hmm.cpp
  SLOW_SUITES RealdataHmm
)
target_link_libraries(test_realdata_hmm PRIVATE mimetic::learning)
mimetic_add_test(test_realdata_robots realdata
  control/test_realdata_jvrc1.cpp
)

# The tool's contract: exit status and messages of `mimetic model check`.
add_test(NAME cli.model_check_default
  COMMAND mimetic model check ${CMAKE_SOURCE_DIR}/config/robots/default.yaml)
set_tests_properties(cli.model_check_default PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "mass [0-9.]+ kg")
add_test(NAME cli.model_check_missing_file
  COMMAND mimetic model check ${CMAKE_SOURCE_DIR}/config/robots/no_such_robot.yaml)
set_tests_properties(cli.model_check_missing_file PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli.model_check_missing_file_message
  COMMAND mimetic model check ${CMAKE_SOURCE_DIR}/config/robots/no_such_robot.yaml)
set_tests_properties(cli.model_check_missing_file_message PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "no_such_robot.yaml: cannot open the file")

add_test(NAME cli.model_check_can_default
  COMMAND mimetic model check ${CMAKE_SOURCE_DIR}/config/robots/default.yaml
          --can ${CMAKE_SOURCE_DIR}/config/can/default.yaml)
set_tests_properties(cli.model_check_can_default PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "12 buses, 30 drives, 2 F/T sensors")

add_test(NAME cli.experiment_high_five
  COMMAND mimetic experiment high-five --robot ${CMAKE_SOURCE_DIR}/config/robots/default.yaml
          -o ${CMAKE_BINARY_DIR}/cli_high_five)
set_tests_properties(cli.experiment_high_five PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "palms touched: yes")

add_test(NAME cli.mocap_info_unreadable
  COMMAND mimetic mocap info ${CMAKE_SOURCE_DIR}/config/robots/default.urdf.c3d)
set_tests_properties(cli.mocap_info_unreadable PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli.mocap_info_message
  COMMAND mimetic mocap info ${CMAKE_SOURCE_DIR}/README.md)
set_tests_properties(cli.mocap_info_message PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "README.md': unknown recording type")
add_test(NAME cli.mocap_info_synthetic
  COMMAND mimetic mocap info synthetic:high_ten:4)
set_tests_properties(cli.mocap_info_synthetic PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "marker set upper_body_20: 24 of 24 mapped")

add_test(NAME cli.imitate_synthetic
  COMMAND mimetic imitate synthetic:right_hand_high_five:3 --robot ${CMAKE_SOURCE_DIR}/config/robots/default.yaml
          -o ${CMAKE_BINARY_DIR}/cli_imitate --dropout 0.1)
set_tests_properties(cli.imitate_synthetic PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "state finite: yes")
# The experiment of sec. 6.4 in virtual time: one simulated minute of the firmware with the partner.
add_test(NAME cli.experiment_interaction
  COMMAND mimetic experiment interaction --minutes 1 --seed 2 -o ${CMAKE_BINARY_DIR}/cli_interaction)
set_tests_properties(cli.experiment_interaction PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "with the cooperative answer \\(interaction recognized\\): [1-9]")
# --cold-ticks: the caches and the TLB emptied before every one of the 3000 ticks.
add_test(NAME cli.experiment_interaction_cold_ticks
  COMMAND mimetic experiment interaction --minutes 0.1 --seed 2 --cold-ticks)
set_tests_properties(cli.experiment_interaction_cold_ticks PROPERTIES LABELS integration
  PASS_REGULAR_EXPRESSION "cold ticks: [1-9][0-9]+ waits emptied")
add_test(NAME cli.imitate_bad_robot
  COMMAND mimetic imitate synthetic:squat --robot ${CMAKE_SOURCE_DIR}/config/robots/README.md -o ${CMAKE_BINARY_DIR}/cli_bad)
set_tests_properties(cli.imitate_bad_robot PROPERTIES LABELS unit WILL_FAIL TRUE)

# The CAN master (RobotIo) against the plant emulator on in-process buses (issue 7).
mimetic_add_test(test_robot_io unit hal/test_robot_io.cpp)
target_link_libraries(test_robot_io PRIVATE mimetic::hal mimetic::plant)
add_subdirectory(plant)  # the CAN device emulator (tools/plant)
add_subdirectory(firmware)  # the firmware runtime (issue 9)
add_subdirectory(hil)  # label hil: SocketCAN on vcan inside user-mode Linux (tests/hil/run-in-uml.sh)
if(MIMETIC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# Oracle tests against GHMM and pomegranate (tests/oracle); skipped without GHMM and LAPACKE.
find_library(MIMETIC_GHMM_LIBRARY ghmm)
find_path(MIMETIC_GHMM_INCLUDE_DIR ghmm/ghmm.h)
find_library(MIMETIC_LAPACKE_LIBRARY lapacke)
if(MIMETIC_GHMM_LIBRARY AND MIMETIC_GHMM_INCLUDE_DIR AND MIMETIC_LAPACKE_LIBRARY)
  add_subdirectory(oracle)
else()
  message(STATUS "GHMM or LAPACKE not found: skipping the HMM oracle tests (tests/oracle)")
endif()
