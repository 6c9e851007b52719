#!/usr/bin/env bash
# `tracer submit slurm` without --now (no Slurm needed): the generated job
# array script's #SBATCH lines, absolute paths and task mapping; the mapping
# is exercised by running array.sbatch with SLURM_ARRAY_TASK_ID set as Slurm
# would. Also: a bad spec never produces a script, --tasks above the trial
# count is refused, the merge refuses missing shards, and a folder holding
# shards of another submission is refused.
#   usage: submit_script_test.sh TRACER [SOURCE_DIR]
set -euo pipefail
TRACER=$(readlink -f "$1")
SRC=$(readlink -f "${2:-$(dirname "$0")/../..}")
. "$SRC/tests/scaling/lib.sh"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
SPEC=$(readlink -f "$SRC/tests/fixtures/specs/valid_minimal.json")
cd "$WORK"  # a relative --out resolves against the current folder

# A bad spec never reaches the queue: exit 1, nothing written.
if "$TRACER" submit slurm "$SRC/tests/fixtures/specs/bad/beta_negative.json" --tasks 2 --out bad >bad.log 2>&1; then
  fail "a bad spec was accepted"
fi
grep -q "invalid" bad.log || fail "no validation message: $(cat bad.log)"
[ ! -e bad ] || fail "a bad spec produced files"
if "$TRACER" submit slurm "$SPEC" --tasks 2 --set repeats=0 --out bad >bad.log 2>&1; then fail "repeats=0 accepted"; fi
[ ! -e bad ] || fail "a bad override produced files"
# More tasks than trials (2 conditions x 2 contexts x 2 repeats = 8).
if "$TRACER" submit slurm "$SPEC" --tasks 9 --set repeats=2 --out bad >bad.log 2>&1; then fail "--tasks 9 accepted"; fi
grep -q "only 8 trials" bad.log || fail "unclear --tasks message: $(cat bad.log)"
# --partition is a Slurm option: usage error with --local.
rc=0; "$TRACER" submit slurm "$SPEC" --tasks 2 --local --partition x >bad.log 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "--local --partition: expected exit 2, got $rc"

"$TRACER" submit slurm "$SPEC" --tasks 4 --partition short --time 00:10:00 --cpus-per-task 2 \
  --set repeats=2 --out rel/out >submit.log
OUT=$WORK/rel/out
A=$OUT/array.sbatch
M=$OUT/merge.sbatch
S=$OUT/submit.sh
for f in "$A" "$M" "$S"; do
  [ -x "$f" ] || fail "$f missing or not executable"
  bash -n "$f" || fail "$f: syntax error"
done
[ -d "$OUT/logs" ] || fail "logs/ not created (Slurm does not create --output folders)"
grep -q "submit with: $OUT/submit.sh" submit.log || fail "no submit hint: $(cat submit.log)"

expect_line() {  # FILE LINE: LINE occurs verbatim as a whole line
  grep -qxF -- "$2" "$1" || { sed 's/^/  | /' "$1" >&2; fail "$(basename "$1"): no line '$2'"; }
}
expect_line "$A" '#!/bin/bash'
expect_line "$A" '#SBATCH --job-name=tracer-minimal'
expect_line "$A" '#SBATCH --array=0-3'
expect_line "$A" '#SBATCH --ntasks=1'
expect_line "$A" '#SBATCH --cpus-per-task=2'
expect_line "$A" '#SBATCH --partition=short'
expect_line "$A" '#SBATCH --time=00:10:00'
expect_line "$A" "#SBATCH --chdir=$OUT"
expect_line "$A" "#SBATCH --output=$OUT/logs/shard_%a_job%A.out"
expect_line "$A" "TRACER='$TRACER'"
expect_line "$A" "SPEC='$SPEC'"
expect_line "$A" "OUT='$OUT'"
expect_line "$A" "SETS=( --set 'repeats=2' )"
grep -qE '^TASK_COUNT=4( |$)' "$A" || fail "array.sbatch: TASK_COUNT is not 4"
grep -qF 'TASK_INDEX=${SLURM_ARRAY_TASK_ID:?' "$A" || fail "array.sbatch: task index not from SLURM_ARRAY_TASK_ID"
grep -qF 'SLURM_ARRAY_TASK_COUNT' "$A" || fail "array.sbatch: SLURM_ARRAY_TASK_COUNT not checked"
grep -qF -- 'shard_run "$TASK_INDEX"' "$A" || fail "array.sbatch: the task does not run its shard"
grep -qF -- '--task-index "$1" --task-count "$TASK_COUNT"' "$A" || fail "array.sbatch: no shard flags"
grep -qF -- '--db "$OUT/shard_$1.sqlite" --resume' "$A" || fail "array.sbatch: no resumable shard database"
# The directives must come before the first command, or sbatch ignores them.
first_cmd=$(grep -nvE '^(#|$)' "$A" | head -1 | cut -d: -f1)
last_directive=$(grep -n '^#SBATCH' "$A" | tail -1 | cut -d: -f1)
[ "$last_directive" -lt "$first_cmd" ] || fail "array.sbatch: #SBATCH after the first command"

