cmake_minimum_required(VERSION 3.25)
project(mimetic VERSION 0.1.0 LANGUAGES CXX)

# mimetic: real-time firmware for mimetic communication with compliant contact
# (Lee, Ott, Nakamura, IJRR 2010). One library per folder; see README.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MIMETIC_WERROR "Treat warnings as errors" OFF)
option(MIMETIC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MIMETIC_BUILD_TESTS "Build the tests" ON)
option(MIMETIC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Eigen's runtime malloc check (set_is_malloc_allowed) must be compiled into every
# translation unit or none, so it is a project-wide switch, on in dev and CI builds.
option(MIMETIC_EIGEN_MALLOC_CHECK "Compile Eigen with EIGEN_RUNTIME_NO_MALLOC" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(CLI11 REQUIRED)

add_library(mimetic_warnings INTERFACE)
target_compile_options(mimetic_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion
  -Wno-sign-conversion -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(MIMETIC_WERROR)
  target_compile_options(mimetic_warnings INTERFACE -Werror)
endif()
# GCC 12 at -O3 -march=native reports false array-bounds / (maybe-)uninitialized warnings inside
# Eigen's AVX-512 kernels and -Wrestrict ones in std::string (GCC bug 105329); silenced for that
# compiler in Release only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mimetic_warnings INTERFACE
    $<$<CONFIG:Release>:-Wno-array-bounds -Wno-uninitialized -Wno-maybe-uninitialized -Wno-stringop-overflow -Wno-restrict>)
endif()
if(MIMETIC_EIGEN_MALLOC_CHECK)
  add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
endif()
# UBSan without its null, alignment and vptr checks: they instrument every pointer access and
# member call, a fifth of a clean ASan build's CPU time (the control library's batch 127 -> 107 s),
# and add little here: ASan reports a null access as the SEGV it is, x86-64 reads misaligned
# scalars correctly (the parsers copy bytes with memcpy, nothing casts a buffer to a wider type),
# and vptr checks the dynamic type behind calls through the few interfaces (no dynamic_cast).
if(MIMETIC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment,vptr
    -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=null,alignment,vptr)
endif()

# Precompiled headers (the asan preset): parsing Eigen and GoogleTest costs a second or two of CPU
# in every translation unit, a good part of a clean build on two cores. `mimetic_precompile(target
# headers...)` precompiles the common standard headers plus the given ones. Off in dev and release:
# there every file must include what it uses, and GCC 12 reports false -Warray-bounds in
# std::string code that comes from a precompiled header (the asan preset does not report warnings;
# dev enforces them).
option(MIMETIC_PCH "Precompile Eigen, GoogleTest and the common standard headers" OFF)
set(MIMETIC_PCH_STANDARD <algorithm> <array> <cmath> <cstdint> <functional> <memory> <optional>
  <span> <string> <string_view> <vector>)
function(mimetic_precompile target)
  if(MIMETIC_PCH)
    target_precompile_headers(${target} PRIVATE ${MIMETIC_PCH_STANDARD} ${ARGN})
  endif()
endfunction()

# Unity builds (the asan preset): each target's sources compiled in batches of up to 12 per
# translation unit, so Eigen's templates are instantiated and instrumented once per batch rather
# than once per file: half of a clean ASan build's CPU time on two cores. Off in dev and release,
# where every file must compile on its own. Sources whose file-local helpers share a name with
# another file's (`require`, `kDt`, ...) are left out of the batches with mimetic_no_unity(), test
# binaries with several such helpers are built file by file (UNITY_BUILD OFF).
option(MIMETIC_UNITY "Compile each target's sources in batches (unity build)" OFF)
if(MIMETIC_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 12)
endif()
# mimetic_no_unity(sources...): these files of the current directory compile on their own.
function(mimetic_no_unity)
  set_source_files_properties(${ARGN} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endfunction()

# Where the real recordings and robot models live (tests label `realdata` skip without it).
set(MIMETIC_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Shared real data folder")

add_subdirectory(control)
add_subdirectory(learning)
add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(tools)

if(MIMETIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Style checks: `cmake --build build --target format-check` (clang-format, no changes made)
# and `--target tidy` (clang-tidy on the project's sources with .clang-tidy).
file(GLOB_RECURSE MIMETIC_ALL_SOURCES CONFIGURE_DEPENDS
  control/*.cpp control/*.hpp learning/*.cpp learning/*.hpp hal/*.cpp hal/*.hpp
  firmware/*.cpp firmware/*.hpp tools/*.cpp tools/*.hpp tests/*.cpp tests/*.hpp)
find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
find_program(CLANG_TIDY NAMES clang-tidy clang-tidy-14)
if(CLANG_FORMAT)
  add_custom_target(format-check COMMAND ${CLANG_FORMAT} --dry-run --Werror ${MIMETIC_ALL_SOURCES}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} COMMENT "clang-format check")
  add_custom_target(format COMMAND ${CLANG_FORMAT} -i ${MIMETIC_ALL_SOURCES}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} COMMENT "clang-format apply")
endif()
# run-clang-tidy (same package) runs one clang-tidy per core over the compilation database:
# about half the serial time on two cores. The regex selects the project's own .cpp files
# outside tests/.
find_program(RUN_CLANG_TIDY NAMES run-clang-tidy run-clang-tidy-14)
include(ProcessorCount)
ProcessorCount(MIMETIC_TIDY_JOBS)
if(MIMETIC_TIDY_JOBS EQUAL 0)
  set(MIMETIC_TIDY_JOBS 1)
endif()
if(CLANG_TIDY AND RUN_CLANG_TIDY)
  add_custom_target(tidy COMMAND ${RUN_CLANG_TIDY} -clang-tidy-binary ${CLANG_TIDY}
    -p ${CMAKE_BINARY_DIR} -j ${MIMETIC_TIDY_JOBS} -quiet
    "^${CMAKE_SOURCE_DIR}/(control|learning|hal|firmware|tools)/.*[.]cpp$"
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} COMMENT "clang-tidy check (${MIMETIC_TIDY_JOBS} jobs)"
    VERBATIM)
  # CI's run: only the translation units changed since the commit in .ci/tidy-baseline (the script
  # falls back to the full run above when it cannot tell).
  add_custom_target(tidy-changed COMMAND ${CMAKE_COMMAND} -E env RUN_CLANG_TIDY=${RUN_CLANG_TIDY}
    CLANG_TIDY=${CLANG_TIDY} ${CMAKE_SOURCE_DIR}/tools/tidy-changed.sh ${CMAKE_BINARY_DIR}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} COMMENT "clang-tidy, changed since .ci/tidy-baseline"
    USES_TERMINAL VERBATIM)
elseif(CLANG_TIDY)
  set(MIMETIC_TIDY_SOURCES ${MIMETIC_ALL_SOURCES})
  list(FILTER MIMETIC_TIDY_SOURCES INCLUDE REGEX "\\.cpp$")
  list(FILTER MIMETIC_TIDY_SOURCES EXCLUDE REGEX "/tests/")
  add_custom_target(tidy COMMAND ${CLANG_TIDY} -p ${CMAKE_BINARY_DIR} --quiet ${MIMETIC_TIDY_SOURCES}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} COMMENT "clang-tidy check")
endif()
include(firmware/packaging/package.cmake)
