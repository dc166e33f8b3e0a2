#!/usr/bin/env bash
# The fault tests through `tissueq run` (ctest hil_run_faults): trains a C1
# policy on the host (seed 2, ~10 s; the VM is too slow to train in), then runs
# test_hil_run_faults in the VM (run-in-vm.sh) against emulated drives.
#   hil-run-faults.sh TISSUEQ_BIN TEST_BIN SOURCE_DIR [gtest flags]
set -euo pipefail
tissueq=$1 test_bin=$2 src=$3
shift 3
dir=$(mktemp -d /tmp/tissueq-hil-faults.XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$tissueq" train --scene "$src/scenes/c1.yaml" --seed 2 --quiet --out "$dir/train"
"$(dirname "$0")/run-in-vm.sh" "$test_bin" "$dir/train/policy.json" "$@"
