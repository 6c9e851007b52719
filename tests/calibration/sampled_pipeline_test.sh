#!/bin/bash
# The sampled calibration end to end on CI-sized fixture sweeps
# (tests/fixtures/calibration): contexts drawn by context generators, the
# training sweep as local shards equal to one process, the (context, β)
# model chosen leave one context out over train + validation, and the report
# on a third sweep, its regret checked against SQL over the stored episodes;
# then the refusals. Usage: sampled_pipeline_test.sh TRACER SOURCE_DIR
set -euo pipefail
TRACER=$1
SRC=$2
source "$SRC/tests/scaling/lib.sh"
FIX=$SRC/tests/fixtures/calibration
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# 1. The generators expand into named contexts before anything runs.
"$TRACER" validate "$FIX/sweep_train.json" >"$T/validate.txt"
grep -q "slope_2" "$T/validate.txt" && grep -q "payload_2" "$T/validate.txt" || fail "validate lists no drawn contexts"

# 2. Training sweep as two local shards; the merge equals one process.
"$TRACER" submit slurm "$FIX/sweep_train.json" --tasks 2 --local --parallel 2 --out "$T/shards" --now >/dev/null
single_run "$TRACER" "$FIX/sweep_train.json" "$T/train_one.sqlite"
same_rows "$T/shards/merged.sqlite" "$T/train_one.sqlite" || fail "sharded sweep differs from one process"
cp "$T/shards/merged.sqlite" "$T/train.sqlite"
for s in validation test; do "$TRACER" run "$FIX/sweep_$s.json" --db "$T/$s.sqlite" -j 2 -q >/dev/null; done

# 3. The leave-one-context-out fit.
cp "$FIX/fit.json" "$T/fit.json"
"$TRACER" fit objective "$T/fit.json" >"$T/fit.txt"
grep -q "leave one context out over train + validation (4 + 2 contexts x 6 candidates" "$T/fit.txt" || fail "$(cat "$T/fit.txt")"
grep -q "winner's curse of the chosen model (18 out-of-sample picks)" "$T/fit.txt" || fail "no winner's curse line"
q() { sqlite3 :memory: "$1"; }
[ "$(q "SELECT json_extract(readfile('$T/model.json'), '\$.provenance.selection')")" = leave_one_context_out ] ||
  fail "model provenance lacks the selection"

# 4. The report on the third sweep; the Table I anchor's regret for
# η = (1, 0, 0) recomputed here from the episodes: per context, the
# normalised completion time (failed repeat 3, capped at 3) averaged over
# the repeats, each candidate's minus the best's; the reference is
# Balanced's mean over its goal-reaching repeats.
"$TRACER" report calibration-sweep --db "$T/test.sqlite" --fit-spec "$T/fit.json" --format json >"$T/report.json"
"$TRACER" report calibration-sweep --db "$T/test.sqlite" --fit-spec "$T/fit.json" >"$T/report.md"
grep -q "| table1_anchor |" "$T/report.md" || fail "markdown report lacks the anchor row"
SQL_REGRET=$(sqlite3 "$T/test.sqlite" "
  WITH e AS (SELECT context, condition, repeat_index,
                    CASE WHEN status = 'done' AND outcome = 'goal' THEN completion_time_s END AS t
             FROM v_episode),
  ref AS (SELECT context, avg(t) AS t_ref FROM e WHERE condition = 'balanced' AND t IS NOT NULL GROUP BY context),
  cell AS (SELECT e.context, e.condition, avg(CASE WHEN t IS NULL THEN 3.0 ELSE min(t / t_ref, 3.0) END) AS omega
           FROM e JOIN ref USING (context) GROUP BY e.context, e.condition),
  best AS (SELECT context, min(omega) AS m FROM cell GROUP BY context)
  SELECT group_concat(printf('%s=%.9f', context, omega - m), ' ') FROM
    (SELECT * FROM cell JOIN best USING (context) WHERE condition = 'motion' ORDER BY context)")
REPORT_REGRET=$(q "SELECT group_concat(printf('%s=%.9f', key, value), ' ') FROM
  (SELECT key, value FROM json_each(json_extract(readfile('$T/report.json'),
     '\$.methods[4].per_preference[0].regret_by_context')) ORDER BY key)")
[ "$(q "SELECT json_extract(readfile('$T/report.json'), '\$.methods[4].method')")" = table1_anchor ] ||
  fail "methods[4] is not the Table I anchor"
[ -n "$SQL_REGRET" ] && [ "$SQL_REGRET" = "$REPORT_REGRET" ] || fail "anchor regret: SQL '$SQL_REGRET', report '$REPORT_REGRET'"
echo "anchor regret per context equals SQL: $SQL_REGRET"

# 5. Refusals, each naming the file and what differs.
expect_refused() {  # MESSAGE COMMAND...
  local msg=$1 out
  shift
  if out=$("$@" 2>&1); then fail "accepted: $*"; fi
  echo "$out" | grep -qF "$msg" || fail "expected '$msg', got: $out"
}
expect_refused "expected a sweep the model was not fitted or chosen on" \
  "$TRACER" report calibration-sweep --db "$T/train.sqlite" --fit-spec "$T/fit.json"
sed 's/"leave_one_context_out"/"validation"/' "$T/fit.json" >"$T/fit_validation.json"
expect_refused "/selection: expected \"leave_one_context_out\"" \
  "$TRACER" report calibration-sweep --db "$T/test.sqlite" --fit-spec "$T/fit_validation.json"
sed 's/"leave_one_context_out"/"loco"/' "$T/fit.json" >"$T/fit_bad.json"
expect_refused "fit_bad.json: /selection: expected \"validation\" or \"leave_one_context_out\"" \
  "$TRACER" fit objective "$T/fit_bad.json"
cp "$T/model.json" "$T/model.keep"
q "SELECT writefile('$T/model.json', json_set(readfile('$T/model.keep'), '\$.candidates[5].beta', json('[0.2, 0.3, 0.5]')))" >/dev/null
expect_refused "model.json: /candidates/5: the model's β (0.20, 0.30, 0.50) differs from the sweep" \
  "$TRACER" report calibration-sweep --db "$T/test.sqlite" --fit-spec "$T/fit.json"
echo "sampled calibration pipeline: shards equal one process, LOCO fit, report equals SQL, refusals named"
