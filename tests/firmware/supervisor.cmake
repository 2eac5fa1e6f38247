# Supervisor part of the firmware (issue 9): state machine, transition log, monitors and the
# marker software safety layer.
mimetic_add_test(test_fw_supervisor unit
  test_supervisor_state_machine.cpp
  test_supervisor_monitors.cpp
  test_supervisor_marker_plausibility.cpp
)
target_link_libraries(test_fw_supervisor PRIVATE mimetic::firmware)
