#!/bin/sh
# install_deb.sh DEB_DIR WORK VERSION: dpkg installs the package into a fresh root; the binaries,
# the config (as conffiles), the state folder, the account and the unit are in place, the
# installed daemon prints VERSION, the installed config passes `mimetic model check`, and the
# host's own accounts are untouched.
set -eu
. "$(dirname "$0")/lib.sh"
deb=$(first_file "$1"/mimetic_*.deb) || fail "no package in $1 (fixture package.deb_build)"
work=$2
version=$3
root=$work/root
mkdir -p "$work"

host_accounts=$(digest /etc/passwd /etc/group)
fresh_root "$root" "$deb"
dpkg_root "$root" --install "$deb" >"$work/dpkg.out" 2>&1 || { cat "$work/dpkg.out" >&2; fail "dpkg --install"; }
[ "$(installed_version "$root")" = "install ok installed $version-1" ] ||
  fail "dpkg status: '$(installed_version "$root")'"
[ "$(digest /etc/passwd /etc/group)" = "$host_accounts" ] || fail "the host's /etc/passwd or /etc/group changed"

for bin in mimeticd mimetic mimetic-plant; do
  [ -x "$root/usr/bin/$bin" ] || fail "/usr/bin/$bin missing or not executable"
done
out=$("$root/usr/bin/mimeticd" --version) || fail "mimeticd --version failed"
[ "$out" = "mimeticd $version" ] || fail "mimeticd --version printed '$out', expected 'mimeticd $version'"
[ -f "$root/lib/systemd/system/mimeticd.service" ] || fail "unit missing"
[ -L "$root/etc/systemd/system/multi-user.target.wants/mimeticd.service" ] ||
  fail "first installation did not enable mimeticd.service"

# Every file under /etc/mimetic is a conffile, and every conffile is there.
( cd "$root" && find etc/mimetic -type f | sed 's|^|/|' | sort ) >"$work/etc-files"
dpkg-query --admindir="$root/var/lib/dpkg" -W -f '${Conffiles}\n' mimetic |
  awk 'NF { print $1 }' | sort >"$work/conffiles"
cmp -s "$work/etc-files" "$work/conffiles" ||
  fail "files under /etc/mimetic != conffiles: $(diff "$work/etc-files" "$work/conffiles" | tr '\n' ' ')"
for f in mimeticd.yaml robots/default.yaml robots/default.urdf markers/upper_body_20.yaml can/default.yaml; do
  grep -qxF "/etc/mimetic/$f" "$work/conffiles" || fail "/etc/mimetic/$f is not a conffile"
done

# mimeticd.yaml names files the package installed.
for key in robot can markers state_dir; do
  path=$(sed -n "s/^$key:[[:space:]]*\([^[:space:]#]*\).*/\1/p" "$root/etc/mimetic/mimeticd.yaml")
  [ -n "$path" ] || fail "mimeticd.yaml: no $key"
  [ -e "$root$path" ] || fail "mimeticd.yaml: $key: $path is not installed"
done
grep -q '^  device:' "$root/etc/mimetic/mimeticd.yaml" || fail "mimeticd.yaml: no shell.device"
out=$("$root/usr/bin/mimetic" model check "$root/etc/mimetic/robots/default.yaml" \
  --can "$root/etc/mimetic/can/default.yaml" 2>&1) || fail "mimetic model check of the installed config: $out"

# The account and the state folder (created by postinst inside the root only).
entry=$(grep '^mimetic:' "$root/etc/passwd") || fail "postinst created no mimetic user in ROOT/etc/passwd"
grep -q '^mimetic:' "$root/etc/group" || fail "postinst created no mimetic group"
[ "${entry##*:}" = /usr/sbin/nologin ] || fail "mimetic user has a login shell: $entry"
uid=$(echo "$entry" | cut -d : -f 3)
for d in var/lib/mimetic var/lib/mimetic/models var/lib/mimetic/recordings var/lib/mimetic/demonstrations; do
  [ -d "$root/$d" ] || fail "/$d missing"
  [ "$(stat -c %u "$root/$d")" = "$uid" ] || fail "/$d is not owned by mimetic"
done
[ -z "$(dpkg-deb -c "$deb" | awk '$6 ~ /^\.\/var\/lib\/mimetic\/./')" ] ||
  fail "the package ships content in /var/lib/mimetic"

# The installed unit, verified against the installed binary.
cp /lib/systemd/system/*.target "$root/lib/systemd/system/"
out=$(systemd-analyze verify --root="$root" mimeticd.service 2>&1) || fail "verify: $out"
[ -z "$out" ] || fail "verify warned: $out"
echo "installed $deb into $root"
