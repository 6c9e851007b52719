#!/usr/bin/env bash
# One entry point that does all set-up on a fresh Debian 12 machine.
#   ./run.sh main   install deps, build, run the main job (see README)
#   ./run.sh test   install deps, build, run the test suite
#   ./run.sh build  install deps and build only
#   ./run.sh hetero the heterogeneous benchmark (docs/heterogeneous.md)
#   ./run.sh interaction  data, fit and held-out evaluation of the Interaction layer
#   ./run.sh calibration  sweeps, regret model and held-out study of the calibrated Objective
#   ./run.sh calibration-sampled  sampled sweeps (local shards), the (context, β) model, test against baselines
#   ./run.sh strategy     train the heterogeneous policy's candidates and its
#                         ablations from scratch, evaluate every stage on
#                         validation (≈ 1.5 h on two cores)
#   ./run.sh seeds        several training seeds of the chosen candidate,
#                         each evaluated on validation and test
#   ./run.sh wide         the widened benchmark: the steered grid and its best
#                         command, the residual Strategy's seeds and stages on
#                         validation (≈ 1 h on two cores)
#   ./run.sh wide-test    the chosen residual policy on the widened test split
#   ./run.sh table1-choice  the Table I baselines' steered grid and the policy's
#                         candidates (training objective × iterations) trained
#                         and run on the Perlin validation split (≈ 1 h on two cores)
#   ./run.sh table1-retrain the shipped Table I policy and its Fixed command
#                         retrained from experiments/train_hl.json as committed
#   ./run.sh diagnose     the interventional diagnosis: injected-fault studies on
#                         validation and test, the rule list's thresholds, and
#                         the shipped heterogeneous and calibration studies
#                         diagnosed (≈ 50 min on two cores)
set -euo pipefail
cd "$(dirname "$0")"

BUILD_DIR=${TRACER_BUILD_DIR:-build}
JOBS=${TRACER_JOBS:-$(nproc)}

# TRACER_NO_BUILD=1: use the build (or TRACER_STUDY_BIN) as it is, e.g. for a
# long study that must not pick up code being changed meanwhile.
# The main job and the studies need the command and the plugins only
# (target tracer_main); the tests are built by `./run.sh test` (and build).
if [ "${TRACER_NO_BUILD:-0}" != 1 ]; then
  ./install_deps.sh
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
  case "${1:-main}" in
    test|build) cmake --build "$BUILD_DIR" -j "$JOBS" ;;
    *) cmake --build "$BUILD_DIR" -j "$JOBS" --target tracer_main ;;
  esac
fi

