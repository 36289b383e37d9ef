#!/usr/bin/env bash
# Installs every Debian package aags needs (idempotent) and builds Release into build/ what
# the main job needs: the library, the CLI (build/aags) and the Python module (build/python).
# A fresh build/ is configured without the test programs, benchmarks and fuzzers (most of a
# full build's time); scripts/test.sh turns them on in the same build/ and builds them. An
# existing build/ keeps its options, and only the three targets are built either way.
#   scripts/setup.sh             install what is missing, then configure and build
#   scripts/setup.sh --deps-only install what is missing, build nothing
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  libcli11-dev nlohmann-json3-dev libeigen3-dev     # CLI parsing, JSON, small dense solves
  libgtest-dev libgmock-dev libbenchmark-dev        # tests and benchmarks
  pybind11-dev python3-dev python3-numpy            # Python bindings (for /usr/bin/python3)
  python3-matplotlib python3-pytest                 # plots and Python tests
  python3-pip python3-venv python3-setuptools python3-wheel  # pip install . (pyproject.toml)
  clang-14 libclang-rt-14-dev                       # sanitizers and libFuzzer harnesses
  slurm-wlm munge                                   # the real-cluster test of aags submit
  chromium chromium-driver python3-selenium         # the inspector page's browser test (docs/INSPECT.md)
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
[ "${1:-}" = "--deps-only" ] && exit 0

if [ -f build/CMakeCache.txt ]; then
  cmake -S . -B build >&2
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DAAGS_BUILD_TESTS=OFF -DAAGS_BUILD_BENCHMARKS=OFF >&2
fi
cmake --build build --target aags_cli aags_python >&2
