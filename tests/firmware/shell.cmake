# The serial diagnostics shell (firmware/src/shell, issue 9): commands, line assembly, and the
# shell over real ptys and a real terminal client (socat, if installed).
mimetic_add_test(test_fw_shell unit
  test_shell_commands.cpp
  test_shell_line.cpp
  test_shell_serial.cpp
)
target_link_libraries(test_fw_shell PRIVATE mimetic::firmware)
