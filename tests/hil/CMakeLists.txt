# Hardware-in-loop tests (issue 7): the SocketCAN channel on real kernel vcan interfaces.
#   test_hil_socketcan   label `hil`: skips outside the UML guest (no vcan), saying how to run it
#   test_hil_robot       label `hil`: the CAN master against the mimetic-plant process
#   test_hil_session     label `hil`: mimeticd's session against the mimetic-plant process
#   hil.uml              labels `hil;uml`: boots user-mode Linux with vcan0-3 and runs the label
#                        `hil` tests inside (excluding `uml`), so plain `ctest` and `ctest -L hil`
#                        really exercise them. tests/hil/run-in-uml.sh BUILD_DIR does the same by hand.
if(MIMETIC_SANITIZE)
  # AddressSanitizer cannot run inside user-mode Linux (its shadow memory is larger than a UML
  # process's address space), so here the HIL binary is built with UBSan only, from the CAN
  # sources themselves rather than the ASan-instrumented mimetic::hal.
  file(GLOB MIMETIC_HIL_CAN_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/hal/src/can/*.cpp)
  add_executable(test_hil_socketcan test_hil_socketcan.cpp ${MIMETIC_HIL_CAN_SOURCES})
  mimetic_no_unity(test_hil_socketcan.cpp)
  target_include_directories(test_hil_socketcan PRIVATE ${PROJECT_SOURCE_DIR}/hal/include)
  target_compile_options(test_hil_socketcan PRIVATE -fno-sanitize=address)
  target_link_options(test_hil_socketcan PRIVATE -fno-sanitize=address)
  target_link_libraries(test_hil_socketcan PRIVATE GTest::gtest_main mimetic_warnings)
  gtest_discover_tests(test_hil_socketcan PROPERTIES LABELS hil
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" DISCOVERY_TIMEOUT 60)
  # test_hil_robot needs the whole HAL, the loader and the mimetic-plant binary, all ASan-built
  # here: it runs from the dev build only.
else()
  mimetic_add_test(test_hil_socketcan hil test_hil_socketcan.cpp)
  target_link_libraries(test_hil_socketcan PRIVATE mimetic::hal)
  # The CAN master against the mimetic-plant process on the default robot's buses (can0..11).
  # 5000 lock-step cycles take about 70 s in user-mode Linux on an idle 2-core host and 110 s
  # on a loaded one: more than the guest's default per-test timeout of 120 s allows for.
  add_executable(test_hil_robot test_hil_robot.cpp)
  target_link_libraries(test_hil_robot PRIVATE mimetic_test_support GTest::gtest_main
    mimetic_warnings mimetic::hal mimetic::plant)
  gtest_discover_tests(test_hil_robot PROPERTIES LABELS hil TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" DISCOVERY_TIMEOUT 60)
  target_compile_definitions(test_hil_robot PRIVATE MIMETIC_PLANT="$<TARGET_FILE:mimetic-plant>"
    MIMETIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_hil_robot mimetic-plant)
  # mimeticd's whole session against the mimetic-plant process on five CAN FD buses
  # (canfd0..4): 30 s simulated, lock-step, about four minutes in user-mode Linux (a cycle takes
  # about 15 ms there), so its label is `hil-long` (`-L hil` matches it): hil.uml leaves it out
  # unless MIMETIC_HIL_LONG=1.
  add_executable(test_hil_session test_hil_session.cpp)
  target_link_libraries(test_hil_session PRIVATE GTest::gtest_main mimetic_warnings mimetic::plant)
  gtest_discover_tests(test_hil_session PROPERTIES LABELS hil-long TIMEOUT 900
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" DISCOVERY_TIMEOUT 60)
  target_compile_definitions(test_hil_session PRIVATE MIMETIC_PLANT="$<TARGET_FILE:mimetic-plant>"
    MIMETIC_DAEMON="$<TARGET_FILE:mimeticd>" MIMETIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_hil_session mimetic-plant mimeticd)
endif()

add_test(NAME hil.uml COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-in-uml.sh ${CMAKE_BINARY_DIR})
# RUN_SERIAL: the guest's CANopen heartbeats run on real time, and a test beside it that takes a
# core with SCHED_FIFO threads (the daemon session) stalls the guest past the consumer time (seen
# in CI: every drive reported heartbeat loss). Alone it has a core; tools/test-all.sh's SCHED_IDLE
# build only takes what it leaves.
set_tests_properties(hil.uml PROPERTIES LABELS "hil;uml" TIMEOUT 700 SKIP_RETURN_CODE 77
  RUN_SERIAL TRUE)
