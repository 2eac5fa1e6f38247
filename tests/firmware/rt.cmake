# Real-time plumbing (firmware/src/rt): buffers, histogram, overrun policy, periodic thread,
# setup reports, black box and atomic files. No assertion depends on timing.
mimetic_add_test(test_fw_rt unit
  test_rt_spsc_ring.cpp
  test_rt_latest_value.cpp
  test_rt_latency_histogram.cpp
  test_rt_overrun_policy.cpp
  test_rt_periodic_thread.cpp
  test_rt_setup.cpp
  test_rt_cpu_keeper.cpp
  test_rt_interference_map.cpp
  test_rt_phase_profile.cpp
  test_rt_atomic_file.cpp
  test_rt_black_box.cpp
  test_rt_cold_cache_clock.cpp
  test_rt_no_alloc.cpp
)
target_link_libraries(test_fw_rt PRIVATE mimetic::firmware)
