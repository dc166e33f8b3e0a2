#!/bin/bash
# `tissueq sweep --slurm` against a real single-node Slurm started here
# (slurm-local.sh), issue 18 item 4:
#  1. 2 scenes x 2 seeds x 3 methods (short training) submitted as an array
#     (--array-max 2, 3 runs per task), collected: every run measured, and
#     runs.csv equal to a local `--jobs 2` sweep's (but the wall time column);
#  2. resume: one record deleted, one turned back to "started": re-submitting
#     runs exactly those 2 (one task), every other run.json untouched (bytes
#     and mtime);
#  3. a run that hangs (a 400 000-action training) is killed by its task's
#     1-minute time limit and collected as failed, not lost.
# Usage: test-slurm-sweep.sh TISSUEQ_BIN SOURCE_DIR. Exit 77: no Slurm here.
set -u
BIN=$1
SRC=$2
here=$(cd "$(dirname "$0")" && pwd)
. "$here/slurm-local.sh"
T=$(mktemp -d /tmp/tq-slurm.XXXXXX)
cleanup() { slurm_down; rm -rf "$T"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
t0=$(date +%s)

slurm_up "$T/slurm"
rc=$?
[ $rc = 0 ] || exit $rc
echo "slurm up in $(($(date +%s) - t0)) s: $(sinfo -h -o '%P %t %c cpus')"

# Short scenes: C1 and C2 with 2 x 25 actions of training.
for c in c1 c2; do
  sed 's/^training: .*/training: { episodes: 2, actions_per_episode: 25, gamma: 0.9, success_reward: 0.08 }/' \
    "$SRC/scenes/$c.yaml" >"$T/$c.yaml"
done
out=$T/sw
"$BIN" sweep --scenes "$T/c1.yaml" "$T/c2.yaml" --seeds 1-2 --out "$out" --slurm --array-max 2 \
  --runs-per-task 3 --time-limit 5 || fail "submit"
grep -q '^#SBATCH --array=0-3%2$' "$out/slurm/sweep.sbatch" || fail "array line: $(grep array "$out/slurm/sweep.sbatch")"
slurm_wait_idle 300 || fail "jobs did not end"
"$BIN" sweep collect "$out" >/dev/null || fail "collect: $(tail -3 "$out/sweep.md")"
[ "$(grep -c '"outcome": "measured"' "$out"/*/*/s*/run.json | awk -F: '{s+=$2} END {print s}')" = 12 ] ||
  fail "not 12 measured records"
ls "$out"/slurm/task-*_*.log >/dev/null || fail "no task logs"
echo "submitted, ran and collected 12 runs in $(($(date +%s) - t0)) s"

# The same sweep run locally: the same per-run table (scene_file differs: absolute).
"$BIN" sweep --scenes "$T/c1.yaml" "$T/c2.yaml" --seeds 1-2 --out "$T/local" --jobs 2 >/dev/null ||
  fail "local sweep"
strip() { cut -d, -f1,3-10,12- "$1"; }  # without scene_file (2) and train_wall_s (11)
diff <(strip "$out/runs.csv") <(strip "$T/local/runs.csv") || fail "runs.csv differs from the local sweep's"
echo "runs.csv equals the local sweep's"

# Resume: a lost record and a partial ("started") one.
rm "$out/c1/qlearning/s2/run.json"
python3 - "$out/c2/random/s1/run.json" <<'EOF' || fail "edit"
import json, sys
p = sys.argv[1]; j = json.load(open(p))
j = {k: j[k] for k in ("format", "scene_file", "scene", "scene_hash", "method", "seed")}
j.update(outcome="started", started_by="test", slurm_job="", started_at_unix=0)
open(p, "w").write(json.dumps(j))
EOF
find "$out" -name run.json -exec stat -c '%n %Y %s' {} + | sort >"$T/before"
find "$out" -name run.json -exec md5sum {} + | sort >>"$T/before"
sleep 1.1
msg=$("$BIN" sweep --scenes "$T/c1.yaml" "$T/c2.yaml" --seeds 1-2 --out "$out" --slurm \
  --runs-per-task 3 --time-limit 5) || fail "resubmit"
echo "$msg" | grep -q ': 2 runs in 1 array tasks' || fail "resubmission: $msg"
slurm_wait_idle 300 || fail "resumed job did not end"
"$BIN" sweep collect "$out" >/dev/null || fail "collect after resume"
find "$out" -name run.json -exec stat -c '%n %Y %s' {} + | sort >"$T/after"
find "$out" -name run.json -exec md5sum {} + | sort >>"$T/after"
changed=$(diff "$T/before" "$T/after" | grep '^>' | grep -c -v -e c1/qlearning/s2/ -e c2/random/s1/)
[ "$changed" = 0 ] || fail "a finished run was redone: $(diff "$T/before" "$T/after")"
grep -q '"outcome": "measured"' "$out/c1/qlearning/s2/run.json" || fail "lost run not redone"
grep -q '"outcome": "measured"' "$out/c2/random/s1/run.json" || fail "partial run not redone"
msg=$("$BIN" sweep --scenes "$T/c1.yaml" "$T/c2.yaml" --seeds 1-2 --out "$out" --slurm) || fail "3rd submit"
echo "$msg" | grep -q 'nothing submitted' || fail "a finished sweep was submitted again: $msg"
echo "resume redid only the 2 unfinished runs ($(($(date +%s) - t0)) s)"

# A hung run: killed by the task's time limit (1 min), collected as failed.
sed 's/^training: .*/training: { episodes: 2000, actions_per_episode: 200, gamma: 0.9, success_reward: 0.08 }/' \
  "$SRC/scenes/c1.yaml" >"$T/hang.yaml"
hang=$T/hang
"$BIN" sweep --scenes "$T/hang.yaml" --seeds 1 --no-baselines --out "$hang" --slurm --time-limit 1 ||
  fail "submit hang"
slurm_wait_idle 240 || fail "the time limit did not end the hung task"
"$BIN" sweep collect "$hang" >/dev/null
[ $? = 1 ] || fail "collect of a killed run must exit 1"
grep -q 'no end record: killed' "$hang/hang/qlearning/s1/run.json" || fail "killed run: $(cat "$hang/hang/qlearning/s1/run.json")"
grep -q '"failed_to_run": 1' "$hang/sweep.json" || fail "sweep.json: $(cat "$hang/sweep.json")"
echo "the hung run was killed by the time limit and recorded as failed:"
grep '"failure"' "$hang/hang/qlearning/s1/run.json"
echo "PASS in $(($(date +%s) - t0)) s"
