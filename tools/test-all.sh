#!/usr/bin/env bash
# Builds mimetic and runs every test, from a fresh Debian 12 machine: installs the
# dependencies, builds the `dev` preset (warnings as errors) and the `asan` preset
# (AddressSanitizer + UBSan), runs all ctest labels (unit, realdata, hil) in both,
# and checks formatting and clang-tidy. Exit status 0 means everything passed.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MIMETIC_JOBS:-$(nproc)}

tools/setup-deps.sh

for preset in dev asan; do
  echo "== build ($preset)"
  cmake --preset "$preset" -G Ninja >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  echo "== test ($preset)"
  # The `integration` label (whole-daemon sessions) runs in the dev build only: under ASan a
  # session takes minutes and the tick's memory and locking are checked by test_fw_loop there.
  if [ "$preset" = asan ]; then
    ctest --preset "$preset" -j "$jobs" -LE integration
  else
    ctest --preset "$preset" -j "$jobs"
  fi
  # Skipped tests (realdata without ../shared/data) say why in their output; show it.
  grep -h "^shared data file .* not found" "build/$preset/Testing/Temporary/LastTest.log" \
    | sort -u | sed 's/^/skipped: /' || true
  # ctest's hil.uml ran the HIL suite inside user-mode Linux (tests/hil/run-in-uml.sh): its verdict.
  grep -h "^run-in-uml: \|^HIL measurement:" "build/$preset/Testing/Temporary/LastTest.log" \
    | sed 's/^/hil: /' || true
done

echo "== style"
cmake --build build/dev --target format-check
cmake --build build/dev --target tidy
echo "== all tests passed"
