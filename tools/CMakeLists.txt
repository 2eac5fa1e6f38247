# Command-line tools: `mimetic` (one binary, subcommands per domain).
add_subdirectory(mimetic)
# `mimetic-plant`: emulator of the robot's CAN devices (CiA 402 drives, ATI F/T sensors).
add_subdirectory(plant)
