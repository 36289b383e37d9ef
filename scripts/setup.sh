#!/usr/bin/env bash
# Installs the Debian packages of the main job (idempotent): the library, the CLI (build/aags),
# the Python module (build/python, and `pip install .`) and the plots; then builds Release
# into build/ the library, the CLI and the Python module. What only the tests need (GoogleTest,
# Google Benchmark, pytest, clang-14, Slurm, Chromium...) is installed by scripts/test.sh
# (through --test-deps below) before it builds them. A fresh build/ is configured without the
# test programs, benchmarks and fuzzers (most of a full build's time); scripts/test.sh turns
# them on in the same build/. An existing build/ keeps its options, and only the two targets
# are built either way.
#   scripts/setup.sh             install what is missing, then configure and build
#   scripts/setup.sh --deps-only install what the main job needs, build nothing
#   scripts/setup.sh --test-deps install what the main job and the tests need, build nothing
set -euo pipefail
cd "$(dirname "$0")/.."

main_packages=(
  build-essential cmake ninja-build
  libcli11-dev nlohmann-json3-dev libeigen3-dev     # CLI parsing, JSON, small dense solves
  pybind11-dev python3-dev python3-numpy            # Python bindings (for /usr/bin/python3)
  python3-matplotlib                                # plots (scripts/plot_results.py)
  python3-pip python3-venv python3-setuptools python3-wheel  # pip install . (pyproject.toml)
)
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev        # C++ tests and benchmarks
  python3-pytest                                    # the Python tests
  clang-14 libclang-rt-14-dev                       # sanitizers and libFuzzer harnesses
  slurm-wlm munge                                   # the real-cluster test of aags submit
  chromium chromium-driver python3-selenium         # the inspector page's browser test (docs/INSPECT.md)
)

case "${1:-}" in
  ""|--deps-only|--test-deps) ;;
  *) echo "setup: unknown argument '$1' (allowed: none, --deps-only, --test-deps)" >&2; exit 2 ;;
esac
packages=("${main_packages[@]}")
[ "${1:-}" = "--test-deps" ] && packages+=("${test_packages[@]}")
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if [ ${#missing[@]} -gt 0 ]; then
  $sudo apt-get update -qq
  echo "setup: installing ${missing[*]}" >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
case "${1:-}" in --deps-only|--test-deps) exit 0 ;; esac

if [ -f build/CMakeCache.txt ]; then
  cmake -S . -B build >&2
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DAAGS_BUILD_TESTS=OFF -DAAGS_BUILD_BENCHMARKS=OFF >&2
fi
cmake --build build --target aags_cli aags_python >&2
