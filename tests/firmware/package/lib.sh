# Shared helpers of the packaging tests (tests/firmware/package.cmake). Sourced by sh scripts.
#
# The package is built by cpack from the build tree's own CPackConfig.cmake (every DEB setting,
# maintainer script and conffile of firmware/packaging/package.cmake), with one change: the
# files come from `cmake --install` of what is already built. Plain cpack first builds the
# `preinstall` target (= everything), which a test must not do: it would rebuild, or reconfigure,
# the tree the tests run from.
#
# The package is installed with the real dpkg into a fresh root: an empty dpkg database whose
# status lists only the packages mimetic depends on, copied from this machine's (so dpkg checks
# that the Depends are satisfiable on Debian 12 without installing their files). Maintainer
# scripts run chrootless with DPKG_ROOT=ROOT: the fresh root has no shell to chroot into, and the
# scripts must act on ROOT alone.

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# first_file PATTERN-EXPANSION...: print the first existing path.
first_file() {
  for _f in "$@"; do
    if [ -e "$_f" ]; then
      echo "$_f"
      return 0
    fi
  done
  return 1
}

# make_deb BUILD_DIR OUT_DIR VERSION [SCRIPT]: build mimetic_VERSION-1_<arch>.deb into OUT_DIR
# and print its path. SCRIPT, if given, runs (sh) after the install with DESTDIR set to the
# staging root: a test uses it to change packaged defaults.
make_deb() {
  _build=$1
  _out=$2
  _version=$3
  _extra=${4:-}
  rm -rf "$_out"
  mkdir -p "$_out"
  {
    echo "include(\"$_build/CPackConfig.cmake\")"
    echo "set(CPACK_PACKAGE_VERSION \"$_version\")"
    echo 'set(CPACK_INSTALL_CMAKE_PROJECTS "")'
    # DESTDIR staging: absolute destinations (/etc, /var, /lib) land in the staging root too.
    echo 'set(CPACK_SET_DESTDIR ON)'
    echo 'set(CPACK_INSTALL_PREFIX /usr)'
    echo "set(CPACK_INSTALL_COMMANDS \"\\\"$MIMETIC_CMAKE\\\" --install \\\"$_build\\\" --prefix /usr --strip\")"
    if [ -n "$_extra" ]; then
      echo "list(APPEND CPACK_INSTALL_COMMANDS \"sh \\\"$_extra\\\"\")"
    fi
  } >"$_out/CPackTestConfig.cmake"
  if ! "$MIMETIC_CPACK" -G DEB --config "$_out/CPackTestConfig.cmake" -B "$_out" >"$_out/cpack.log" 2>&1; then
    cat "$_out/cpack.log" >&2
    for _log in "$_out"/_CPack_Packages/*/DEB/*.log; do
      [ -f "$_log" ] && tail -n 20 "$_log" >&2
    done
    fail "cpack failed"
  fi
  first_file "$_out"/mimetic_"$_version"-1_*.deb || fail "cpack made no mimetic_$_version-1_*.deb in $_out"
}

# fresh_root ROOT DEB: an empty root with a minimal dpkg database that knows DEB's dependencies.
fresh_root() {
  _root=$1
  rm -rf "$_root"
  mkdir -p "$_root/var/lib/dpkg/info" "$_root/var/lib/dpkg/updates" "$_root/var/lib/dpkg/triggers"
  : >"$_root/var/lib/dpkg/available"
  _deps=$(dpkg-deb -f "$2" Depends | tr ',' '\n' | sed 's/|.*//; s/(.*)//; s/[[:space:]]//g')
  [ -n "$_deps" ] || fail "$2 has no Depends"
  # shellcheck disable=SC2086 # one word per package name
  dpkg-query -s $_deps >"$_root/var/lib/dpkg/status" ||
    fail "a dependency of mimetic is not installed on this machine: $_deps"
  # shellcheck disable=SC2086
  for _pkg in $(dpkg-query -W -f '${binary:Package}\n' $_deps); do
    : >"$_root/var/lib/dpkg/info/$_pkg.list"
  done
}

# dpkg_root ROOT ARGS...: the real dpkg on ROOT, non-interactive, log in ROOT/../dpkg.log.
dpkg_root() {
  _root=$1
  shift
  if [ "$(id -u)" = 0 ]; then
    dpkg --root="$_root" --force-script-chrootless --log="$_root.dpkg.log" "$@" </dev/null
  else
    fakeroot dpkg --root="$_root" --force-not-root --force-script-chrootless \
      --log="$_root.dpkg.log" "$@" </dev/null
  fi
}

# installed_version ROOT: the version dpkg records for mimetic in ROOT ("" if none).
installed_version() {
  dpkg-query --admindir="$1/var/lib/dpkg" -W -f '${Status} ${Version}\n' mimetic 2>/dev/null
}

# digest FILE...: checksums, to prove a file did not change.
digest() {
  sha256sum "$@" 2>/dev/null | cut -d ' ' -f 1
}
