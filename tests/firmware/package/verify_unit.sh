#!/bin/sh
# verify_unit.sh UNIT MIMETICD WORK: mimeticd.service passes `systemd-analyze verify` as installed.
# The unit goes, unchanged, into a scratch root as ROOT/lib/systemd/system/mimeticd.service with
# the built daemon as ROOT/usr/bin/mimeticd (verify checks that ExecStart is executable there)
# and this machine's *.target units (the default dependencies verify loads). --root works
# without systemd as PID 1 (containers, chroots). verify exits 0 on a warning such as an
# unknown key or a bad value, so any output fails the test; a broken copy proves the check bites.
set -eu
. "$(dirname "$0")/lib.sh"
unit=$1
daemon=$2
work=$3

make_root() {
  rm -rf "$1"
  mkdir -p "$1/usr/bin" "$1/lib/systemd/system"
  cp "$daemon" "$1/usr/bin/mimeticd"
  cp /lib/systemd/system/*.target "$1/lib/systemd/system/"
}

make_root "$work/root"
cp "$unit" "$work/root/lib/systemd/system/mimeticd.service"
if ! out=$(systemd-analyze verify --root="$work/root" mimeticd.service 2>&1); then
  fail "systemd-analyze verify failed: $out"
fi
[ -z "$out" ] || fail "systemd-analyze verify warned: $out"

# The settings the firmware relies on, exactly once each.
for line in 'Type=simple' 'ExecStart=/usr/bin/mimeticd --config /etc/mimetic/mimeticd.yaml' \
  'User=mimetic' 'LimitRTPRIO=90' 'LimitMEMLOCK=infinity' 'StateDirectory=mimetic' \
  'Restart=on-failure' 'WantedBy=multi-user.target'; do
  [ "$(grep -cxF "$line" "$unit")" = 1 ] || fail "$unit: expected the line '$line' once"
done
grep -q '^CPUAffinity=' "$unit" || fail "$unit: no CPUAffinity="

# The check itself: a bad value and a missing binary must be reported.
make_root "$work/broken"
sed 's/^LimitRTPRIO=90$/LimitRTPRIO=ninety/' "$unit" >"$work/broken/lib/systemd/system/mimeticd.service"
out=$(systemd-analyze verify --root="$work/broken" mimeticd.service 2>&1) || true
[ -n "$out" ] || fail "systemd-analyze verify did not report LimitRTPRIO=ninety"
rm "$work/broken/usr/bin/mimeticd"
cp "$unit" "$work/broken/lib/systemd/system/mimeticd.service"
if systemd-analyze verify --root="$work/broken" mimeticd.service >/dev/null 2>&1; then
  fail "systemd-analyze verify accepted a missing /usr/bin/mimeticd"
fi
echo "mimeticd.service: systemd-analyze verify clean"
