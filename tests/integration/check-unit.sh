#!/usr/bin/env bash
# Installs the build into a scratch prefix and checks the installed systemd
# unit: `systemd-analyze verify` says nothing (it prints unknown keys and bad
# values as warnings with exit 0, so any output fails), ExecStart names this
# prefix's tissueq, the stop is SIGINT, and TimeoutStopSec leaves room for the
# arm's shutdown timeout of the example configuration.
# Usage: check-unit.sh BUILD_DIR SOURCE_DIR. Exit 77 (skipped) without systemd-analyze.
set -euo pipefail
build=$1
src=$2
command -v systemd-analyze >/dev/null || { echo "check-unit: no systemd-analyze: skipped"; exit 77; }
work=$(mktemp -d "${TMPDIR:-/tmp}/tissueq-unit.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
unit="$work/prefix/lib/systemd/system/tissueq.service"
[[ -s "$unit" ]] || { echo "check-unit: $unit not installed" >&2; exit 1; }
out=$(systemd-analyze verify "$unit" 2>&1) || { echo "$out" >&2; exit 1; }
[[ -z "$out" ]] || { echo "check-unit: systemd-analyze verify: $out" >&2; exit 1; }
grep -qx "ExecStart=$work/prefix/bin/tissueq run --config /etc/tissueq/robot.yaml" "$unit" ||
  { echo "check-unit: ExecStart does not name $work/prefix/bin/tissueq" >&2; exit 1; }
grep -qx "KillSignal=SIGINT" "$unit" || { echo "check-unit: KillSignal is not SIGINT" >&2; exit 1; }
stop_s=$(sed -n 's/^TimeoutStopSec=\([0-9]*\)$/\1/p' "$unit")
[[ -n "$stop_s" ]] || { echo "check-unit: no TimeoutStopSec in seconds" >&2; exit 1; }
example="$src/configs/robot-example.yaml"
if [[ -f "$example" ]]; then
  shut_us=$(sed -n 's/^ *shutdown_timeout_us: *\([0-9]*\).*/\1/p' "$example" | head -1)
  # The shutdown, plus 2 s for the executor's stop and the outputs' fsync.
  if [[ -n "$shut_us" ]] && (( stop_s * 1000000 < shut_us + 2000000 )); then
    echo "check-unit: TimeoutStopSec=$stop_s s does not cover shutdown_timeout_us=$shut_us + 2 s" >&2
    exit 1
  fi
fi
echo "check-unit: $unit verified (TimeoutStopSec=$stop_s)"
