# Shared by the tests/scaling scripts (sourced, not run).

# same_rows A.sqlite B.sqlite: the two databases hold the same results: every
# row of episode, decision, decision_response, solver_stat and metric, every column but the
# wall-clock ones, compared exactly (EXCEPT in both directions over an
# ATTACH; a printed REAL would round). Prints what differs and returns 1.
same_rows() {
  local a=$1 b=$2 t cols only n na nb
  local b_sql=${b//\'/\'\'}  # the path as an SQL string literal
  for t in episode decision decision_response solver_stat metric; do
    cols=$(sqlite3 "$a" "SELECT group_concat(name, ', ') FROM pragma_table_info('$t') WHERE name NOT IN \
      ('wall_time_s', 'finished_utc', 'created_utc', 'solve_time_ms', 'solve_time_median_ms')")
    only=$(sqlite3 "$a" "ATTACH '$b_sql' AS b; SELECT (SELECT count(*) FROM (SELECT $cols FROM main.$t EXCEPT \
      SELECT $cols FROM b.$t)) + (SELECT count(*) FROM (SELECT $cols FROM b.$t EXCEPT SELECT $cols FROM main.$t))")
    if [ "$only" != 0 ]; then
      echo "FAIL: $a and $b differ in table $t ($only rows in one only)" >&2
      return 1
    fi
    # EXCEPT compares sets; the counts catch a row stored twice.
    na=$(sqlite3 "$a" "SELECT count(*) FROM $t")
    nb=$(sqlite3 "$b" "SELECT count(*) FROM $t")
    [ "$na" = "$nb" ] || { echo "FAIL: table $t holds $na rows in $a, $nb in $b" >&2; return 1; }
  done
  n=$(sqlite3 "$a" "SELECT count(*) FROM episode")
  [ "$n" -gt 0 ] || { echo "FAIL: $a holds no episodes" >&2; return 1; }
  echo "$a equals $b row for row ($n episodes, $(sqlite3 "$a" "SELECT count(*) FROM decision") decisions," \
    "$(sqlite3 "$a" "SELECT count(*) FROM solver_stat") solves)"
}

# single_run TRACER SPEC DB [--set ...]: the reference, one process.
single_run() {
  local tracer=$1 spec=$2 db=$3
  shift 3
  "$tracer" run "$spec" --db "$db" -j 1 -q "$@" >/dev/null
}

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
