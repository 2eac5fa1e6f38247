# The firmware daemon mimeticd (firmware/src/daemon): its configuration (schema mimetic-daemon/1).
mimetic_add_test(test_fw_daemon unit test_daemon_config.cpp)
target_link_libraries(test_fw_daemon PRIVATE mimetic::firmware)
