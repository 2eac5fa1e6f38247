# The serial diagnostics shell (firmware/src/shell, issue 9): command parser, line assembler,
# serial device / pty handling and the non-blocking service loop.
target_sources(mimetic_firmware PRIVATE
  src/shell/backend.cpp
  src/shell/line_assembler.cpp
  src/shell/shell.cpp
  src/shell/serial_port.cpp
  src/shell/shell_server.cpp
)
target_link_libraries(mimetic_firmware PUBLIC util)  # openpty
