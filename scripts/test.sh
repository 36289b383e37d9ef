#!/usr/bin/env bash
# The project's test command (README, .ci/run): installs missing packages, builds Release
# into build/ and runs the whole suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh --deps-only
[ -f build/CMakeCache.txt ] || cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
