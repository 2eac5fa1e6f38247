# The firmware daemon mimeticd (firmware/src/daemon): its configuration (schema mimetic-daemon/1).
mimetic_add_test(test_fw_daemon unit test_daemon_config.cpp test_demonstration_recorder.cpp
  test_partner_arm_reach.cpp test_mocap_thread.cpp test_world_thread.cpp)
target_link_libraries(test_fw_daemon PRIVATE mimetic::firmware)
# mimeticd --sim end to end: a 30 s session in real time with the shell read through its pty.
# Label `integration`: a real-time run of the whole daemon; tools/test-all.sh runs it in the dev
# build only (under ASan it takes 70 s and adds nothing test_fw_loop does not check there).
mimetic_add_test(test_fw_session integration test_daemon_session.cpp)
target_link_libraries(test_fw_session PRIVATE mimetic::firmware)
# The 2 ms tick allocates nothing and takes no lock: the --sim stack on a virtual clock, with the
# allocation guard and the lock counter (support/lock_counter.cpp interposes the pthread, semaphore
# and futex entry points, so it lives in this binary only, not in the shared test support).
mimetic_add_test(test_fw_loop unit test_daemon_loop.cpp ../support/lock_counter.cpp)
# The interposer defines __cxa_guard_acquire, which a precompiled header with a function-local
# static has already declared (with another integer type): it compiles from its own includes.
set_source_files_properties(../support/lock_counter.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(test_fw_loop PRIVATE mimetic::firmware ${CMAKE_DL_LIBS})
