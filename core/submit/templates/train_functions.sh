ITERATIONS={{ITERATIONS}}   # training.iterations at generation
CK="$OUT/checkpoints"
DB="$OUT/curve.sqlite"
# Iterations in the checkpoint (0 before the first gather).
iterations_done() {
  local n
  n=$(grep -o '"iterations_done":[0-9]*' "$CK/checkpoint.json" 2>/dev/null | head -n 1 | grep -o '[0-9]*$') || true
  echo "${n:-0}"
}
gather() {
  "$TRACER" train "$SPEC" --gather --task-count "$TASK_COUNT" --checkpoints "$CK" --db "$DB" "${SETS[@]}"
}
