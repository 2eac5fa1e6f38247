#!/usr/bin/env bash
# Runs the hardware-in-loop tests (ctest label `hil`) on real kernel vcan interfaces inside
# user-mode Linux, and exits with their result.
#
#   tests/hil/run-in-uml.sh BUILD_DIR [CTEST_ARGS...]     e.g. tests/hil/run-in-uml.sh build/dev
#
# The development and CI machines have no CAN in their kernel; Debian's user-mode-linux has it
# as modules. The guest boots with the host filesystem as its root (hostfs), loads can, can-raw,
# can-dev and vcan, creates vcan0, vcan2, vcan3 (classic, MTU 16), vcan1 (CAN FD, MTU 72) and
# can0..can11 (classic vcan, the default robot configuration's interface names),
# runs `ctest -L hil -LE uml` on the tests of BUILD_DIR/tests/hil, writes the exit status and
# the log to a fresh temporary directory, and powers off (tests/hil/uml-init.sh); this script
# then prints the log and exits with that status. Exit status: the tests' status; 1 when UML is
# missing, fails to boot, crashes or times out (never a silent pass); 77 (skip) when the HIL
# binary links AddressSanitizer, which cannot run inside UML (the asan preset builds it with
# UBSan only, so it runs).
#
# Environment: MIMETIC_UML (default linux.uml), MIMETIC_UML_TIMEOUT [s] (default 600),
# MIMETIC_UML_MEM (default 256M), MIMETIC_UML_KEEP=1 keeps the temporary directory;
# MIMETIC_HIL_CYCLES is passed to the guest (test_hil_robot's cycle count, for profiling);
# MIMETIC_HIL_LONG=1 also runs the label `hil-long` (test_hil_session: mimeticd against the plant
# process for 30 s simulated, about four minutes in the guest), e.g.
#   MIMETIC_HIL_LONG=1 MIMETIC_UML_TIMEOUT=900 tests/hil/run-in-uml.sh build/dev -R HilSession
set -uo pipefail
export PATH="$PATH:/usr/sbin:/sbin"  # ip and insmod, for a non-root caller too

die() {
  echo "run-in-uml: error: $*" >&2
  exit 1
}

