#!/usr/bin/env bash
# The main job, end to end, with what the project can do today.
set -euo pipefail
build=${1:-build}
bin="$build/bin"
out=out/demo
mkdir -p "$out"
echo "== realtime loop against cyclictest (2 s each side, 1 kHz)"
"$bin/tissueq" bench loop --hz 1000 --seconds 2 --rounds 2 --json "$out/bench-loop.json"
echo "demo: figures in $out/"
