#!/usr/bin/env bash
# Builds mimetic and runs every test, from a fresh Debian 12 machine: installs the
# dependencies, builds the `dev` preset (warnings as errors) and the `asan` preset
# (AddressSanitizer + UBSan), runs all ctest labels (unit, realdata, hil, integration, slow,
# package) in dev and all but integration, slow and package in asan, and checks formatting and
# clang-tidy (tools/tidy-changed.sh: the translation units changed since the baseline in
# .ci/tidy-baseline; a full run is `cmake --build build/dev --target tidy`). Exit status 0 means
# everything passed.
#
# On two cores the tests leave CPU idle (the daemon session runs in real time, the package tests
# wait on dpkg, the last tests of a run leave a core free), so the next compute-bound step runs
# beside them under SCHED_IDLE: the asan build beside the dev tests, clang-tidy beside the asan
# tests. SCHED_IDLE work only gets the CPU no test wants. The HIL suites run alone (below), but
# for mimeticd's lock-step HIL session, which runs beside the asan tests.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MIMETIC_JOBS:-$(nproc)}
logs=build/ci-logs

tools/setup-deps.sh
mkdir -p "$logs"

# stage TEXT: a heading with the time since the start, so a slow step shows in the log.
stage() { echo "== $* [${SECONDS} s]"; }

declare -A pids
# A failing step ends the script; the background steps (each its own process group) end with it.
trap 'for p in "${pids[@]}"; do kill -- "-$p" 2>/dev/null || true; done' EXIT

# background NAME COMMAND...: runs COMMAND under SCHED_IDLE, its output in $logs/NAME.log.
background() {
  local name=$1
  shift
  setsid chrt --idle 0 nice -n 19 "$@" >"$logs/$name.log" 2>&1 &
  pids[$name]=$!
}

# beside NAME COMMAND...: as background, at normal priority (a share of the CPU, not leftovers).
beside() {
  local name=$1
  shift
  setsid "$@" >"$logs/$name.log" 2>&1 &
  pids[$name]=$!
}

# finish NAME: waits for the background step NAME, prints its output, fails if it failed.
finish() {
  local name=$1 status=0
  wait "${pids[$name]}" || status=$?
  unset "pids[$name]"
  cat "$logs/$name.log"
  if [ "$status" -ne 0 ]; then
    stage "$name failed (exit $status)"
    exit "$status"
  fi
}

# run_tests PRESET CTEST-ARGS...: the tests, then why any were skipped and the HIL verdict.
run_tests() {
  local preset=$1
  shift
  stage "test ($preset)"
  ctest --preset "$preset" -j "$jobs" "$@"
  # Skipped tests (realdata without ../shared/data) say why in their output; show it.
  grep -h "^shared data file .* not found" "build/$preset/Testing/Temporary/LastTest.log" \
    | sort -u | sed 's/^/skipped: /' || true
  # ctest's hil.uml ran the HIL suite inside user-mode Linux (tests/hil/run-in-uml.sh): its verdict.
  grep -h "^run-in-uml: \|^HIL measurement:" "build/$preset/Testing/Temporary/LastTest.log" \
    | sed 's/^/hil: /' || true
}

stage "build (dev)"
cmake --preset dev -G Ninja >/dev/null
cmake --build --preset dev -j "$jobs"
cmake --preset asan -G Ninja >/dev/null

background asan_build cmake --build --preset asan -j "$jobs"
run_tests dev -LE hil
stage "build (asan), started beside the dev tests"
finish asan_build

# The HIL suites run with nothing beside them, not even SCHED_IDLE work: the guest's CANopen
# heartbeats run on real time, and with a compiler on the other core the user-mode Linux run took
# 2.5 times as long and its drives reported heartbeat loss.
run_tests dev -L hil
run_tests asan -L hil

# Three labels run in the dev build only: `integration` (whole-daemon sessions: under ASan a
# session takes minutes, and the tick's memory and locking are checked by test_fw_loop there),
# `slow` (long statistical runs and full-size trainings whose code the shorter tests exercise:
# under ASan the interaction experiment's trainings alone took 7 minutes) and `package` (dpkg and
# systemd on the package, nothing for a sanitizer to see).
background tidy tools/tidy-changed.sh build/dev  # not its target: no CMake configure check
# mimeticd's HIL session (label hil-long: 30 s simulated, about 5 minutes of one core in
# user-mode Linux) in a guest of its own beside the asan tests. It runs lock-step in virtual
# time and its bus plan (config/can/fd.yaml) allows the drives a 1 s heartbeat consumer time, so
# sharing the CPU only slows it; normal priority, since SCHED_IDLE could starve it for seconds.
beside hil_session env MIMETIC_HIL_LONG=1 MIMETIC_UML_TIMEOUT=1500 \
  tests/hil/run-in-uml.sh build/dev -R HilSession
run_tests asan -LE "integration|slow|package|hil"
stage "style"
cmake --build build/dev --target format-check
stage "clang-tidy (changed since .ci/tidy-baseline; full: --target tidy), beside the asan tests"
finish tidy
stage "mimeticd's HIL session (user-mode Linux), beside the asan tests"
finish hil_session
stage "all tests passed"
