#!/bin/sh
# Init (PID 1) of the user-mode Linux guest that run-in-uml.sh boots: loads the kernel CAN
# modules, creates the vcan interfaces, runs the HIL tests and records their exit status in
# $mimetic_hil_run/result (the host reads it), then powers off. Must never exit: PID 1 exiting
# panics the kernel.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
export HOME=/tmp LANG=C.UTF-8 MIMETIC_IN_UML=1 MIMETIC_HIL_REQUIRED=1

finish() {
  echo "$1" >"$run/result"
  sync
  poweroff -f 2>/dev/null || halt -f -p
  sleep 60
}

run=${mimetic_hil_run:-}
if [ -z "$run" ] || [ ! -f "$run/env" ]; then
  echo "uml-init: no mimetic_hil_run=DIR on the kernel command line" >&2
  poweroff -f || halt -f -p
fi
# Sets ctest_dir (a copy of the HIL test list) and "$@" (extra ctest arguments).
# shellcheck disable=SC1091
. "$run/env" 2>/dev/null || true
ctest_dir=${ctest_dir:-}
log="$run/log"
export TMPDIR="$run"

setup() {
  mount -t proc proc /proc || return 1
  mount -t sysfs sys /sys || return 1
  modules=/usr/lib/uml/modules/$(uname -r)
  for m in kernel/net/can/can.ko kernel/net/can/can-raw.ko kernel/drivers/net/can/dev/can-dev.ko \
    kernel/drivers/net/can/vcan.ko; do
    insmod "$modules/$m" || { echo "uml-init: insmod $modules/$m failed"; return 1; }
  done
  for i in 0 1 2 3; do
    ip link add dev "vcan$i" type vcan || return 1
  done
  # vcan's default MTU is CANFD_MTU (72) in recent kernels: make vcan0, vcan2, vcan3 classic
  # CAN (16) and vcan1 CAN FD explicitly.
  for i in 0 2 3; do
    ip link set "vcan$i" mtu 16 || return 1
  done
  ip link set vcan1 mtu 72 || return 1
  for i in 0 1 2 3; do
    ip link set up "vcan$i" || return 1
  done
  # The default robot's twelve classic buses (config/can/default.yaml: can0..can11) as vcan
  # interfaces under the names the configuration uses, so the firmware's own config runs here.
  for i in 0 1 2 3 4 5 6 7 8 9 10 11; do
    ip link add dev "can$i" type vcan || return 1
    ip link set "can$i" mtu 16 || return 1
    ip link set up "can$i" || return 1
  done
  # The loopback interface: the simulated partner's mocap stream goes to 127.0.0.1.
  ip link set up lo || return 1
  # config/can/fd.yaml's five CAN FD buses (the HIL session of mimeticd).
  for i in 0 1 2 3 4; do
    ip link add dev "canfd$i" type vcan || return 1
    ip link set "canfd$i" mtu 72 || return 1
    ip link set up "canfd$i" || return 1
  done
  echo "uml-init: kernel $(uname -r), interfaces:"
  for i in 0 1 2 3; do
    echo "  vcan$i mtu $(cat /sys/class/net/vcan$i/mtu)"
  done
  echo "  can0..can11 (vcan) mtu $(cat /sys/class/net/can0/mtu)"
  echo "  canfd0..canfd4 (vcan) mtu $(cat /sys/class/net/canfd0/mtu)"
}

if ! setup >"$log" 2>&1; then
  echo "uml-init: guest setup failed (see above)" >>"$log"
  finish 1
fi
cd "$ctest_dir" || finish 1
# Serial (-j1): the tests share the vcan interfaces. --no-tests=error: an empty selection fails.
# "$@" holds run-in-uml.sh's extra arguments, hil_exclude the labels left out (set by $run/env).
ctest --test-dir "$ctest_dir" -L hil -LE "${hil_exclude:-uml|long}" --no-tests=error --output-on-failure --timeout 120 \
  "$@" >>"$log" 2>&1
status=$?
# The measurements the tests print (no assertions on them), for the log.
grep -h "^HIL measurement:" "$ctest_dir/Testing/Temporary/LastTest.log" >>"$log" 2>/dev/null
finish "$status"
