# shard_run I JOBS: shard I of TASK_COUNT of the counterfactual episodes into
# shard_I.sqlite, resuming what it holds; a shard attributes nothing.
shard_run() {
  "$TRACER" diagnose --db "$STUDY_DB" "${DIAGNOSE_ARGS[@]}" --task-index "$1" --task-count "$TASK_COUNT" \
    --counterfactual-db "$OUT/shard_$1.sqlite" -j "$2"
}
# After the merge: every case attributed over the merged database, which
# holds every counterfactual episode (none runs again), as Markdown and JSON.
diagnose_merged() {
  local format
  for format in md json; do
    "$TRACER" diagnose --db "$STUDY_DB" "${DIAGNOSE_ARGS[@]}" --counterfactual-db "$OUT/merged.sqlite" -j 1 \
      --format "$format" --out "$OUT/report"
  done
  echo "diagnosis: $OUT/report/diagnose_interventional.md and .json"
}
