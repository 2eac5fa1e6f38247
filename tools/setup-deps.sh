#!/usr/bin/env bash
# Installs the Debian 12 packages mimetic needs to build, test and run. Idempotent: when every
# package is present it does nothing (no apt-get update, no root needed).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev liburdfdom-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  clang-format clang-tidy
  gnuplot-nox
  libghmm-dev liblapacke-dev python3-pomegranate python3-numpy
  user-mode-linux kmod iproute2 can-utils
  socat picocom rt-tests systemd fakeroot
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
