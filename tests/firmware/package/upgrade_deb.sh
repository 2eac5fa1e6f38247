#!/bin/sh
# upgrade_deb.sh BUILD DEB_DIR WORK VERSION: an upgrade keeps the operator's config and the
# trained models. Install VERSION, edit two conffiles, add a model and a recording, disable the
# unit; build VERSION+1 whose packaged defaults of one edited and one unedited conffile changed;
# install it over the first with --force-confold (non-interactive), then check:
#   edited conffiles keep the edit (the changed default waits in *.dpkg-dist),
#   the unedited conffile takes the new default, models and recordings are byte-identical and
#   still the mimetic user's, and the operator's `systemctl disable` still holds.
set -eu
. "$(dirname "$0")/lib.sh"
build=$1
deb1=$(first_file "$2"/mimetic_*.deb) || fail "no package in $2 (fixture package.deb_build)"
work=$3
version=$4
root=$work/root
mkdir -p "$work"
etc=$root/etc/mimetic
state=$root/var/lib/mimetic

fresh_root "$root" "$deb1"
dpkg_root "$root" --install "$deb1" >"$work/dpkg1.out" 2>&1 || { cat "$work/dpkg1.out" >&2; fail "dpkg --install $deb1"; }

# The operator's changes.
sed -i 's|^  device: /dev/ttyS1.*|  device: /dev/ttyUSB0   # site: USB serial adapter|' "$etc/mimeticd.yaml"
echo '# site: bus wiring checked 2024-05-02' >>"$etc/can/default.yaml"
printf 'trained wave primitive\n' >"$state/models/wave.hmm"
printf 'recorded take\n' >"$state/recordings/take1.c3d"
printf 'taught demonstration\n' >"$state/demonstrations/demonstration-0001.c3d"
rm "$root/etc/systemd/system/multi-user.target.wants/mimeticd.service"
kept_files="$etc/mimeticd.yaml $etc/can/default.yaml $state/models/wave.hmm
  $state/recordings/take1.c3d $state/demonstrations/demonstration-0001.c3d"
# shellcheck disable=SC2086 # the list splits on white space: the paths have none
kept=$(digest $kept_files)
owner=$(stat -c '%u:%g %a' "$state" "$state/models" "$state/recordings")

# The next version changes the packaged defaults of can/default.yaml (edited above) and of the
# marker set (untouched).
major_minor=${version%.*}
patch=${version##*.}
version2="$major_minor.$((patch + 1))"
cat >"$work/change-defaults.sh" <<'SH'
set -e
echo '# default of the next version' >>"$DESTDIR/etc/mimetic/can/default.yaml"
echo '# default of the next version' >>"$DESTDIR/etc/mimetic/markers/upper_body_20.yaml"
SH
deb2=$(make_deb "$build" "$work/v2" "$version2" "$work/change-defaults.sh")

dpkg_root "$root" --force-confold --install "$deb2" >"$work/dpkg2.out" 2>&1 ||
  { cat "$work/dpkg2.out" >&2; fail "dpkg --install $deb2 over $deb1"; }
[ "$(installed_version "$root")" = "install ok installed $version2-1" ] ||
  fail "after the upgrade dpkg status is '$(installed_version "$root")'"

# shellcheck disable=SC2086
[ "$(digest $kept_files)" = "$kept" ] ||
  fail "the upgrade changed an edited conffile, the model, the recording or the demonstration"
grep -q '^  device: /dev/ttyUSB0' "$etc/mimeticd.yaml" || fail "mimeticd.yaml lost the edit"
grep -q '^# default of the next version' "$etc/can/default.yaml.dpkg-dist" ||
  fail "the new default of can/default.yaml is not in can/default.yaml.dpkg-dist"
grep -q '^# default of the next version' "$etc/markers/upper_body_20.yaml" ||
  fail "the unedited markers/upper_body_20.yaml did not take the new default"
[ ! -e "$etc/markers/upper_body_20.yaml.dpkg-dist" ] || fail "dpkg kept an unedited conffile"
[ "$(stat -c '%u:%g %a' "$state" "$state/models" "$state/recordings")" = "$owner" ] ||
  fail "the upgrade changed the state folder's owner or mode"
[ ! -e "$root/etc/systemd/system/multi-user.target.wants/mimeticd.service" ] ||
  fail "the upgrade re-enabled a unit the operator had disabled"
[ "$("$root/usr/bin/mimeticd" --version)" = "mimeticd $version" ] || fail "mimeticd does not run after the upgrade"
echo "upgraded $version-1 -> $version2-1 in $root; config and models kept"
