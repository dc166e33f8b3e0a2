#!/usr/bin/env bash
# examples/echo_arm against an installed tissueq: installs the build into a
# scratch prefix, builds the example there with find_package(tissueq) only,
# trains a c1 policy with the installed tissueq, and runs the example's closed
# loop (its own hal::Arm, the simulated camera) on configs/sim-c1.yaml: it must
# exit 0 (no safe stop), the arm must have been sent commands and the
# controller must have decided. Whether the greedy episode reaches the 12.5 px
# goal in real time is printed, not asserted: on a loaded machine the same
# policy's real-time error wanders around 11-12 px, next to the threshold
# (docs/backends.md), and a test that fails with the load is no test.
# Usage: check-example.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/tissueq-example.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/examples/echo_arm" -B "$work/echo" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  >/dev/null
cmake --build "$work/echo" >/dev/null
"$work/prefix/bin/tissueq" train --scene "$src/scenes/c1.yaml" --seed 1 --out "$work/train" \
  --quiet >/dev/null
# The config names its scene relative to itself: run from a copy next to the scenes.
mkdir -p "$work/configs"
cp "$src/configs/sim-c1.yaml" "$work/configs/"
ln -s "$src/scenes" "$work/scenes"
"$work/echo/echo_arm" "$work/configs/sim-c1.yaml" "$work/train/policy.json" | tee "$work/out.txt"
grep -q -E '^echo_arm: [1-9][0-9]* commands, [1-9][0-9]* decisions, final error [0-9.]+ px, success (yes|no)$' \
  "$work/out.txt"
grep -q '^command: g1' "$work/out.txt"
