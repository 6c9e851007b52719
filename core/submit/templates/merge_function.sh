merge_shards() {
  local shards=() i
  for ((i = 0; i < TASK_COUNT; ++i)); do
    if [ ! -f "$OUT/shard_$i.sqlite" ]; then
      echo "merge: $OUT/shard_$i.sqlite is missing: run shard $i first" >&2
      return 1
    fi
    shards+=("$OUT/shard_$i.sqlite")
  done
  rm -f "$OUT/merged.sqlite.partial" "$OUT/merged.sqlite.partial-wal" "$OUT/merged.sqlite.partial-shm"
  "$TRACER" merge {{MERGE_FLAGS}}"$OUT/merged.sqlite.partial" "${shards[@]}"
  rm -f "$OUT/merged.sqlite-wal" "$OUT/merged.sqlite-shm"
  mv -f "$OUT/merged.sqlite.partial" "$OUT/merged.sqlite"
  echo "merged database: $OUT/merged.sqlite"
{{AFTER_MERGE}}}
