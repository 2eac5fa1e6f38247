#!/bin/sh
# purge_deb.sh DEB_DIR WORK: `dpkg --purge` removes the binaries, the unit, the config and the
# enablement link but keeps /var/lib/mimetic with the trained models (and the mimetic account).
set -eu
. "$(dirname "$0")/lib.sh"
deb=$(first_file "$1"/mimetic_*.deb) || fail "no package in $1 (fixture package.deb_build)"
work=$2
root=$work/root
mkdir -p "$work"

fresh_root "$root" "$deb"
dpkg_root "$root" --install "$deb" >"$work/dpkg.out" 2>&1 || { cat "$work/dpkg.out" >&2; fail "dpkg --install"; }
printf 'trained wave primitive\n' >"$root/var/lib/mimetic/models/wave.hmm"
model=$(digest "$root/var/lib/mimetic/models/wave.hmm")
dpkg_root "$root" --purge mimetic >"$work/purge.out" 2>&1 || { cat "$work/purge.out" >&2; fail "dpkg --purge"; }

if installed_version "$root" | grep -q ' installed '; then
  fail "mimetic still installed: $(installed_version "$root")"
fi
for f in usr/bin/mimeticd usr/bin/mimetic usr/bin/mimetic-plant lib/systemd/system/mimeticd.service \
  etc/mimetic/mimeticd.yaml etc/systemd/system/multi-user.target.wants/mimeticd.service; do
  if [ -e "$root/$f" ] || [ -L "$root/$f" ]; then fail "/$f left after purge"; fi
done
[ "$(digest "$root/var/lib/mimetic/models/wave.hmm")" = "$model" ] || fail "purge removed or changed the trained model"
grep -q '^mimetic:' "$root/etc/passwd" || fail "purge removed the mimetic user (files may still be its)"
echo "purged mimetic from $root; models kept"