expect_line "$M" '#SBATCH --job-name=tracer-minimal-merge'
expect_line "$M" '#SBATCH --partition=short'
expect_line "$M" '#SBATCH --time=00:10:00'
expect_line "$M" '#SBATCH --kill-on-invalid-dep=yes'
expect_line "$M" "#SBATCH --output=$OUT/logs/merge_job%j.out"
grep -q '^#SBATCH --array' "$M" && fail "merge.sbatch must not be an array"
grep -qF '"$TRACER" merge' "$M" || fail "merge.sbatch: no tracer merge"
grep -qF 'sbatch --parsable "$@" "$OUT/array.sbatch"' "$S" || fail "submit.sh: array submission"
grep -qF -- '--dependency=afterok:"$array" "$OUT/merge.sbatch"' "$S" || fail "submit.sh: dependent merge"
[ -f "$OUT/submission.json" ] || fail "no submission.json"

# Task mapping, run as Slurm would run array task 1 of 4: shard 1 holds
# exactly the trials `tracer run --dry-run --task-index 1 --task-count 4` lists
# (episode id = experiment id x 10^7 + trial index + 1, DeterministicEpisodeId).
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=4 SLURM_ARRAY_JOB_ID=42 SLURM_CPUS_PER_TASK=1 \
  bash "$A" >task1.log 2>&1 || { cat task1.log; fail "array task 1 failed"; }
want=$("$TRACER" run "$SPEC" --set repeats=2 --dry-run --task-index 1 --task-count 4 |
  awk 'NR > 2 {print $1}' | paste -sd,)
got=$(sqlite3 "$OUT/shard_1.sqlite" \
  "SELECT group_concat(i) FROM (SELECT episode_id % 10000000 - 1 AS i FROM episode ORDER BY i)")
[ "$want" = "1,5" ] || fail "dry run lists trials '$want' for shard 1 of 4, expected 1,5"
[ "$got" = "$want" ] || fail "shard_1.sqlite holds trials '$got', expected '$want'"
grep -q "shard 1 of 4" task1.log || fail "no shard line in the task log"
# A partial resubmission (sbatch --array=1: SLURM_ARRAY_TASK_COUNT=1) still
# runs shard 1 of 4, and resumes it: nothing is rerun.
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=1 bash "$A" >task1b.log 2>&1 || { cat task1b.log; fail "rerun failed"; }
grep -q "partial resubmission" task1b.log || fail "partial resubmission not reported"
grep -q "2 already stored, 0 run" task1b.log || { cat task1b.log; fail "rerun did not resume"; }
# Not an array task / a task id beyond the shard count: refused.
if bash "$A" >bad.log 2>&1; then fail "array.sbatch ran without SLURM_ARRAY_TASK_ID"; fi
if SLURM_ARRAY_TASK_ID=4 bash "$A" >bad.log 2>&1; then fail "task id 4 of 4 accepted"; fi
# The merge refuses while shards are missing and writes no merged database.
if bash "$M" >merge.log 2>&1; then fail "merge ran with shards missing"; fi
grep -q "shard_0.sqlite is missing" merge.log || fail "unclear merge message: $(cat merge.log)"
[ ! -e "$OUT/merged.sqlite" ] || fail "merged.sqlite written from missing shards"

# Regenerating the same submission is fine; another shard count or spec over
# existing shards is refused.
"$TRACER" submit slurm "$SPEC" --tasks 4 --set repeats=2 --out rel/out >/dev/null || fail "regeneration refused"
if "$TRACER" submit slurm "$SPEC" --tasks 2 --set repeats=2 --out rel/out >bad.log 2>&1; then
  fail "another --tasks over existing shards accepted"
fi
grep -q "holds shards of another submission" bad.log || fail "unclear message: $(cat bad.log)"
if "$TRACER" submit slurm "$SPEC" --tasks 4 --set repeats=3 --out rel/out >bad.log 2>&1; then
  fail "another spec over existing shards accepted"
fi
# Default folder: results/slurm_<name> under the current folder.
"$TRACER" submit slurm "$SPEC" --tasks 2 >/dev/null
[ -f "$WORK/results/slurm_minimal/array.sbatch" ] || fail "default folder not results/slurm_minimal"
echo "submit slurm: scripts, #SBATCH lines and task mapping as expected"
