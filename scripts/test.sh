#!/usr/bin/env bash
# The whole test suite: set up and build (scripts/setup.sh), run every test with ctest; then
#   build-asan/  the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer
#                (RelWithDebInfo; the heaviest tests run smaller there, FOAMVTK_SANITIZED);
#   build-fuzz/  the libFuzzer targets of the readers (clang, ASan+UBSan), each run for
#                a fixed number of inputs from a fixed seed (FOAMVTK_FUZZ_SCALE times more).
# FOAMVTK_SKIP_SANITIZERS=1 runs the plain tree only.
set -euo pipefail
cd "$(dirname "$0")/.."
FOAMVTK_EXTRA_PACKAGES="clang libclang-rt-14-dev libomp-14-dev" bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
if [ "${FOAMVTK_SKIP_SANITIZERS:-0}" = 1 ]; then exit 0; fi

configure() { # tree, arguments...
  local tree=$1
  shift
  cmake -S . -B "$tree" -G Ninja "$@" > "$tree-configure.log" 2>&1 || {
    cat "$tree-configure.log"; exit 1; }
  rm -f "$tree-configure.log"
}
export ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1
export LSAN_OPTIONS="suppressions=$PWD/Testing/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

configure build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFOAMVTK_SANITIZE=address,undefined
cmake --build build-asan -j "$(nproc)"
ctest --test-dir build-asan --output-on-failure -j "$(nproc)"

CC=clang CXX=clang++ configure build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFOAMVTK_BUILD_TESTING=OFF -DFOAMVTK_BUILD_APPS=OFF -DFOAMVTK_BUILD_FUZZERS=ON \
  -DFOAMVTK_FUZZ_SCALE="${FOAMVTK_FUZZ_SCALE:-1}"
cmake --build build-fuzz -j "$(nproc)" --target FoamFuzzPolyData FoamFuzzSeriesIndex
ctest --test-dir build-fuzz --output-on-failure -j "$(nproc)"
