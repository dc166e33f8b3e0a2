#!/usr/bin/env bash
# Runs the HIL label N times in a row and records each pass (issue 15 item 6:
# "the HIL label 20 times in a row without a failure"). One line per run in
# OUT/runs.tsv (run, start UTC, seconds, load average at start, ctest exit,
# failed tests), each run's ctest output in OUT/run-K.log. Stops at the first
# failing run unless --keep-going; exit 0 only when every run passed.
# Stopped (SIGINT/SIGTERM/SIGHUP), it kills the running ctest and all its
# descendants, qemu included (ctest alone leaves its test's VM running),
# records the run as stopped and exits 128 + signal.
#   tests/hil/repeat-hil.sh BUILD_DIR N OUT_DIR [--keep-going]
set -uo pipefail
[[ $# -ge 3 ]] || { echo "usage: repeat-hil.sh BUILD_DIR N OUT_DIR [--keep-going]" >&2; exit 2; }
build=$1 n=$2 out=$3 keep=${4:-}
[[ $n =~ ^[1-9][0-9]*$ ]] || { echo "repeat-hil: N must be a positive integer, not '$n'" >&2; exit 2; }
[[ -z $keep || $keep == --keep-going ]] || { echo "repeat-hil: unknown option '$keep'" >&2; exit 2; }
[[ -f $build/CTestTestfile.cmake ]] || { echo "repeat-hil: $build: not a configured build" >&2; exit 2; }
mkdir -p "$out"
[[ -f $out/runs.tsv ]] || printf 'run\tstart_utc\tseconds\tload1\tctest_rc\tfailed\n' >"$out/runs.tsv"
passed=0 child=
# The running ctest and every descendant: `timeout` (run-in-vm.sh's, around
# qemu) puts itself in a process group of its own, so the group alone misses it.
tree() {
  local p
  for p in $(pgrep -P "$1"); do tree "$p"; done
  echo "$1"
}
stop() {
  local pids=
  [[ -n $child ]] && pids=$(tree "$child")
  [[ -n $pids ]] && kill -TERM $pids 2>/dev/null
  sleep 1
  [[ -n $pids ]] && kill -KILL $pids 2>/dev/null
  printf '%d\t%s\t%d\t%s\t%s\t%s\n' "$k" "$start" $(( $(date +%s) - t0 )) "$load" stopped - >>"$out/runs.tsv"
  echo "repeat-hil: stopped by SIG$1 in run $k; $passed passed before it" >&2
  exit $((128 + $2))
}
trap 'stop INT 2' INT
trap 'stop TERM 15' TERM
trap 'stop HUP 1' HUP
for ((k = 1; k <= n; k++)); do
  start=$(date -u +%FT%TZ) t0=$(date +%s) load=$(cut -d' ' -f1 /proc/loadavg)
  ctest --test-dir "$build" -L hil --output-on-failure >"$out/run-$k.log" 2>&1 &
  child=$!
  wait "$child"
  rc=$?
  child=
  failed=$(sed -nE '/The following tests FAILED/,$ s/^[[:space:]]*[0-9]+ - ([^ ]+) .*/\1/p' "$out/run-$k.log" | paste -sd, -)
  printf '%d\t%s\t%d\t%s\t%d\t%s\n' "$k" "$start" $(( $(date +%s) - t0 )) "$load" "$rc" "${failed:--}" \
    >>"$out/runs.tsv"
  if [[ $rc == 0 ]]; then
    passed=$((passed + 1))
  elif [[ -z $keep ]]; then
    echo "repeat-hil: run $k failed ($failed); $passed passed before it" >&2
    exit 1
  fi
done
echo "repeat-hil: $passed of $n runs passed ($out/runs.tsv)"
[[ $passed == "$n" ]]
