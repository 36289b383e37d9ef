#!/usr/bin/env bash
# Configures build-sanitize/ (docs/HARDENING.md) unless it is configured already: clang-14,
# ASan + UBSan + libFuzzer coverage on every target, assertions on (the "Sanitize" build
# type adds neither -O nor -DNDEBUG; AAGS_SANITIZE adds -O0), no benchmarks, no Python
# module. Used by scripts/test.sh and scripts/fuzz.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build-sanitize/CMakeCache.txt ] && exit 0
CC=clang-14 CXX=clang++-14 cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
  -DAAGS_SANITIZE=ON -DAAGS_FUZZ=ON -DAAGS_BUILD_BENCHMARKS=OFF -DAAGS_BUILD_PYTHON=OFF
