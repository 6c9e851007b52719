# Shared by the tests/scaling scripts (sourced, not run).

# same_rows A.sqlite B.sqlite: the two databases hold the same episodes and
# decisions row for row (v_episode without the wall time, v_decision whole),
# via the sqlite3 shell. Prints what differs and returns 1 otherwise.
same_rows() {
  local a=$1 b=$2 cols q n
  cols=$(sqlite3 "$a" "SELECT group_concat(name, ', ') FROM pragma_table_info('v_episode') WHERE name <> 'wall_time_s'")
  for q in "SELECT $cols FROM v_episode ORDER BY episode_id" "SELECT * FROM v_decision ORDER BY episode_id, step"; do
    if ! diff <(sqlite3 "$a" "$q") <(sqlite3 "$b" "$q") >/dev/null; then
      echo "FAIL: $a and $b differ in: $q" >&2
      diff <(sqlite3 "$a" "$q") <(sqlite3 "$b" "$q") | head -20 >&2
      return 1
    fi
  done
  n=$(sqlite3 "$a" "SELECT count(*) FROM episode")
  [ "$n" -gt 0 ] || { echo "FAIL: $a holds no episodes" >&2; return 1; }
  echo "$a equals $b row for row ($n episodes, $(sqlite3 "$a" "SELECT count(*) FROM decision") decisions)"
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
