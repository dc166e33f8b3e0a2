#!/usr/bin/env bash
# The main job, end to end: train the Q-learner on configuration C1 of the
# paper (10 x 200 actions on the simulated plant), test it greedily, and say
# where the plots are.
set -euo pipefail
build=${1:-build}
bin="$build/bin"
out=out/demo
mkdir -p "$out"
# Seed 2: a representative success (seed 1 is one of the C1 failures listed in
# docs/reproduction.md; any seed: SEED=N make demo).
seed=${SEED:-2}
echo "== train C1 (seed $seed): 10 episodes x 200 actions, rendering and tracking included"
"$bin/tissueq" train --scene scenes/c1.yaml --seed "$seed" --out "$out/c1/train"
echo "== test C1: one greedy episode"
"$bin/tissueq" test --scene scenes/c1.yaml --policy "$out/c1/train/policy.json" --out "$out/c1/test"
echo "== realtime loop against cyclictest (1 s, 1 kHz)"
"$bin/tissueq" bench loop --hz 1000 --seconds 1 --rounds 1 --json "$out/bench-loop.json" >/dev/null
echo "demo: plots in $out/c1/train/reward.png (Fig. 4a), $out/c1/test/error.png (Fig. 4b),"
echo "      $out/c1/test/frames.png (Fig. 3), video $out/c1/test/episode.avi;"
echo "      summaries $out/c1/*/summary.json, loop latency $out/bench-loop.json"
