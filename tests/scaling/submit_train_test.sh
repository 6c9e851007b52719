#!/usr/bin/env bash
# `tracer submit slurm` on a training spec (sharded ARS populations,
# docs/scaling.md): the Slurm scripts map SLURM_ARRAY_TASK_ID onto the task
# flags, and `--local --now` (3 tasks per iteration, xargs -P) trains the
# same policy as one `tracer train` process; rerunning has nothing to do.
#   usage: submit_train_test.sh TRACER [SOURCE_DIR]
set -euo pipefail
TRACER=$(readlink -f "$1")
SRC=$(readlink -f "${2:-$(dirname "$0")/../..}")
. "$SRC/tests/scaling/lib.sh"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
SPEC=$SRC/tests/fixtures/specs/train_tiny.json
# nmpc, so that Θ moves the robot and the policies can differ.
SETS=(--set 'execution.plugin="nmpc"' --set training.hidden_width=0 --set task.timeout_s=1.0)

# Policy file without its metadata (wall time, spec hash differ by design):
# the file is written with one-space indentation, metadata is one object.
weights() { awk '/^ "metadata": \{/ {skip = 1} !skip {print} skip && /^ \},?$/ {skip = 0}' "$1"; }

# Reference: one process.
"$TRACER" train "$SPEC" "${SETS[@]}" --set "training.output=\"$WORK/one.json\"" --checkpoints ck_one \
  --db one.sqlite -j 1 -q >one.log 2>&1 || { cat one.log; fail "tracer train failed"; }

# Slurm scripts: generation, and task mapping when run as task 1 of 3.
OUT=$WORK/slurm
"$TRACER" submit slurm "$SPEC" --tasks 3 "${SETS[@]}" --set "training.output=\"$WORK/slurm.json\"" \
  --out "$OUT" --time 00:10:00 >gen.log 2>&1 || { cat gen.log; fail "submit slurm (training) failed"; }
grep -q '^#SBATCH --array=0-2$' "$OUT/evaluate.sbatch" || fail "evaluate.sbatch: no --array=0-2"
grep -q '^#SBATCH --time=00:10:00$' "$OUT/train_driver.sbatch" || fail "driver: no --time"
grep -q 'sbatch --wait --parsable "$OUT/evaluate.sbatch"' "$OUT/train_driver.sbatch" || fail "driver: no sbatch --wait"
SLURM_ARRAY_TASK_ID=1 bash "$OUT/evaluate.sbatch" >task1.log 2>&1 || { cat task1.log; fail "task 1 failed"; }
[ -f "$OUT/checkpoints/shards/iteration_0.task_1_of_3.json" ] || fail "task 1 wrote no iteration_0.task_1_of_3.json"
[ ! -e "$OUT/checkpoints/shards/iteration_0.task_0_of_3.json" ] || fail "task 1 wrote task 0's file"

# --local --now: every iteration as 3 tasks, gathered; same policy as one process.
LOCAL=$WORK/local
"$TRACER" submit slurm "$SPEC" --tasks 3 --local --parallel 2 "${SETS[@]}" \
  --set "training.output=\"$WORK/local.json\"" --out "$LOCAL" --now >local.log 2>&1 ||
  { cat local.log; fail "local training failed"; }
grep -q "training done: 2 iterations" local.log || { cat local.log; fail "local training did not report 2 iterations"; }
[ -s "$WORK/local.json" ] || fail "no policy written"
diff <(weights "$WORK/one.json") <(weights "$WORK/local.json") >/dev/null ||
  { diff <(weights "$WORK/one.json") <(weights "$WORK/local.json") | head; fail "sharded policy differs from one process"; }
[ "$(weights "$WORK/one.json" | grep -c .)" -gt 20 ] || fail "policy file too short: the comparison would be vacuous"
[ "$(sqlite3 "$LOCAL/curve.sqlite" "SELECT count(*) FROM training_iteration WHERE step_norm > 0")" = 2 ] ||
  fail "expected 2 curve rows with a non-zero step"
"$LOCAL/run_local.sh" >rerun.log 2>&1 || { cat rerun.log; fail "rerun failed"; }
[ "$(sqlite3 "$LOCAL/curve.sqlite" "SELECT count(*) FROM training_iteration")" = 2 ] || fail "rerun added iterations"

# A training population has 2 × directions × episodes rollouts: 4 here.
if "$TRACER" submit slurm "$SPEC" --tasks 5 "${SETS[@]}" --out "$WORK/too_many" >many.log 2>&1; then
  fail "--tasks 5 accepted for 4 rollouts"
fi
grep -q "only 4 rollouts per iteration" many.log || { cat many.log; fail "no clear message for too many tasks"; }
echo "submit slurm (training): scripts map tasks; --local with 3 tasks per iteration trains the one-process policy"
