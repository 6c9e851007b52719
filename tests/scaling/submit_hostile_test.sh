#!/usr/bin/env bash
# Every user-derived string `tracer submit slurm` writes into a script is
# quoted: with a spec folder, an output folder and --set values that hold a
# quote, a newline and $(...) at every place they can appear, the generated
# scripts parse, the local script runs the sweep to its merged database, a
# Slurm array task runs its shard, and none of the embedded commands runs.
# An experiment name of that kind is refused (names are letters, digits,
# _ - .).
#   usage: submit_hostile_test.sh TRACER [SOURCE_DIR]
set -euo pipefail
TRACER=$(readlink -f "$1")
SRC=$(readlink -f "${2:-$(dirname "$0")/../..}")
. "$SRC/tests/scaling/lib.sh"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
PWNED="$WORK/PWNED"
# The hostile fragment: a quote, a newline, a command substitution and a
# backtick, each of which would create $PWNED if a shell ever evaluated it.
EVIL="it's
\$(touch $PWNED)\`touch $PWNED\`"

# A spec folder whose name holds the fragment, with a copy of valid_minimal.
SPEC_DIR="$WORK/specs $EVIL"
mkdir -p "$SPEC_DIR"
cp "$SRC/tests/fixtures/specs/valid_minimal.json" "$SPEC_DIR/spec.json"
ROBOT="$SRC/experiments/robots/go2.urdf"
SETS=(--set "robot=\"$ROBOT\"" --set "description=$EVIL" --set repeats=1)

# 1. A hostile experiment name is refused before any script is written.
"$TRACER" submit slurm "$SPEC_DIR/spec.json" --tasks 2 --local --out "$WORK/refused" "${SETS[@]}" \
  --set "name=$EVIL" >refused.log 2>&1 && fail "a hostile name was accepted"
grep -q "/name: expected a name of letters, digits" refused.log || { cat refused.log; fail "no /name error"; }
[ ! -e "$WORK/refused/run_local.sh" ] || fail "a script was written for a refused spec"

# 2. --local: hostile spec path, output folder and --set value; the script runs.
OUT="$WORK/out $EVIL"
"$TRACER" submit slurm "$SPEC_DIR/spec.json" --tasks 2 --local --parallel 2 --out "$OUT" "${SETS[@]}" >local.log 2>&1 ||
  { cat local.log; fail "submit --local failed"; }
bash -n "$OUT/run_local.sh" || fail "run_local.sh does not parse"
"$OUT/run_local.sh" >run.log 2>&1 || { cat run.log; fail "run_local.sh failed"; }
[ -f "$OUT/merged.sqlite" ] || fail "no merged database"
[ "$(sqlite3 "$OUT/merged.sqlite" "SELECT count(*) FROM episode")" = 4 ] || fail "expected 4 episodes"
stored=$(sqlite3 "$OUT/merged.sqlite" "SELECT json_extract(spec_json, '\$.description') FROM experiment")
[ "$stored" = "$EVIL" ] || fail "the --set value reached the run altered: '$stored'"

# 3. Slurm scripts (their output folder cannot hold spaces, % or control
# characters: #SBATCH lines are not shell-parsed, so such folders are refused).
"$TRACER" submit slurm "$SPEC_DIR/spec.json" --tasks 2 --out "$WORK/slurm $EVIL" "${SETS[@]}" >bad_out.log 2>&1 &&
  fail "a Slurm folder with a newline was accepted"
grep -q "must not contain spaces" bad_out.log || { cat bad_out.log; fail "unclear --out message"; }
SLURM="$WORK/slurm"
"$TRACER" submit slurm "$SPEC_DIR/spec.json" --tasks 2 --out "$SLURM" "${SETS[@]}" >slurm.log 2>&1 ||
  { cat slurm.log; fail "submit slurm failed"; }
for s in array.sbatch merge.sbatch submit.sh; do bash -n "$SLURM/$s" || fail "$s does not parse"; done
# Run shard 1 as the array task it would be, then the merge job, by hand.
(cd "$SLURM" && SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 bash array.sbatch) >task.log 2>&1 ||
  { cat task.log; fail "array task failed"; }
(cd "$SLURM" && SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_COUNT=2 bash array.sbatch) >>task.log 2>&1 ||
  { cat task.log; fail "array task failed"; }
(cd "$SLURM" && bash merge.sbatch) >merge.log 2>&1 || { cat merge.log; fail "merge job failed"; }
same_rows "$SLURM/merged.sqlite" "$OUT/merged.sqlite"

[ ! -e "$PWNED" ] || fail "an embedded command ran"
echo "hostile strings: scripts parse and run; nothing embedded executed"
