#!/usr/bin/env bash
# Installs the Debian packages deltaarray builds, tests and runs with (Debian 12). chromium
# and libpng-dev serve one test only: the replay page's, in a real browser (tests/io/browser).
# clang and its sanitizer runtime (libclang-rt-14-dev) compile the test command's sanitizer
# build (scripts/test.sh): a second compiler, and a faster one. libmujoco-dev: the MuJoCo
# engine (deltaarray::mujoco, built when CMake finds it). libccd-dev: the part-to-part contact
# of the Simbody engine (deltaarray/simbody/part_contact.hpp; deltaarray::simbody needs it).
# Does nothing when they are all present; uses sudo when not run as root.
set -euo pipefail

packages=(cmake make g++ clang libclang-rt-14-dev pkg-config libeigen3-dev libgtest-dev
          libgmock-dev libbenchmark-dev libsimbody-dev libccd-dev libmujoco-dev chromium libpng-dev libopenmpi-dev
          openmpi-bin nodejs)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "deltaarray: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