# The --set overrides that run a sweep of the five Table I conditions with
# another policy: condition 0 (fixed) takes the Fixed command $2, conditions
# 1-4 (the anchors) the policy $1. Sets the array SET_FILES.
policy_overrides() {
  SET_FILES=(--set "conditions.0.strategy.params.file=$2")
  for I in 1 2 3 4; do SET_FILES+=(--set "conditions.$I.strategy.params.file=$1"); done
}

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
    # experiments/table1.json (nine held-out rough contexts, the five
    # conditions and two steered baselines, the nmpc Execution) with the
    # shipped policy, Fixed and steered commands in experiments/policies/.
    # TRACER_MAIN_SPEC picks another spec.
    SPEC=${TRACER_MAIN_SPEC:-experiments/table1.json}
    DB=results/$(basename "$SPEC" .json).sqlite
    rm -f "$DB" "$DB-wal" "$DB-shm"
    "$BUILD_DIR/bin/tracer" validate "$SPEC"
    # Exit 1 = some episode is stored failed with its reason (the paper's
    # Fixed command walks off the terrain grid): a result the report shows,
    # not an error of the run.
    rc=0
    "$BUILD_DIR/bin/tracer" run "$SPEC" --db "$DB" || rc=$?
    [ "$rc" -le 1 ] || exit "$rc"
    "$BUILD_DIR/bin/tracer" db info "$DB"
    "$BUILD_DIR/bin/tracer" report table1 --db "$DB"
    "$BUILD_DIR/bin/tracer" report pca --db "$DB"
    # Everything in one offline page (SVG figures inline) plus md/csv/json/svg.
    REPORT=results/report_$(basename "$SPEC" .json)
    "$BUILD_DIR/bin/tracer" report all --db "$DB" --out "$REPORT"
    echo "Open the report: file://$(pwd)/$REPORT/report.html" ;;
  hetero)
    # The heterogeneous benchmark (docs/heterogeneous.md): the Execution's
    # envelope, then the heterogeneous policy (6-D Θ + z, docs/training.md)
    # on the validation and test splits: the second main result.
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
    "$BUILD_DIR/bin/tracer" report table1 --db results/hetero_test.sqlite
    "$BUILD_DIR/bin/tracer" report strategy --db results/hetero_test.sqlite
    # The ablations of the Strategy study on the same test contexts: the
    # shipped 6-D policy without z and the 3-D policy with z, each with its
    # Fixed command (docs/training.md, "Ablations").
    for NAME in no_z 3d_z; do
      POLICY=$(pwd)/experiments/policies/ablations/go2_hetero_$NAME
      DB=results/hetero_test_$NAME.sqlite
      rm -f "$DB" "$DB-wal" "$DB-shm"
      policy_overrides "$POLICY.json" "${POLICY}_fixed.json"
      rc=0
      "$BUILD_DIR/bin/tracer" run experiments/hetero/test.json "${SET_FILES[@]}" --db "$DB" -q || rc=$?
      [ "$rc" -le 1 ] || exit "$rc"
      echo "== ablation $NAME on the test split"
      "$BUILD_DIR/bin/tracer" report table1 --db "$DB"
      "$BUILD_DIR/bin/tracer" report strategy --db "$DB"
    done ;;
  calibration)
    # The Objective calibration (docs/calibration.md): the calibration
    # sweeps of the training, validation and test splits (25 candidate β
    # each), the regret model fitted on training and chosen on validation
    # (rewrites experiments/calibration/models/go2_regret.json with the same
    # numbers; only provenance hashes change), then the study on validation
    # and once on test, each reported against its split's oracle, with the
    # diagnosis of every lost preference. ≈ 13 min on two cores.
    for NAME in train validation test; do
      DB=results/calibration/sweep_$NAME.sqlite
      mkdir -p results/calibration
      rm -f "$DB" "$DB-wal" "$DB-shm"
      "$BUILD_DIR/bin/tracer" run "experiments/calibration/sweep_$NAME.json" --db "$DB" -q
    done
    "$BUILD_DIR/bin/tracer" fit objective experiments/calibration/fit.json
    for NAME in validation test; do
      SPEC=experiments/calibration.json
      [ "$NAME" = validation ] && SPEC=experiments/calibration/validation.json
      DB=results/calibration_$NAME.sqlite
      rm -f "$DB" "$DB-wal" "$DB-shm"
      "$BUILD_DIR/bin/tracer" run "$SPEC" --db "$DB" -q
      echo "== calibration study on the $NAME split"
      "$BUILD_DIR/bin/tracer" report calibration --db "$DB" --oracle "results/calibration/sweep_$NAME.sqlite"
      "$BUILD_DIR/bin/tracer" report diagnose --db "$DB"
      "$BUILD_DIR/bin/tracer" report all --db "$DB" --out "results/report_calibration_$NAME"
    done ;;
  calibration-sampled)
    # The sampled calibration (docs/calibration.md, "Sampled contexts"):
    # the training (96 contexts), validation (32) and test (32) sweeps drawn
    # by context generators, 26 candidate β × 3 repeats, each as local
    # shards (docs/scaling.md); the (context, β) model chosen leave one
    # context out over training + validation (rewrites
    # experiments/calibration/models/go2_wide_regret.json), then both test
    # sets (the sampled one and the heterogeneous split's written contexts)
    # scored once against every baseline. ≈ 65 min on two cores.
    for NAME in train validation test; do
      TASKS=4
      [ "$NAME" = train ] && TASKS=8
      rm -rf "results/calibration/sampled/$NAME"
      # A shard whose episodes stop at a simulator bound (stored as failed:
      # they count as not reaching the goal) exits non-zero; merge anyway.
      "$BUILD_DIR/bin/tracer" submit slurm "experiments/calibration/sampled/sweep_$NAME.json" --tasks "$TASKS" \
        --local --parallel "$JOBS" --out "results/calibration/sampled/$NAME" --now ||
        echo "some $NAME episodes failed (stored as failed); merging what is stored"
      "results/calibration/sampled/$NAME/run_local.sh" merge
    done
    "$BUILD_DIR/bin/tracer" fit objective experiments/calibration/sampled/fit.json
    "$BUILD_DIR/bin/tracer" report calibration-sweep --db results/calibration/sampled/test/merged.sqlite \
      --fit-spec experiments/calibration/sampled/fit.json
    # The second test set: the heterogeneous split's written contexts.
    DB=results/calibration/sampled/hetero_test.sqlite
    rm -f "$DB" "$DB-wal" "$DB-shm"
    "$BUILD_DIR/bin/tracer" run experiments/calibration/sampled/sweep_hetero_test.json --db "$DB" -q ||
      echo "some episodes failed (stored as failed)"
    "$BUILD_DIR/bin/tracer" report calibration-sweep --db "$DB" --fit-spec experiments/calibration/sampled/fit.json ;;
  interaction)
    # The Interaction layer (docs/interaction.md): collect the training and
    # validation data on the current Execution, fit the privileged baseline
    # and the history model refitted on these data (both on the shipped
    # model's σ), evaluate every condition on the test split's contexts.
    # The shipped experiments/interaction/models/go2_interaction.json was
    # fitted on collections under the Execution before the terrain-aware one
    # and the shipped policies check its hash; it is refitted only with
    # TRACER_REFIT_SHIPPED_INTERACTION=1 (which changes it, and makes those
    # policies refuse it until they are retrained).
    for NAME in collect_train collect_validation; do
      DB=results/interaction_$NAME.sqlite
      rm -f "$DB" "$DB-wal" "$DB-shm"
      "$BUILD_DIR/bin/tracer" run "experiments/interaction/$NAME.json" --db "$DB" -q
    done
    "$BUILD_DIR/bin/tracer" fit interaction experiments/interaction/fit_privileged.json
    "$BUILD_DIR/bin/tracer" fit interaction experiments/interaction/fit_current.json
    if [ "${TRACER_REFIT_SHIPPED_INTERACTION:-0}" = 1 ]; then
      "$BUILD_DIR/bin/tracer" fit interaction experiments/interaction/fit.json
    fi
    DB=results/interaction_eval.sqlite
    rm -f "$DB" "$DB-wal" "$DB-shm"
    "$BUILD_DIR/bin/tracer" run experiments/interaction_eval.json --db "$DB" -q
    "$BUILD_DIR/bin/tracer" report interaction --db "$DB"
    "$BUILD_DIR/bin/tracer" report all --db "$DB" --out results/report_interaction_eval ;;
  strategy)
    # The Strategy study (docs/training.md, "The heterogeneous policy"), all
    # on experiments/hetero/train.json with the same budget, in stages of
    # TRACER_STRATEGY_STAGES iterations. Variants:
    #   gait_z, gait_z_timeout10  6-D Θ + z with the timeout penalty of the
    #                             training reward at 2 (default) and 10: the
    #                             candidates of the shipped go2_hetero.json
    #   gait_no_z, paper_z        the ablations, with train.json's reward:
    #                             6-D without z, 3-D Θ + z
    # After each stage the policy and its Fixed command are copied to
    # results/strategy/candidates/ and run on experiments/hetero/validation.json
    # (docs/study_protocol.md says which figure chooses); the ablations get
    # the stages up to the chosen main's 60 iterations. Training is
    # deterministic: a stage's policy equals `tracer train` of the same spec
    # and overrides with training.iterations=N run from scratch.
    # TRACER_STUDY_BIN: a frozen install (cmake --install build --prefix DIR)
    # so that rebuilding the build folder during the hours this takes cannot
    # change the study midway.
    TRACER=${TRACER_STUDY_BIN:-$BUILD_DIR/bin/tracer}
    mkdir -p results/strategy/candidates
    for VARIANT in ${TRACER_STRATEGY_VARIANTS:-gait_z gait_z_timeout10 gait_no_z paper_z}; do
      case $VARIANT in
        gait_z) SETS=(); POLICY=experiments/policies/go2_hetero.json; STAGES="30 60 90" ;;
        gait_z_timeout10) SETS=(--set metrics.timeout_penalty=10); POLICY=experiments/policies/go2_hetero.json
                          STAGES="30 60 90" ;;
        gait_no_z) SETS=(--set 'interaction={"plugin":"none"}'
                         --set training.output=../policies/ablations/go2_hetero_no_z.json)
                   POLICY=experiments/policies/ablations/go2_hetero_no_z.json; STAGES="30 60" ;;
        paper_z) SETS=(--set training.action=paper
                       --set training.output=../policies/ablations/go2_hetero_3d_z.json)
                 POLICY=experiments/policies/ablations/go2_hetero_3d_z.json; STAGES="30 60" ;;
        *) echo "unknown variant $VARIANT" >&2; exit 2 ;;
      esac
      OUT=results/strategy/train_$VARIANT
      for N in ${TRACER_STRATEGY_STAGES:-$STAGES}; do
        "$TRACER" train experiments/hetero/train.json "${SETS[@]}" --set training.iterations="$N" \
          --db "$OUT.sqlite" --checkpoints "$OUT" --resume -j "$JOBS" -q
        CAND=results/strategy/candidates/${VARIANT}_it$N
        cp "$POLICY" "$CAND.json"
        "$TRACER" baseline fixed --spec experiments/hetero/train.json --policy "$CAND.json" --out "${CAND}_fixed.json" \
          --db "results/strategy/fixed_${VARIANT}_it$N.sqlite" -j "$JOBS"
        DB=results/strategy/validation_${VARIANT}_it$N.sqlite
        rm -f "$DB" "$DB-wal" "$DB-shm"
        policy_overrides "$(pwd)/$CAND.json" "$(pwd)/${CAND}_fixed.json"
        rc=0
        "$TRACER" run experiments/hetero/validation.json "${SET_FILES[@]}" --db "$DB" -q -j "$JOBS" || rc=$?
        [ "$rc" -le 1 ] || exit "$rc"
        echo "== validation: $VARIANT after $N iterations"
        "$TRACER" report table1 --db "$DB"
      done
    done ;;
  seeds)
    # Several training seeds of the chosen heterogeneous candidate (6-D Θ + z,
    # timeout penalty 2, 60 iterations; docs/training.md "Training seeds"):
    # each seed trained from scratch, given its Fixed command and evaluated on
    # the validation split (three perturbed repeats: where a seed would be
    # chosen) and the test split (three perturbed repeats: the spread that is
    # reported). Seed 7 is the shipped policy's. TRACER_SEEDS picks the seeds,
    # TRACER_STUDY_BIN a frozen install as for the strategy study.
    # ≈ 25 min per seed on two cores.
    TRACER=${TRACER_STUDY_BIN:-$BUILD_DIR/bin/tracer}
    OUT=results/strategy/seeds
    mkdir -p "$OUT"
    REPLICATED=(--set "context_defaults.perturbation=$(cat experiments/hetero/perturbation.json)")
    for SEED in ${TRACER_SEEDS:-7 8 9}; do
      POLICY=$(pwd)/$OUT/go2_hetero_seed$SEED.json
      "$TRACER" train experiments/hetero/train.json --seed "$SEED" --set training.iterations=60 \
        --set training.output="$POLICY" --db "$OUT/train_seed$SEED.sqlite" --checkpoints "$OUT/train_seed$SEED" \
        --resume -j "$JOBS" -q
      "$TRACER" baseline fixed --spec experiments/hetero/train.json --policy "$POLICY" \
        --out "$OUT/go2_hetero_seed${SEED}_fixed.json" --db "$OUT/fixed_seed$SEED.sqlite" -j "$JOBS"
      policy_overrides "$POLICY" "$(pwd)/$OUT/go2_hetero_seed${SEED}_fixed.json"
      for SPLIT in validation:3 test:3; do
        DB=$OUT/${SPLIT%:*}_seed$SEED.sqlite
        rm -f "$DB" "$DB-wal" "$DB-shm"
        rc=0
        "$TRACER" run "experiments/hetero/${SPLIT%:*}.json" "${SET_FILES[@]}" "${REPLICATED[@]}" \
          --set repeats="${SPLIT#*:}" --db "$DB" -q -j "$JOBS" || rc=$?
        [ "$rc" -le 1 ] || exit "$rc"
        echo "== seed $SEED on the ${SPLIT%:*} split"
        "$TRACER" report table1 --db "$DB"
      done
    done ;;
  wide)
    # The widened heterogeneous benchmark (experiments/hetero/wide,
    # docs/training.md "The residual Strategy"). 1. The steered constant
    # commands of a stated grid on the validation contexts, and the best of
    # them (most goals, then the lowest mean Balanced cost) written as the
    # residual Strategy's nominal. 2. The residual Strategy trained with each
    # seed of TRACER_SEEDS (default 7 8 9); after 30 and after 60 iterations
    # the policy and its Fixed command are copied to results/wide/candidates/
    # and run on the validation split with the baselines. TRACER_WIDE_VARIANT
    # picks the design: yaw0.15 (default: ω_z may move 0.15 rad/s beyond the
    # heading term) or yaw0 (ω_z is the heading term alone);
    # TRACER_WIDE_STAGES the stages (default 30 60). TRACER_STUDY_BIN: a
    # frozen install, as for the strategy study.
    TRACER=${TRACER_STUDY_BIN:-$BUILD_DIR/bin/tracer}
    OUT=results/wide
    case ${TRACER_WIDE_VARIANT:-yaw0.15} in
      yaw0.15) TRAIN_SETS=(); TAG= ;;
      yaw0) TRAIN_SETS=(--set training.residual_yaw_half_width_radps=0); TAG=_yaw0 ;;
      *) echo "unknown variant $TRACER_WIDE_VARIANT" >&2; exit 2 ;;
    esac
    mkdir -p "$OUT/candidates"
    if [ "${TRACER_WIDE_SKIP_GRID:-0}" != 1 ]; then
      rm -f "$OUT/steered_grid.sqlite"*
      "$TRACER" run experiments/hetero/wide/steered_grid.json --db "$OUT/steered_grid.sqlite" -q -j "$JOBS"
      "$TRACER" baseline steered --db "$OUT/steered_grid.sqlite" --out experiments/policies/go2_wide_steered.json
    fi
    for SEED in ${TRACER_SEEDS:-7 8 9}; do
      RUN=train${TAG}_seed$SEED
      POLICY=$OUT/$RUN.json
      # training.output is relative to the spec, so that the run's identity
      # (and the spec hash the policy records) does not depend on where the
      # checkout lives.
      for N in ${TRACER_WIDE_STAGES:-30 60}; do
        "$TRACER" train experiments/hetero/wide/train.json "${TRAIN_SETS[@]}" --seed "$SEED" \
          --set training.iterations="$N" --set training.output="../../../$POLICY" --db "$OUT/$RUN.sqlite" \
          --checkpoints "$OUT/$RUN" --resume -j "$JOBS" -q
        # Repository-relative, as the Fixed command's provenance records it.
        CAND=$OUT/candidates/seed$SEED${TAG}_it$N
        cp "$POLICY" "$CAND.json"
        "$TRACER" baseline fixed --spec experiments/hetero/wide/train.json --policy "$CAND.json" \
          --out "${CAND}_fixed.json" --db "$OUT/fixed_seed$SEED${TAG}_it$N.sqlite" -j "$JOBS"
        DB=$OUT/validation_seed$SEED${TAG}_it$N.sqlite
        rm -f "$DB" "$DB-wal" "$DB-shm"
        SETS=(--set "conditions.0.strategy.params.file=$(pwd)/${CAND}_fixed.json"
              --set "conditions.1.strategy.params.file=$(pwd)/${CAND}_fixed.json")
        for I in 3 4 5 6; do SETS+=(--set "conditions.$I.strategy.params.file=$(pwd)/$CAND.json"); done
        rc=0
        "$TRACER" run experiments/hetero/wide/validation.json "${SETS[@]}" --db "$DB" -q -j "$JOBS" || rc=$?
        [ "$rc" -le 1 ] || exit "$rc"
        echo "== validation: seed $SEED${TAG} after $N iterations"
        "$TRACER" report table1 --db "$DB"
      done
    done ;;
  wide-test)
    # The residual policy chosen on validation (TRACER_WIDE_CHOICE, e.g.
    # seed7_it60, from results/wide/candidates/) shipped as go2_wide.json
    # with its Fixed command, then the widened test split, run once per
    # choice (results/wide/test_<choice>.sqlite).
    TRACER=${TRACER_STUDY_BIN:-$BUILD_DIR/bin/tracer}
    CAND=results/wide/candidates/${TRACER_WIDE_CHOICE:?set TRACER_WIDE_CHOICE, e.g. seed7_it60}
    cp "$CAND.json" experiments/policies/go2_wide.json
    cp "${CAND}_fixed.json" experiments/policies/go2_wide_fixed.json
    DB=results/wide/test_$TRACER_WIDE_CHOICE.sqlite
    rm -f "$DB" "$DB-wal" "$DB-shm"
    rc=0
    "$TRACER" run experiments/hetero/wide/test.json --db "$DB" -q -j "$JOBS" || rc=$?
    [ "$rc" -le 1 ] || exit "$rc"
    "$TRACER" report table1 --db "$DB" ;;
  table1-choice)
    # The Table I policy's two training choices made on validation
    # (docs/study_protocol.md): each objective of TRACER_T1_OBJECTIVES
    # (default mean_cost sum) trained from experiments/train_hl.json in
    # stages of TRACER_T1_STAGES iterations (default 30 60 90); after each
    # stage the policy and its Fixed command are copied to
    # results/table1_choice/candidates/ and the five Table I conditions run
    # on experiments/table1_validation.json with them.
    TRACER=${TRACER_STUDY_BIN:-$BUILD_DIR/bin/tracer}
    OUT=results/table1_choice
    mkdir -p "$OUT/candidates"
    # The best steered constant command of a stated grid on the same
    # validation contexts: Table I's steered_best baseline.
    rm -f "$OUT/steered_grid.sqlite"*
    "$TRACER" run experiments/table1_steered_grid.json --db "$OUT/steered_grid.sqlite" -q -j "$JOBS"
    "$TRACER" baseline steered --db "$OUT/steered_grid.sqlite" --out experiments/policies/table1_steered.json
    for OBJ in ${TRACER_T1_OBJECTIVES:-mean_cost sum}; do
      RUN=train_$OBJ
      for N in ${TRACER_T1_STAGES:-30 60 90}; do
        "$TRACER" train experiments/train_hl.json --set training.objective="$OBJ" \
          --set training.iterations="$N" --set training.output="../$OUT/$RUN.json" --db "$OUT/$RUN.sqlite" \
          --checkpoints "$OUT/$RUN" --resume -j "$JOBS" -q
        CAND=$OUT/candidates/${OBJ}_it$N
        cp "$OUT/$RUN.json" "$CAND.json"
        "$TRACER" baseline fixed --spec experiments/train_hl.json --policy "$CAND.json" \
          --out "${CAND}_fixed.json" --db "$OUT/fixed_${OBJ}_it$N.sqlite" -j "$JOBS"
        DB=$OUT/validation_${OBJ}_it$N.sqlite
        rm -f "$DB" "$DB-wal" "$DB-shm"
        policy_overrides "$(pwd)/$CAND.json" "$(pwd)/${CAND}_fixed.json"
        SET_FILES+=(--set "conditions.5.strategy.params.file=$(pwd)/${CAND}_fixed.json")
        rc=0
        "$TRACER" run experiments/table1_validation.json "${SET_FILES[@]}" --db "$DB" -q -j "$JOBS" || rc=$?
        [ "$rc" -le 1 ] || exit "$rc"
        echo "== validation: objective $OBJ after $N iterations"
        "$TRACER" report table1 --db "$DB"
      done
    done ;;
  table1-retrain)
    # The shipped Table I policy and Fixed command, from the committed
    # training spec (whose objective and iterations are the validation
    # choice): what ShippedArtifactsTest checks the files against.
    TRACER=${TRACER_STUDY_BIN:-$BUILD_DIR/bin/tracer}
    "$TRACER" train experiments/train_hl.json -j "$JOBS" -q
    "$TRACER" baseline fixed --spec experiments/train_hl.json --policy experiments/policies/go2_hl.json \
      --out experiments/policies/fixed_command.json -j "$JOBS" ;;
  diagnose)
    # The interventional diagnosis (docs/analysis.md "Interventional
    # diagnosis"): the injected-fault studies on the widened validation and
    # test contexts and their diagnoses, the rule list's thresholds chosen
    # on validation and scored on test, then the diagnosis of the shipped
    # heterogeneous test and calibration studies (the latter as four local
    # shards). ≈ 50 min on two cores.
    TRACER=${TRACER_STUDY_BIN:-$BUILD_DIR/bin/tracer}
    mkdir -p results/diagnose
    for SPLIT in validation test; do
      DB=results/diagnose/faults_$SPLIT.sqlite
      rm -f "$DB"* "${DB%.sqlite}.diagnose.sqlite"*
      mkdir -p "results/diagnose/faults_$SPLIT"
      "$TRACER" run "experiments/diagnose/faults_$SPLIT.json" --db "$DB" -q -j "$JOBS" || [ $? -le 1 ]
      "$TRACER" diagnose --db "$DB" -j "$JOBS" --format json >"results/diagnose/faults_$SPLIT/diagnose.json"
      "$TRACER" diagnose --db "$DB" -j "$JOBS" | tee "results/diagnose/faults_$SPLIT/diagnose.md"
    done
    "$TRACER" report diagnose-thresholds --db results/diagnose/faults_validation.sqlite \
      --labels results/diagnose/faults_validation/diagnose.json --choose
    "$TRACER" report diagnose-thresholds --db results/diagnose/faults_test.sqlite \
      --labels results/diagnose/faults_test/diagnose.json
    for NAME in hetero_test calibration_test; do
      SPEC=experiments/hetero/test.json
      [ "$NAME" = calibration_test ] && SPEC=experiments/calibration.json
      DB=results/$NAME.sqlite
      rm -f "$DB"* "${DB%.sqlite}.diagnose.sqlite"*
      "$TRACER" run "$SPEC" --db "$DB" -q -j "$JOBS" || [ $? -le 1 ]
    done
    mkdir -p results/diagnose/hetero_test
    "$TRACER" diagnose --db results/hetero_test.sqlite -j "$JOBS" | tee results/diagnose/hetero_test/diagnose.md
    rm -rf results/diagnose/calibration_test/shards
    "$TRACER" submit slurm --diagnose results/calibration_test.sqlite --tasks 4 --local --parallel "$JOBS" \
      --out results/diagnose/calibration_test/shards --now
    cat results/diagnose/calibration_test/shards/report/diagnose_interventional.md ;;
  *)
    echo "usage: ./run.sh [main|test|build|hetero|interaction|calibration|calibration-sampled|strategy|seeds|wide|wide-test|table1-choice|table1-retrain|diagnose]" >&2; exit 2 ;;
esac
