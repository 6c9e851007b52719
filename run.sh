#!/usr/bin/env bash
# One entry point that does all set-up on a fresh Debian 12 machine.
#   ./run.sh main   install deps, build, run the main job (see README)
#   ./run.sh test   install deps, build, run the test suite
#   ./run.sh build  install deps and build only
#   ./run.sh hetero the heterogeneous benchmark (docs/heterogeneous.md)
#   ./run.sh interaction  data, fit and held-out evaluation of the Interaction layer
set -euo pipefail
cd "$(dirname "$0")"

BUILD_DIR=${TRACER_BUILD_DIR:-build}
JOBS=${TRACER_JOBS:-$(nproc)}

./install_deps.sh
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"

case "${1:-main}" in
  build) ;;
  test)
    rc=0
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" || rc=$?
    # Tests that need what this machine may not give (capabilities, a Slurm
    # cluster) skip themselves; say loudly which, and why.
    awk '/^[0-9]+\/[0-9]+ Test: / { test = $3 }
         /: Skipped$/ { getline why; print "SKIPPED: " test ": " why }
         /^skipped: / { sub(/^skipped: /, ""); print "SKIPPED: " test ": " $0 }' \
      "$BUILD_DIR/Testing/Temporary/LastTest.log" | sort -u
    exit "$rc" ;;
  main)
    # The main job: the paper's Table I study on the shipped defaults —
    # experiments/table1.json (nine held-out rough contexts, five conditions,
    # the nmpc Execution) with the shipped policy and Fixed command in
    # experiments/policies/. TRACER_MAIN_SPEC picks another spec.
    SPEC=${TRACER_MAIN_SPEC:-experiments/table1.json}
    DB=results/$(basename "$SPEC" .json).sqlite
    rm -f "$DB" "$DB-wal" "$DB-shm"
    "$BUILD_DIR/bin/tracer" validate "$SPEC"
    "$BUILD_DIR/bin/tracer" run "$SPEC" --db "$DB"
    "$BUILD_DIR/bin/tracer" db info "$DB"
    "$BUILD_DIR/bin/tracer" report table1 --db "$DB"
    "$BUILD_DIR/bin/tracer" report pca --db "$DB"
    # Everything in one offline page (SVG figures inline) plus md/csv/json/svg.
    REPORT=results/report_$(basename "$SPEC" .json)
    "$BUILD_DIR/bin/tracer" report all --db "$DB" --out "$REPORT"
    echo "Open the report: file://$(pwd)/$REPORT/report.html" ;;
  hetero)
    # The heterogeneous benchmark (docs/heterogeneous.md): the Execution's
    # envelope, then the shipped policy on the validation and test splits.
    for NAME in capability validation test; do
      SPEC=experiments/hetero/$NAME.json
      DB=results/hetero_$NAME.sqlite
      rm -f "$DB" "$DB-wal" "$DB-shm"
      # Exit 1 = some episode is stored failed (a simulation fault, with its
      # reason): a result of the envelope sweep, not an error of the run.
      rc=0
      "$BUILD_DIR/bin/tracer" run "$SPEC" --db "$DB" -q || rc=$?
      [ "$rc" -le 1 ] || exit "$rc"
      "$BUILD_DIR/bin/tracer" report all --db "$DB" --out "results/report_hetero_$NAME"
    done
    "$BUILD_DIR/bin/tracer" report capability --db results/hetero_capability.sqlite
    "$BUILD_DIR/bin/tracer" report table1 --db results/hetero_test.sqlite ;;
  interaction)
    # The Interaction layer (docs/interaction.md): collect the training and
    # validation data, fit and choose the model, evaluate it on the test
    # split's contexts. Rewrites experiments/interaction/models/go2_interaction.json
    # with the same numbers (data and fit are deterministic); only the data
    # experiments' identity hashes in its provenance change, since they
    # include the plugins' build hashes.
    for NAME in collect_train collect_validation; do
      DB=results/interaction_$NAME.sqlite
      rm -f "$DB" "$DB-wal" "$DB-shm"
      "$BUILD_DIR/bin/tracer" run "experiments/interaction/$NAME.json" --db "$DB" -q
    done
    "$BUILD_DIR/bin/tracer" fit interaction experiments/interaction/fit.json
    DB=results/interaction_eval.sqlite
    rm -f "$DB" "$DB-wal" "$DB-shm"
    "$BUILD_DIR/bin/tracer" run experiments/interaction_eval.json --db "$DB" -q
    "$BUILD_DIR/bin/tracer" report interaction --db "$DB"
    "$BUILD_DIR/bin/tracer" report all --db "$DB" --out results/report_interaction_eval ;;
  *)
    echo "usage: ./run.sh [main|test|build|hetero|interaction]" >&2; exit 2 ;;
esac
