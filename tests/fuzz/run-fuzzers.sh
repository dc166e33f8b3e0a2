#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-asan/ (preset `fuzz`) and runs
# each for TISSUEQ_FUZZ_SECONDS (default 12) from its seed corpus in
# tests/fuzz/corpus/<target>/. Any crash, leak or sanitizer report fails.
#   tests/fuzz/run-fuzzers.sh SOURCE_DIR TARGET...
set -euo pipefail
src=$1
shift
secs=${TISSUEQ_FUZZ_SECONDS:-12}
cd "$src"
command -v clang++ >/dev/null || { echo "run-fuzzers: clang++ missing (make deps)" >&2; exit 1; }
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "${JOBS:-2}" --target "$@"
work=$(mktemp -d "${TMPDIR:-/tmp}/tissueq-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
for t in "$@"; do
  mkdir -p "$work/$t"
  start=$(date +%s)
  # New inputs go to the scratch dir; the committed seeds stay read-only.
  if ! "$src/build-asan/bin/$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=1024 \
      -print_final_stats=1 -artifact_prefix="$work/" "$work/$t" "$src/tests/fuzz/corpus/$t" \
      >"$work/$t.log" 2>&1; then
    tail -40 "$work/$t.log" >&2
    echo "run-fuzzers: $t FAILED (artifact in the log above)" >&2
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$t.log" | grep -o '[0-9]*$' || echo '?')
  echo "run-fuzzers: $t ok: $runs runs in $(( $(date +%s) - start )) s"
done
