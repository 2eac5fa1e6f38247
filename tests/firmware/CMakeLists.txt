# Firmware runtime tests (issue 9), one binary per part; each part's file defines its binary.
include(rt.cmake OPTIONAL)
include(supervisor.cmake OPTIONAL)
include(shell.cmake OPTIONAL)
include(daemon.cmake OPTIONAL)
include(package.cmake OPTIONAL)
