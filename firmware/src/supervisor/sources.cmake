# mimetic::firmware / supervisor: the state machine, its transition log, the per-tick monitors
# and the marker software safety layer (pure logic, real-time safe).
target_sources(mimetic_firmware PRIVATE
  src/supervisor/supervisor_types.cpp
  src/supervisor/transition_log.cpp
  src/supervisor/supervisor.cpp
  src/supervisor/monitors.cpp
  src/supervisor/marker_plausibility.cpp
)
target_link_libraries(mimetic_firmware PUBLIC Eigen3::Eigen)
# lowBits() and positiveFinite() of its own, as monitors.cpp has (unity builds).
mimetic_no_unity(src/supervisor/marker_plausibility.cpp)
