#!/usr/bin/env bash
# `tissueq can scan` on a real SocketCAN bus (ctest hil_can_scan, run inside the
# VM by run-in-vm.sh): four emulated drives of four personalities must be found
# with their identity and PDOs, and judged "will start" with
# configs/robot-vcan.yaml (exit 0); a bus whose node 3 has no CSP must be
# judged "will NOT start" naming 0x6502 (exit 3, the code `tissueq run` would
# refuse with). The outputs are printed whole: docs/hal_can.md pastes them.
#   hil-can-scan.sh TISSUEQ_BIN DRIVE_EMU SOURCE_DIR
set -uo pipefail
tq=$1 emu=$2 src=$3
dir=$(mktemp -d /tmp/tissueq-hil-scan.XXXXXX)
trap 'rm -rf "$dir"' EXIT
fails=0
check() {  # check WHAT COMMAND...: count a failure, say which
  if ! "${@:2}"; then echo "hil-can-scan: FAILED: $1"; fails=$((fails + 1)); fi
}
scan_bus() {  # scan_bus PROFILES OUT: emulator on nodes 1-4, scan with the config
  "$emu" --iface vcan0 --nodes 1-4 --profile "$1" >"$dir/emu.log" 2>&1 &
  local pid=$!
  sleep 3
  (cd "$src" && "$tq" can scan --iface vcan0 --nodes 1-8 --config configs/robot-vcan.yaml \
    --json "$2.json") >"$2.txt" 2>&1
  echo $? >"$2.rc"
  kill "$pid"; wait "$pid" 2>/dev/null
  echo "=== --profile $1: exit $(cat "$2.rc")"; cat "$2.txt"
}
scan_bus 1:minimal,2:fixed-mapping,3:strict-remap,4:boots-in-fault "$dir/mixed"
check "mixed bus exit 0" test "$(cat "$dir/mixed.rc")" = 0
check "mixed bus: 4 nodes found" grep -q '^vcan0: 4 node(s) found' "$dir/mixed.txt"
check "mixed bus will start" grep -q ': tissueq run will start$' "$dir/mixed.txt"
for n in 1 2 3 4; do
  check "node $n will start" grep -q "^  node $n (arm.axes\[$((n - 1))\]): will start$" "$dir/mixed.txt"
done
check "node 1 (minimal) has one identity entry" grep -q '0x1018:0  identity entries       1 (0x01)' "$dir/mixed.txt"
check "node 2 (fixed-mapping) runs in RPDO3" grep -q 'RPDO3 carries 6040+607A now' "$dir/mixed.txt"
check "node 4 boots in fault" grep -q 'statusword 0x0218: in fault now' "$dir/mixed.txt"
check "mixed bus JSON verdict" grep -q '"will_start": true' "$dir/mixed.json"
scan_bus 1:full,2:full,3:no-csp,4:full "$dir/nocsp"
check "no-csp bus exit 3" test "$(cat "$dir/nocsp.rc")" = 3
check "no-csp bus will NOT start" grep -q ': tissueq run will NOT start$' "$dir/nocsp.txt"
check "no-csp names node 3 and 0x6502" grep -q 'node 3.*0x6502' "$dir/nocsp.txt"
echo "hil-can-scan: $fails failure(s)"
[[ $fails == 0 ]]
