#!/bin/sh
# build_deb.sh BUILD OUT VERSION: the package of the built tree, for the install tests (fixture).
set -eu
. "$(dirname "$0")/lib.sh"
deb=$(make_deb "$1" "$2" "$3")
dpkg-deb --info "$deb" >/dev/null || fail "$deb is not a Debian package"
echo "built $deb"
