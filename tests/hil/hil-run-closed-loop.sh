#!/usr/bin/env bash
# The HIL closed loop (ctest hil_run_closed_loop): trains the C1 policy on the
# host (seed 2, the one `tissueq test` solves; the VM is too slow to train in),
# then runs test_hil_run in the VM (run-in-vm.sh) against emulated drives.
#   hil-run-closed-loop.sh TISSUEQ_BIN TEST_HIL_RUN SOURCE_DIR [GTEST FLAGS...]
# (ctest: hil_run_closed_loop runs HilRun.*, four gantry drives;
# hil_run_rcm_closed_loop HilRunRcm.*, six RCM drives, same policy.)
set -euo pipefail
tissueq=$1 test_bin=$2 src=$3
shift 3
dir=$(mktemp -d /tmp/tissueq-hil-run.XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$tissueq" train --scene "$src/scenes/c1.yaml" --seed 2 --quiet --out "$dir/train"
"$(dirname "$0")/run-in-vm.sh" "$test_bin" "$dir/train/policy.json" "$@"
