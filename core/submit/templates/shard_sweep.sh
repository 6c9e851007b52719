# shard_run I JOBS: shard I of TASK_COUNT into shard_I.sqlite, resuming what it holds.
shard_run() {
  "$TRACER" run "$SPEC" --task-index "$1" --task-count "$TASK_COUNT" \
    --db "$OUT/shard_$1.sqlite" --resume -j "$2" "${SETS[@]}"
}
