#!/usr/bin/env bash
# Fuzzing campaign (docs/HARDENING.md): builds the libFuzzer harnesses in build-sanitize/ and
# runs each for SECONDS (default 300) from its committed seed corpus fuzz/corpus/<harness>/.
#   scripts/fuzz.sh [SECONDS] [HARNESS...]     e.g. scripts/fuzz.sh 3600 kl_ball_fuzz
# New interesting inputs accumulate in build-sanitize/fuzz/campaign/<harness>/ (kept between
# campaigns; the source tree is never written); a crash, hang (-timeout=10 s per input) or
# out-of-memory (-rss_limit_mb=2048) leaves its reproducer in build-sanitize/fuzz/artifacts/
# and makes this script fail. Extra libFuzzer flags: FUZZ_ARGS="-jobs=2 -workers=2".
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-300}"
shift || true
harnesses=("$@")
if [ ${#harnesses[@]} -eq 0 ]; then
  for dir in fuzz/corpus/*/; do harnesses+=("$(basename "$dir")"); done
fi

scripts/configure_sanitize.sh
cmake --build build-sanitize --target "${harnesses[@]}"

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
mkdir -p build-sanitize/fuzz/artifacts
status=0
for harness in "${harnesses[@]}"; do
  work="build-sanitize/fuzz/campaign/$harness"
  log="build-sanitize/fuzz/campaign-$harness.log"
  mkdir -p "$work"
  echo "fuzz: $harness for ${seconds}s (log $log)" >&2
  # shellcheck disable=SC2086
  if build-sanitize/fuzz/"$harness" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="build-sanitize/fuzz/artifacts/$harness-" ${FUZZ_ARGS:-} \
      "$work" "fuzz/corpus/$harness" >"$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $harness $result: $runs executions, coverage $cov edges, corpus $(ls "$work" | wc -l) new files" >&2
  [ "$result" = ok ] || tail -40 "$log" >&2
done
exit $status
