#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: installs the dependencies, builds the release
# preset, checks the default robot model, and runs the firmware on the built-in simulated robot
# through a high-five session with a simulated partner:
#   mimeticd --sim: the 2 ms loop drives the emulated CAN devices (CiA 402 drives, ATI F/T
#   sensors, in-process buses), the partner's markers arrive as the UDP mocap stream, the
#   symbolic layer recognizes its interactions and the robot answers with compliant contact.
# The summary (interactions, recognitions, contacts, forces, loop latency percentiles) is
# printed and written to out/session with the per-interaction CSV and plots.
# MIMETIC_SIM_SECONDS sets the session length (default 120 s).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MIMETIC_JOBS:-$(nproc)}
seconds=${MIMETIC_SIM_SECONDS:-120}

tools/setup-deps.sh
cmake --preset release -G Ninja >/dev/null
cmake --build --preset release -j "$jobs"
build/release/tools/mimetic/mimetic model check config/robots/default.yaml
build/release/firmware/mimeticd --sim --duration "$seconds" --out out/session