[[ $# -ge 1 ]] || die "usage: $0 BUILD_DIR [CTEST_ARGS...]"
[[ -z ${MIMETIC_IN_UML:-} ]] || die "already inside user-mode Linux (refusing to nest)"
build_dir=$(cd "$1" 2>/dev/null && pwd) || die "build directory '$1' does not exist"
shift
hil_dir="$build_dir/tests/hil"
[[ -f $hil_dir/CTestTestfile.cmake ]] ||
  die "no HIL tests in '$build_dir' ($hil_dir/CTestTestfile.cmake missing): configure and build first"
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

uml=${MIMETIC_UML:-linux.uml}
uml_path=$(command -v "$uml") ||
  die "user-mode Linux ('$uml') not found: install the Debian package user-mode-linux" \
    "(tools/setup-deps.sh does); the HIL tests need its kernel CAN"
modules=$(ls -d /usr/lib/uml/modules/*/ 2>/dev/null | head -n 1)
[[ -n $modules && -f ${modules}kernel/drivers/net/can/vcan.ko ]] ||
  die "no CAN modules for user-mode Linux under /usr/lib/uml/modules/<version>/kernel/net/can" \
    "(package user-mode-linux)"
for tool in ctest ip insmod candump cansend timeout; do
  command -v "$tool" >/dev/null || die "'$tool' not found (packages cmake, iproute2, kmod, can-utils)"
done

# AddressSanitizer reserves a shadow region larger than a UML process's address space (512 GiB),
# so sanitizer builds cannot run inside the guest: skip (ctest shows it), do not pretend.
hil_binary="$hil_dir/test_hil_socketcan"
if [[ -x $hil_binary ]] && ldd "$hil_binary" 2>/dev/null | grep -q libasan; then
  echo "run-in-uml: skipped: '$build_dir' is an AddressSanitizer build; ASan cannot run inside" \
    "user-mode Linux (its shadow memory exceeds the guest address space). Run the HIL suite" \
    "from a non-sanitizer build, e.g. tests/hil/run-in-uml.sh build/dev"
  exit 77
fi

run=$(mktemp -d "${TMPDIR:-/tmp}/mimetic-hil.XXXXXXXX") || die "cannot create a temporary directory"
chmod 755 "$run"
uml_group=
cleanup() {
  [[ -z $uml_group ]] || kill -KILL -- "-$uml_group" 2>/dev/null
  if [[ ${MIMETIC_UML_KEEP:-0} == 1 ]]; then
    echo "run-in-uml: kept $run"
  else
    rm -rf "$run"
  fi
}
trap cleanup EXIT
trap 'echo "run-in-uml: interrupted" >&2; exit 1' INT TERM

# Everything the guest needs, in a file it sources (the kernel command line passes only the path).
{
  printf 'hil_dir=%q\n' "$hil_dir"
  printf 'ctest_dir=%q\n' "$run/ctest"
  printf 'run=%q\n' "$run"
  [[ -z ${MIMETIC_HIL_CYCLES:-} ]] || printf 'export MIMETIC_HIL_CYCLES=%q\n' "$MIMETIC_HIL_CYCLES"
  # Label `hil-long` (mimeticd's whole HIL session, minutes in the guest) only on request.
  if [[ ${MIMETIC_HIL_LONG:-0} == 1 ]]; then printf 'hil_exclude=uml\n'; else printf 'hil_exclude=%q\n' 'uml|long'; fi
  printf 'set --'
  if (($#)); then printf ' %q' "$@"; fi
  printf '\n'
} >"$run/env"
cp "$here/uml-init.sh" "$run/init.sh"
# The guest runs ctest on a copy of the test list, so its Testing/ goes to $run, not into the
# build tree (no clash with an outer ctest, no write access to the build needed).
mkdir -p "$run/ctest"
cp "$hil_dir/CTestTestfile.cmake" "$run/ctest/"
chmod 755 "$run/init.sh"

timeout_s=${MIMETIC_UML_TIMEOUT:-600}
echo "run-in-uml: booting $uml_path (modules $modules) for the HIL tests in $hil_dir"
start=$(date +%s%N)
# con0: no input (CI has no terminal), output to the console log. uml_dir/umid keep UML's
# control files in $run, not in $HOME/.uml; TMPDIR puts its memory file there, not /dev/shm
# (small in containers).
# `timeout` puts itself and UML (which forks helper and ptraced processes) in a new process
# group; whatever is left of that group afterwards (e.g. stopped children of a killed UML) is
# killed by its group id.
TMPDIR=$run timeout --kill-after=10 "$timeout_s" "$uml_path" \
  mem="${MIMETIC_UML_MEM:-256M}" root=/dev/root rootfstype=hostfs rootflags=/ rw \
  init="$run/init.sh" con=null con0=null,fd:1 uml_dir="$run" umid=hil \
  mimetic_hil_run="$run" </dev/null >"$run/console.log" 2>&1 &
uml_group=$!
wait "$uml_group"
uml_status=$?
kill -KILL -- "-$uml_group" 2>/dev/null
uml_group=
elapsed_ms=$((($(date +%s%N) - start) / 1000000))
elapsed="$((elapsed_ms / 1000)).$(printf '%03d' $((elapsed_ms % 1000)))"

if [[ -f $run/log ]]; then
  cat "$run/log"
fi
if [[ $uml_status -eq 124 || $uml_status -eq 137 ]]; then
  echo "run-in-uml: error: user-mode Linux timed out after ${timeout_s} s (MIMETIC_UML_TIMEOUT);" \
    "last console lines:" >&2
  tail -n 30 "$run/console.log" >&2
  exit 1
fi
if [[ ! -f $run/result ]]; then
  echo "run-in-uml: error: user-mode Linux exited ($uml_status) without a HIL result: it did" \
    "not boot or the guest init failed; last console lines:" >&2
  tail -n 40 "$run/console.log" >&2
  exit 1
fi
result=$(cat "$run/result")
[[ $result =~ ^[0-9]+$ ]] || die "malformed result '$result' in $run/result"
echo "run-in-uml: HIL tests exited with $result (user-mode Linux run: ${elapsed} s)"
exit "$result"
