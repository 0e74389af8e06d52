#!/usr/bin/env bash
# Checks that compare measured GPU times, kept out of ctest (a busy machine made them fail
# through nobody's fault): CI runs this after the test suite and reports the result without
# failing on it. Exit status: 0 all checks passed, 1 a check failed, 2 it could not run.
#   scripts/bench_checks.sh            uses build/ci (GLOAM_BUILD=DIR for another build)
# The checks, about 30 s on the 2-vCPU machine (lavapipe):
#   presets_on_the_front  a small sweep on the courtyard at 320x180 (bench/presets_front.json):
#                         fails when another setting is more than 10 % cheaper (fastest of
#                         the interleaved repeats) and 2 % more accurate than a preset
#                         (docs/tradeoffs.md). Run it on an idle machine to trust a failure.
set -uo pipefail
cd "$(dirname "$0")/.."
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}" GLOAM_VALIDATION=1
build="${GLOAM_BUILD:-build/ci}"
gloam="$build/samples/gloam/gloam"
if [[ ! -x "$gloam" ]]; then
  echo "bench_checks: $gloam not built (cmake --preset ci && cmake --build --preset ci)" >&2
  exit 2
fi
out="$build/test-output"
mkdir -p "$out"
failed=0
run() {
  local name=$1
  shift
  echo "bench_checks: $name"
  local log="$out/bench_$name.log"
  if "$@" >"$log" 2>&1 && ! grep -qE "VUID|SYNC-HAZARD|validation (error|warning)" "$log"; then
    grep -E "^front check" "$log" || true
    echo "bench_checks: $name PASSED"
  else
    grep -vE "^\[[0-9]+/[0-9]+ runs\]" "$log"
    echo "bench_checks: $name FAILED (log: $log)"
    failed=1
  fi
}
run presets_on_the_front "$gloam" bench --sweep bench/presets_front.json \
  --json "$out/presets_front.json" --front-check 0.1,0.02
exit "$failed"
