#!/usr/bin/env bash
# The project's test command (README, .ci/run): installs the missing packages of the main job
# and of the tests (scripts/setup.sh --test-deps: GoogleTest, Google Benchmark, pytest,
# clang-14, Slurm, Chromium and its driver, Selenium), builds Release
# into build/ and runs the whole suite through ctest; then the hardening pass
# (docs/HARDENING.md): every C++ test again, built with clang-14 under AddressSanitizer and
# UndefinedBehaviorSanitizer in build-sanitize/ (the CLI tests run the sanitized `aags`),
# the libFuzzer harnesses replaying their committed corpora, and a short fixed-seed fuzz
# run of each. AAGS_TEST_SANITIZE=0 skips the hardening pass (quick local runs only).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup.sh --test-deps
# The same build/ as scripts/setup.sh, with the tests and benchmarks turned on (setup.sh
# configures a fresh build/ without them); on a build/ that has them this changes nothing.
if [ -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DAAGS_BUILD_TESTS=ON -DAAGS_BUILD_BENCHMARKS=ON
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DAAGS_BUILD_TESTS=ON -DAAGS_BUILD_BENCHMARKS=ON
fi
cmake --build build
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600

[ "${AAGS_TEST_SANITIZE:-1}" = 0 ] && exit 0
scripts/configure_sanitize.sh
cmake --build build-sanitize
# The four heaviest randomised cases (thousands of random solves; 5 of the sanitized pass's
# 11 CPU minutes) run in the Release pass above only; every test file keeps its other cases.
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" --timeout 900 \
  -E 'Dist2Belief\.(RandomCountsGiveValidBeliefFunctionsInsideTheIntervalCredalSet|NonNegativeSolutionAgreesWithAPlainReferenceSolver|MergedCellValuesBoundEveryChoiceOfMemberValues)|NumericalEdgeBelief\.ManyOutcomesAreMergedIntoValidBeliefFunctions'

