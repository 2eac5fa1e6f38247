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
# Against GHMM (tests/oracle; bench_hmm_oracles.cpp). Same cache variables as tests/CMakeLists.txt,
# which adds this directory before its own find_library calls. lapack_shim.cpp is compiled into
# the executable (in a static library the linker would drop it).
find_library(MIMETIC_GHMM_LIBRARY ghmm)
find_path(MIMETIC_GHMM_INCLUDE_DIR ghmm/ghmm.h)
find_library(MIMETIC_LAPACKE_LIBRARY lapacke)
if(MIMETIC_GHMM_LIBRARY AND MIMETIC_GHMM_INCLUDE_DIR AND MIMETIC_LAPACKE_LIBRARY)
  set(_oracle_dir ${CMAKE_CURRENT_SOURCE_DIR}/../oracle)
  add_executable(bench_hmm_oracles bench_hmm_oracles.cpp ${_oracle_dir}/ghmm_support.cpp
    ${_oracle_dir}/lapack_shim.cpp)
  target_include_directories(bench_hmm_oracles PRIVATE ${_oracle_dir} ${MIMETIC_GHMM_INCLUDE_DIR})
  target_link_libraries(bench_hmm_oracles PRIVATE mimetic::learning ${MIMETIC_GHMM_LIBRARY}
    ${MIMETIC_LAPACKE_LIBRARY} benchmark::benchmark mimetic_warnings)
endif()
add_executable(bench_hal bench_hal.cpp)
target_link_libraries(bench_hal PRIVATE mimetic::hal benchmark::benchmark mimetic_warnings)
target_compile_definitions(bench_hal PRIVATE MIMETIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The symbolic layer per mocap frame and the decision latency (issue 8), on the session's models.
add_executable(bench_symbolic bench_symbolic.cpp)
target_link_libraries(bench_symbolic PRIVATE mimetic::firmware benchmark::benchmark mimetic_warnings)
target_compile_definitions(bench_symbolic PRIVATE MIMETIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The machine's floor under the loop's timings (issue 9): time taken from a spinning thread, the
# price of a system call, the compute of a fixed-work tick on the loop's machinery.
add_executable(bench_machine bench_machine.cpp)
target_link_libraries(bench_machine PRIVATE mimetic::firmware benchmark::benchmark mimetic_warnings)
