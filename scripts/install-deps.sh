#!/usr/bin/env bash
# Installs the Debian 12 packages sphfsi needs, if any is missing (idempotent;
# needs root, or sudo). The list is the one DESIGN.md gives for this stage.
set -euo pipefail
packages=(g++ gfortran make cmake pkg-config clang-format git libgtest-dev libvtk9-dev libtomlplusplus-dev libcli11-dev libfmt-dev
          libpetsc-real-dev libhdf5-openmpi-dev libeigen3-dev calculix-ccx
          python3-matplotlib python3-numpy
          # the fuzz build (scripts/fuzz.sh): clang, its libFuzzer and sanitizer
          # runtimes, and clang's OpenMP runtime
          clang libclang-rt-14-dev libomp-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
