#!/usr/bin/env bash
# Prepares ParaView 5.11 (Debian 12's) for the FoamVTK plugin and builds the plugin in
# build-paraview/. Debian's python3-paraview conflicts with python3-vtk9, so installing ParaView
# with apt would remove libvtk9-dev, which the main tree needs. Instead, this installs with apt
# only ParaView's runtime dependencies (nothing that removes a package; refused otherwise) and
# unpacks the paraview, paraview-dev and python3-paraview packages (apt-get download, dpkg -x)
# into a prefix of their own, .paraview/ (FOAMVTK_PARAVIEW_PREFIX), whose pvbatch runs as it is
# (relative RUNPATHs) and whose CMake files find_package(ParaView) takes. ParaView's VTK 9.2
# libraries are named libvtk*-pv5.11, so they never meet VTK 9.1 in one process.
# Needs the main tree built first (scripts/setup.sh): the plugin's tests compare with foam.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${FOAMVTK_PARAVIEW_PREFIX:-$PWD/.paraview}
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi

deps=(libqt5help5 libqt5opengl5 python3-autobahn python3-matplotlib python3-twisted
  qttools5-dev-tools libopenmpi-dev xvfb xauth)
missing=()
for p in "${deps[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  $sudo apt-get update -qq
  if apt-get install -s --no-install-recommends "${missing[@]}" | grep -q '^Remv'; then
    echo "setup-paraview: installing ${missing[*]} would remove packages; not done" >&2
    exit 1
  fi
  echo "setup-paraview: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" > /dev/null
fi

pvdir="$prefix/root/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11"
if [ ! -f "$pvdir/paraview-config.cmake" ]; then
  rm -rf "$prefix"
  mkdir -p "$prefix/root"
  debs=$(mktemp -d)
  chmod 777 "$debs" # apt downloads as its own user, _apt
  (cd "$debs" && apt-get download paraview paraview-dev python3-paraview > /dev/null)
  for d in "$debs"/*.deb; do dpkg -x "$d" "$prefix/root"; done
  rm -rf "$debs"
  echo "setup-paraview: ParaView unpacked in $prefix/root"
fi

cmake -S ParaView -B build-paraview -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DParaView_DIR="$pvdir" -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DFOAMVTK_FOAM_EXECUTABLE="$PWD/build/bin/foam" > build-paraview-configure.log 2>&1 || {
  cat build-paraview-configure.log; exit 1; }
rm -f build-paraview-configure.log
cmake --build build-paraview -j "$(nproc)"
echo "setup-paraview: the plugin is build-paraview/lib/paraview-5.11/plugins/FoamVTK/FoamVTK.so"
