#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages, as root or with sudo), then configures and builds
# FoamVTK in build/ (Release, tests included). Safe to run again: it only does what is needed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake ninja-build g++ libvtk9-dev libcgal-dev libeigen3-dev
  libboost-program-options-dev libgtest-dev googletest libsuitesparse-dev gnuplot-nox
  libcairo2-dev pkg-config libopenblas0-serial libmumps-seq-dev libexpat1-dev zlib1g-dev
  libopenmpi-dev openmpi-bin petsc-dev)
# More packages for the caller (scripts/test.sh: clang and libFuzzer for the fuzz tree).
read -r -a extra <<< "${FOAMVTK_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  # Never install ParaView packages here: python3-paraview conflicts with python3-vtk9 and would
  # remove libvtk9-dev.
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" > /dev/null
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > build-configure.log 2>&1 || {
  cat build-configure.log; exit 1; }
rm -f build-configure.log
cmake --build build -j "$(nproc)"
