#!/usr/bin/env bash
# Installs the built project into a scratch prefix and builds examples/find_package and
# examples/custom_env against it with find_package(aags): the exported CMake package works
# for another project, and the user-environment example compiles and runs all three planners.
set -euo pipefail
build_dir=$1
source_dir=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build_dir" --prefix "$scratch/prefix" >/dev/null
test -x "$scratch/prefix/bin/aags"
test -f "$scratch/prefix/include/aags/dist2belief.hpp"
cmake -S "$source_dir/examples/find_package" -B "$scratch/consumer" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/consumer" >/dev/null
output=$("$scratch/consumer/consumer")
echo "consumer printed: $output"
# The installed CLI computes the same bounds as the consumer linked against the library.
cli=$("$scratch/prefix/bin/aags" belief --counts 4,3,2,1 --values 1,2,3,4 --json |
  /usr/bin/python3 -c 'import json, sys; d = json.load(sys.stdin); print("%.6f %.6f" % (d["lower"], d["upper"]))')
echo "installed aags printed: $cli"
[ "$output" = "$cli" ]
cmake -S "$source_dir/examples/custom_env" -B "$scratch/custom_env" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/custom_env" >/dev/null
episodes=$("$scratch/custom_env/cliff_walk")
echo "custom_env printed: $episodes"
# One line per policy, each with its metrics; every planner reaches the far end of the corridor.
printf '%s\n' "$episodes" | /usr/bin/python3 -c '
import json, sys
lines = [json.loads(line) for line in sys.stdin]
assert [line["policy"] for line in lines] == ["random", "aags", "gbop", "uct"], lines
for line in lines[1:]:
    assert line["metrics"]["first_step_at_goal"] is not None, line
'
