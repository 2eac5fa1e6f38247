# Google Benchmark programs (not run by ctest: timings are not tests). Build with the
# `release` preset for the figures quoted in issues.
find_package(benchmark REQUIRED)
add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE mimetic_test_support benchmark::benchmark
  mimetic_warnings)
add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE mimetic_test_support benchmark::benchmark mimetic_warnings)
add_executable(bench_mocap bench_mocap.cpp)
target_link_libraries(bench_mocap PRIVATE mimetic_test_support mimetic::learning mimetic::hal
  benchmark::benchmark_main mimetic_warnings)
add_executable(bench_hmm bench_hmm.cpp)
target_link_libraries(bench_hmm PRIVATE mimetic::learning benchmark::benchmark_main mimetic_warnings)
