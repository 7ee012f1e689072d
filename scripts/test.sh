#!/usr/bin/env bash
# The whole test suite: set up and build (scripts/setup.sh), then run every test with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
