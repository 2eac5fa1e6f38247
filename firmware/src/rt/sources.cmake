# Real-time plumbing of the 2 ms loop (firmware/src/rt): lock-free buffers, latency statistics,
# the periodic thread and its setup, the black-box recorder (crash-safe file writes
# are mimetic::learning's io/atomic_file).
find_package(Threads REQUIRED)
target_sources(mimetic_firmware PRIVATE
  src/rt/black_box.cpp
  src/rt/cold_cache_clock.cpp
  src/rt/cpu_keeper.cpp
  src/rt/interference_map.cpp
  src/rt/latency_histogram.cpp
  src/rt/periodic_thread.cpp
  src/rt/rt_setup.cpp
  src/rt/tick_clock.cpp
)
target_link_libraries(mimetic_firmware PUBLIC Threads::Threads)
