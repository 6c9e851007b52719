#!/usr/bin/env bash
# `tracer submit slurm --diagnose DB --local --now` (no Slurm): the
# counterfactual episodes of the interventional diagnosis of a small fault
# study run as three shards (xargs -P) and merged equal the single-process
# diagnosis's database row for row, and the merge job's attribution equals
# the single-process one entry for entry; a rerun resumes every shard with
# nothing run. A database the diagnosis refuses never produces a script.
#   usage: submit_diagnose_test.sh TRACER [SOURCE_DIR]
set -euo pipefail
TRACER=$(readlink -f "$1")
SRC=$(readlink -f "${2:-$(dirname "$0")/../..}")
. "$SRC/tests/scaling/lib.sh"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
STUDY=$WORK/study.sqlite
"$TRACER" run "$SRC/tests/fixtures/specs/diagnose_faults.json" --db "$STUDY" -j 2 -q >/dev/null

# Refused before anything is written.
if "$TRACER" submit slurm --diagnose "$WORK/absent.sqlite" --tasks 2 --local --out bad >bad.log 2>&1; then
  fail "a missing database was accepted"
fi
grep -q "no such database" bad.log || fail "unclear message: $(cat bad.log)"
if "$TRACER" submit slurm --diagnose "$STUDY" --condition nowhere --tasks 2 --local --out bad >bad.log 2>&1; then
  fail "an unknown condition was accepted"
fi
grep -q "has no condition 'nowhere'" bad.log || fail "unclear message: $(cat bad.log)"
rc=0; "$TRACER" submit slurm "$SRC/tests/fixtures/specs/valid_minimal.json" --diagnose "$STUDY" --tasks 2 --local \
  >bad.log 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "SPEC with --diagnose: expected exit 2, got $rc"
PLANNED=$("$TRACER" diagnose --db "$STUDY" --dry-run --format json | sed -n 's/^ *"episodes_planned": \([0-9]*\).*/\1/p')
[ -n "$PLANNED" ] && [ "$PLANNED" -gt 3 ] || fail "dry run planned '$PLANNED' episodes"
if "$TRACER" submit slurm --diagnose "$STUDY" --tasks $((PLANNED + 1)) --local --out bad >bad.log 2>&1; then
  fail "--tasks above the planned episodes was accepted"
fi
grep -q "only $PLANNED counterfactual episodes" bad.log || fail "unclear --tasks message: $(cat bad.log)"
[ ! -e bad ] || fail "a refused submission produced files"

# The reference: one process.
"$TRACER" diagnose --db "$STUDY" --counterfactual-db "$WORK/single.sqlite" -j 2 --format json >single.json

OUT=$WORK/sharded
"$TRACER" submit slurm --diagnose "$STUDY" --tasks 3 --local --parallel 2 --out "$OUT" --now >run.log 2>&1 ||
  { cat run.log; fail "local run failed"; }
for i in 0 1 2; do
  grep -q "shard $i of 3 done" run.log || { cat run.log; fail "shard $i not reported done"; }
done
grep -q "Shard 0 of 3: [1-9][0-9]* of the $PLANNED counterfactual episodes run now" "$OUT/logs/shard_0.out" ||
  { cat "$OUT/logs/shard_0.out"; fail "shard 0 did not run its part"; }
same_rows "$OUT/merged.sqlite" "$WORK/single.sqlite"
# The attribution after the merge runs nothing and equals the single run's
# (the counterfactual database's path aside).
strip() { grep -v '"counterfactual_db"' "$1"; }
diff <(strip single.json) <(strip "$OUT/report/diagnose_interventional.json") ||
  fail "the merged diagnosis differs from the single-process one"
grep -q '"interface": "execution"' single.json || fail "the reference diagnosis attributed no execution fault"
grep -q "0 run now" "$OUT/report/diagnose_interventional.md" || fail "the merge job's diagnosis ran episodes"

# Rerun: every shard resumes with nothing to do.
"$OUT/run_local.sh" >rerun.log 2>&1 || { cat rerun.log; fail "rerun failed"; }
for i in 0 1 2; do
  grep -q ": 0 of the $PLANNED counterfactual episodes run now" "$OUT/logs/shard_$i.out" ||
    { cat "$OUT/logs/shard_$i.out"; fail "shard $i reran"; }
done
same_rows "$OUT/merged.sqlite" "$WORK/single.sqlite"
# A diagnosis shard holds several experiments: a sweep merge refuses it and says why.
if "$TRACER" merge "$WORK/wrong.sqlite" "$OUT/shard_0.sqlite" >bad.log 2>&1; then fail "sweep merge accepted"; fi
grep -q -- "--several-experiments" bad.log || fail "unclear merge message: $(cat bad.log)"
echo "submit slurm --diagnose --local: 3 shards merged equal a single diagnosis ($PLANNED episodes)"
