#!/usr/bin/env bash
# The interop matrix through `tissueq run` (ctest hil_interop_*): trains the C1
# policy on the host (seed 2, ~10 s; the VM is too slow to train in), renders
# C1's rest frame on the host (frames/: 0000.png linked 600 times, 300 s at
# the matrix's 2 frames/s, and render.json with its TTP pixels: the `images`
# camera of interop_run.cpp's image_camera_config), then runs test_hil_interop
# in the VM (run-in-vm.sh, one boot) against emulated drives of every
# personality.
#   hil-run-interop.sh TISSUEQ_BIN TEST_BIN SOURCE_DIR [gtest flags]
set -euo pipefail
tissueq=$1 test_bin=$2 src=$3
shift 3
dir=$(mktemp -d /tmp/tissueq-hil-interop.XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$tissueq" train --scene "$src/scenes/c1.yaml" --seed 2 --quiet --out "$dir/train"
mkdir -p "$dir/frames"
"$tissueq" render --scene "$src/scenes/c1.yaml" --out "$dir/frames/0000.png" >"$dir/frames/render.json"
for i in $(seq 1 599); do ln -s 0000.png "$dir/frames/$(printf '%04d' "$i").png"; done
"$(dirname "$0")/run-in-vm.sh" "$test_bin" "$dir/train/policy.json" "$@"
