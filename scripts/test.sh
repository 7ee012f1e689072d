#!/usr/bin/env bash
# The whole test suite: set up and build (scripts/setup.sh), run every test with ctest; then the
# same suite again in build-san/, built with clang, AddressSanitizer and UndefinedBehaviorSanitizer
# (RelWithDebInfo, line tables only; the heaviest tests run smaller there, FOAMVTK_SANITIZED),
# together with the libFuzzer targets of the readers, which ctest runs for a fixed number of
# inputs from a fixed seed (FOAMVTK_FUZZ_SCALE times more; see Testing/Fuzz/CMakeLists.txt).
# Between the two, the ParaView plugin (scripts/setup-paraview.sh: ParaView 5.11 unpacked beside
# the VTK 9.1 packages, the plugin built in build-paraview/) and its tests in a real pvbatch.
# FOAMVTK_SKIP_PARAVIEW=1 leaves the plugin out, FOAMVTK_SKIP_SANITIZERS=1 the sanitizer tree.
set -euo pipefail
cd "$(dirname "$0")/.."
FOAMVTK_EXTRA_PACKAGES="clang libclang-rt-14-dev libomp-14-dev" bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
if [ "${FOAMVTK_SKIP_PARAVIEW:-0}" != 1 ]; then
  bash scripts/setup-paraview.sh
  ctest --test-dir build-paraview --output-on-failure
fi
if [ "${FOAMVTK_SKIP_SANITIZERS:-0}" = 1 ]; then exit 0; fi

export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1
export LSAN_OPTIONS="suppressions=$PWD/Testing/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
CC=clang CXX=clang++ cmake -S . -B build-san -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DFOAMVTK_BUILD_FUZZERS=ON \
  -DFOAMVTK_FUZZ_SCALE="${FOAMVTK_FUZZ_SCALE:-1}" > build-san-configure.log 2>&1 || {
  cat build-san-configure.log; exit 1; }
rm -f build-san-configure.log
cmake --build build-san -j "$(nproc)"
ctest --test-dir build-san --output-on-failure -j "$(nproc)"
