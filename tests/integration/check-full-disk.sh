#!/usr/bin/env bash
# Full disks and outputs that cannot be written (issue 15, item 1;
# docs/robustness.md, "Transactional outputs and resume"), through the real
# binary:
#   real ENOSPC: a small tmpfs mounted in a private mount namespace
#     (unshare -rm: no root needed where unprivileged user namespaces are
#     allowed); the cases render, train into a used folder, test
#   one file too big: RLIMIT_FSIZE with SIGXFSZ ignored (write() then fails
#     with EFBIG at that file only), to fail the plot and not the policy
# Usage: check-full-disk.sh TISSUEQ_BIN SCENES_DIR. Exit 77 (skipped) when no
# mount namespace can be made (the RLIMIT cases need nothing and always run
# first).
set -uo pipefail
bin=$1
scenes=$2
scene="$scenes/c1.yaml"
work=$(mktemp -d "${TMPDIR:-/tmp}/tissueq-disk.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail=0
die() { echo "check-full-disk: $*" >&2; fail=1; }
budget=(--episodes 2 --actions 20 --quiet)

# A folder is never two runs: a summary.json there is the new run's (seed),
# and no staging folder is left.
check_folder() {  # dir seed
  local d=$1 seed=$2
  if [[ -f "$d/summary.json" ]]; then
    grep -q "\"seed\": $seed" "$d/summary.json" || die "$d/summary.json is not seed $seed's"
  fi
  if [[ -f "$d/policy.json" ]]; then
    grep -q "\"seed\": $seed" "$d/policy.json" || die "$d/policy.json is another run's"
  fi
  ls -a "$d" | grep -q '^\.tissueq-staging' && die "$d: a staging folder was left"
  ls "$d" | grep -q '\.tmp\.' && die "$d: a temporary file was left"
  return 0
}

# 1. RLIMIT_FSIZE 24 KiB: the policy, the CSV and the summary fit, the
# reward plot (~45 KiB) does not. The policy must be kept, the plot named.
(trap '' XFSZ; ulimit -f 24; exec "$bin" train --scene "$scene" --seed 4 "${budget[@]}" \
  --out "$work/plot") 2>"$work/plot.err"
rc=$?
[[ $rc -eq 1 ]] || die "train with a plot too big: exit $rc, want 1"
grep -q "reward.png: write failed: File too large" "$work/plot.err" || die "no reward.png line: $(cat "$work/plot.err")"
[[ -s "$work/plot/policy.json" ]] || die "the policy was lost with the plot"
[[ -f "$work/plot/reward.png" ]] && die "a partial reward.png was left"
grep -q '"outputs_failed": \[' "$work/plot/summary.json" 2>/dev/null || die "summary.json does not list the failed plot"
check_folder "$work/plot" 4

# 2. RLIMIT_FSIZE on `test`: episode.avi cannot be whole; it is named, not left.
"$bin" train --scene "$scene" --seed 4 "${budget[@]}" --out "$work/pol" >/dev/null 2>&1 ||
  die "setup train failed"
(trap '' XFSZ; ulimit -f 24; exec "$bin" test --scene "$scene" --policy "$work/pol/policy.json" \
  --actions 20 --quiet --out "$work/test") 2>"$work/test.err"
rc=$?
[[ $rc -eq 1 ]] || die "test with a video too big: exit $rc, want 1"
grep -q "episode.avi: write failed" "$work/test.err" || die "no episode.avi line: $(cat "$work/test.err")"
grep -v '^tissueq: ' "$work/test.err" | grep -q . && die "test with a video too big: stray stderr: $(cat "$work/test.err")"
[[ -f "$work/test/episode.avi" ]] && die "a truncated episode.avi was left"
[[ -f "$work/test/summary.json" ]] || die "test.csv without a summary"

# Real full disks need a mount namespace.
if ! unshare -rm true 2>/dev/null; then
  echo "check-full-disk: no mount namespace (unshare -rm): tmpfs cases skipped"
  [[ $fail -eq 0 ]] || exit 1
  exit 77
fi

# Runs "$@" inside a private 2 MiB tmpfs on $work/disk after filling it up
# to $1 KiB free (0: full). The old folder to rerun into is copied in first.
on_small_disk() {  # free_kib old_dir_or_- command...
  local free=$1 old=$2
  shift 2
  mkdir -p "$work/disk"
  unshare -rm bash -c '
    set -u
    disk=$1
    mount -t tmpfs -o size=2m tmpfs "$disk" || exit 90
    if [[ "$2" != - ]]; then cp -r "$2" "$1/D"; else mkdir "$1/D"; fi
    avail=$(df -k --output=avail "$1" | tail -1)
    fill=$(( avail - $3 ))
    (( fill > 0 )) && dd if=/dev/zero of="$1/fill" bs=1k count=$fill status=none 2>/dev/null
    shift 3
    "$@"
    rc=$?
    ls -a "$disk/D" 2>/dev/null | sed "s/^/ls: /"
    for f in "$disk"/D/summary.json "$disk"/D/policy.json; do
      [[ -f $f ]] && sed "s|^|$(basename $f): |" "$f"
    done
    for f in "$disk"/D/*; do [[ -f $f ]] && echo "md5: $(basename "$f") $(md5sum < "$f" | cut -c1-32)"; done
    exit $rc' _ "$work/disk" "$old" "$free" "$@"
}

# 3. render onto a full disk: an error naming the PNG, no file left.
for free in 0 8 24 32; do
  on_small_disk $free - "$bin" render --scene "$scene" --out "$work/disk/D/r.png" \
    >"$work/r.out" 2>"$work/r.err"
  rc=$?
  [[ $rc -eq 1 ]] || die "render with $free KiB free: exit $rc, want 1"
  grep -q "r.png" "$work/r.err" || die "render's error does not name the PNG: $(cat "$work/r.err")"
  grep -q '"ttp"' "$work/r.out" && die "render printed its success JSON with $free KiB free"
  grep -q '^ls: r.png' "$work/r.out" && die "render left a PNG with $free KiB free"
done

# 4. train into a used folder on a disk that fills up during the run: never
# the new train.csv beside the old summary or policy.
"$bin" train --scene "$scene" --seed 4 "${budget[@]}" --out "$work/old" >/dev/null 2>&1 ||
  die "setup train failed"
for free in 4 12 24 48; do
  on_small_disk "$free" "$work/old" "$bin" train --scene "$scene" --seed 5 "${budget[@]}" \
    --out "$work/disk/D" >"$work/t$free.out" 2>"$work/t$free.err"
  rc=$?
  [[ $rc -eq 90 ]] && { echo "check-full-disk: tmpfs mount refused: skipped"; exit 77; }
  if grep -q '^summary.json: .*"seed": 4' "$work/t$free.out"; then
    # The old summary may stay only with every old file as it was.
    for f in train.csv policy.json reward.png; do
      old=$(md5sum < "$work/old/$f" | cut -c1-32)
      grep -q "^md5: $f $old\$" "$work/t$free.out" ||
        die "free $free KiB: the old summary.json beside another $f"
    done
  elif grep -q '^summary.json: ' "$work/t$free.out"; then
    if grep -q '^policy.json: ' "$work/t$free.out"; then
      grep -q '^policy.json: .*"seed": 5' "$work/t$free.out" ||
        die "free $free KiB: the old policy.json beside the new summary"
    fi
  fi
  grep -q '^ls: \.tissueq-staging' "$work/t$free.out" && die "free $free KiB: staging left"
  if [[ $rc -ne 0 ]]; then
    [[ -s "$work/t$free.err" ]] || die "free $free KiB: exit $rc and no line on stderr"
    grep -v '^tissueq: ' "$work/t$free.err" | grep -q . && die "free $free KiB: stray stderr: $(cat "$work/t$free.err")"
  fi
done

# 5. test on a full disk: no episode.avi or test.csv without a summary.
on_small_disk 0 - "$bin" test --scene "$scene" --policy "$work/pol/policy.json" --actions 20 \
  --quiet --out "$work/disk/D" >"$work/x.out" 2>"$work/x.err"
rc=$?
[[ $rc -eq 1 ]] || die "test on a full disk: exit $rc, want 1"
grep -v '^tissueq: ' "$work/x.err" | grep -q . && die "test on a full disk: stray stderr: $(cat "$work/x.err")"
if grep -qE '^ls: (episode.avi|test.csv)$' "$work/x.out"; then
  grep -q '^ls: summary.json$' "$work/x.out" || die "test left outputs without a summary"
fi
[[ -n "${TQ_KEEP:-}" ]] && { trap - EXIT; echo "kept $work"; }
exit $fail
