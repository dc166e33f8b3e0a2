#!/usr/bin/env bash
# Paired, interleaved wall-time comparison of two binaries on the same command:
#   scripts/paired-timing.sh [--same FILE]... OLD_BIN NEW_BIN N -- ARGS...
# runs OLD_BIN ARGS, NEW_BIN ARGS, OLD, NEW, ... N pairs (old first in each
# pair), each with every "@OUT@" in ARGS replaced by a fresh empty folder.
# Prints each pair's process wall seconds (start-up included) and, when the
# run wrote OUT/summary.json with a "wall_s", that too; then the median of
# each binary, the median of the per-pair ratios new/old, and `uptime` before
# and after. --same FILE: cmp OUT/FILE of the two runs of each pair and fail
# (exit 1) when they differ. Exit 2 on a usage error, 1 when a run fails.
set -euo pipefail

usage() {
  echo "usage: $0 [--same FILE]... OLD_BIN NEW_BIN N -- ARGS... (ARGS may hold @OUT@)" >&2
  exit 2
}

same=()
while [[ $# -gt 0 && $1 == --same ]]; do
  [[ $# -ge 2 ]] || usage
  same+=("$2")
  shift 2
done
[[ $# -ge 4 && $4 == -- ]] || usage
old=$1 new=$2 pairs=$3
shift 4
[[ -x $old && -x $new ]] || { echo "$0: OLD_BIN and NEW_BIN must be executables" >&2; exit 2; }
[[ $pairs =~ ^[1-9][0-9]*$ ]] || { echo "$0: N: expected a positive integer" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/paired-timing.XXXXXX")
trap 'rm -rf "$work"' EXIT

# run BIN DIR: runs BIN ARGS with @OUT@ = DIR; prints "wall_s summary_wall_s".
run() {
  local bin=$1 dir=$2 args=() a t0 t1 inner=-
  mkdir -p "$dir"
  for a in "${ARGS[@]}"; do args+=("${a//@OUT@/$dir}"); done
  t0=$(date +%s.%N)
  if ! "$bin" "${args[@]}" >"$dir.log" 2>&1; then
    echo "$0: $bin failed; its output:" >&2
    cat "$dir.log" >&2
    exit 1
  fi
  t1=$(date +%s.%N)
  if [[ -f $dir/summary.json ]]; then
    inner=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("wall_s", "-"))' \
      "$dir/summary.json")
  fi
  echo "$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.6f", b - a}') $inner"
}

div() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.6f\n", a / b}'; }
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

ARGS=("$@")
echo "# uptime before: $(uptime)"
echo "# pair old_wall_s new_wall_s ratio old_summary_wall_s new_summary_wall_s"
: >"$work/old" >"$work/new" >"$work/ratio" >"$work/old_in" >"$work/new_in" >"$work/ratio_in"
for ((p = 1; p <= pairs; ++p)); do
  read -r ow oi < <(run "$old" "$work/old$p")
  read -r nw ni < <(run "$new" "$work/new$p")
  ratio=$(div "$nw" "$ow")
  printf '%d %.3f %.3f %.3f %s %s\n' "$p" "$ow" "$nw" "$ratio" "$oi" "$ni"
  echo "$ow" >>"$work/old"
  echo "$nw" >>"$work/new"
  echo "$ratio" >>"$work/ratio"
  if [[ $oi != - && $ni != - ]]; then
    echo "$oi" >>"$work/old_in"
    echo "$ni" >>"$work/new_in"
    div "$ni" "$oi" >>"$work/ratio_in"
  fi
  for f in "${same[@]}"; do
    if ! cmp -s "$work/old$p/$f" "$work/new$p/$f"; then
      echo "$0: pair $p: $f differs between the two binaries" >&2
      exit 1
    fi
  done
done
printf '# process wall: median old %.3f s, new %.3f s, median ratio new/old %.3f\n' \
  "$(median <"$work/old")" "$(median <"$work/new")" "$(median <"$work/ratio")"
if [[ -s $work/ratio_in ]]; then
  printf '# summary wall_s: median old %.3f s, new %.3f s, median ratio new/old %.3f\n' \
    "$(median <"$work/old_in")" "$(median <"$work/new_in")" "$(median <"$work/ratio_in")"
fi
for f in "${same[@]}"; do echo "# $f: identical in all $pairs pairs"; done
echo "# uptime after: $(uptime)"
