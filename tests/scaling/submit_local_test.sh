#!/usr/bin/env bash
# `tracer submit slurm --local --now` (no Slurm): three shards run with
# xargs -P and merged equal a single-process run row for row; rerunning the
# script resumes every shard (nothing rerun) and rebuilds the same database.
#   usage: submit_local_test.sh TRACER [SOURCE_DIR]
set -euo pipefail
TRACER=$(readlink -f "$1")
SRC=$(readlink -f "${2:-$(dirname "$0")/../..}")
. "$SRC/tests/scaling/lib.sh"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
SPEC=$SRC/tests/fixtures/specs/valid_minimal.json
OUT=$WORK/local

"$TRACER" submit slurm "$SPEC" --tasks 3 --local --parallel 2 --set repeats=2 --out "$OUT" --now >run.log 2>&1 ||
  { cat run.log; fail "local run failed"; }
for i in 0 1 2; do
  grep -q "shard $i of 3 done" run.log || { cat run.log; fail "shard $i not reported done"; }
  [ -f "$OUT/shard_$i.sqlite" ] || fail "no shard_$i.sqlite"
done
single_run "$TRACER" "$SPEC" "$WORK/single.sqlite" --set repeats=2
same_rows "$OUT/merged.sqlite" "$WORK/single.sqlite"
[ "$(sqlite3 "$OUT/merged.sqlite" "SELECT count(*) FROM episode")" = 8 ] || fail "expected 8 episodes"
[ "$(sqlite3 "$OUT/merged.sqlite" "PRAGMA integrity_check")" = ok ] || fail "integrity"

# Rerun: every shard resumes with nothing to do; the merge is rebuilt equal.
"$OUT/run_local.sh" >rerun.log 2>&1 || { cat rerun.log; fail "rerun failed"; }
for i in 0 1 2; do
  grep -qE "already stored, 0 run" "$OUT/logs/shard_$i.out" || { cat "$OUT/logs/shard_$i.out"; fail "shard $i reran"; }
done
same_rows "$OUT/merged.sqlite" "$WORK/single.sqlite"
echo "submit slurm --local: 3 shards merged equal a single run"
