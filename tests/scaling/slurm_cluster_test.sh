#!/usr/bin/env bash
# A single-node Slurm cluster on localhost runs a small sweep as a 4-task job
# array through `tracer submit slurm --now`; the dependent merge job's
# database must equal a single-process run of the same spec row for row.
# Then `submit.sh --array=1` (resubmitting one task) must resume that shard
# and rebuild the same merged database, and a failing task must get the
# dependent merge cancelled rather than left pending. Then the training
# driver job, a diagnosis (`tracer submit slurm --diagnose`) whose merge
# job attributes as one process does, and a small sampled calibration sweep
# (contexts drawn by generators) as an array equal to one process.
#
# Installs slurm-wlm and munge (apt-get, idempotent), runs munged,
# slurmctld and slurmd as root with a generated slurm.conf and munge key in a
# temporary folder (non-default ports), and stops them by their pid files on
# exit, also on failure. It touches no system-wide Slurm or munge state.
#
#   usage: TRACER_RUN_SLURM_TEST=1 slurm_cluster_test.sh TRACER [SOURCE_DIR]
# Without TRACER_RUN_SLURM_TEST=1 it exits 77 (ctest: skipped), so CI skips it.
# TRACER_KEEP_SLURM_TEST=1 keeps the temporary folder (logs, databases).
set -euo pipefail
if [ "${TRACER_RUN_SLURM_TEST:-0}" != 1 ]; then
  echo "skipped: set TRACER_RUN_SLURM_TEST=1 to start a local Slurm cluster (root, apt-get)"
  exit 77
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "skipped: the single-node cluster runs its daemons as root"
  exit 77
fi
TRACER=$(readlink -f "$1")
SRC=$(readlink -f "${2:-$(dirname "$0")/../..}")
. "$SRC/tests/scaling/lib.sh"
SPEC=$SRC/tests/fixtures/specs/valid_minimal.json
T0=$(date +%s.%N)
elapsed() { echo "$(date +%s.%N) $T0" | awk '{printf "%.1f", $1 - $2}'; }

# 1. Packages (instant when present).
missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "[$(elapsed) s] packages present"

# 2. A private cluster under $T.
T=$(mktemp -d /tmp/tracer_slurm.XXXXXX)
# munged wants its socket's folders executable by all and writable by none
# but the owner.
chmod 0755 "$T"
mkdir -p "$T"/{munge,state,spool,run,log}
cleanup() {
  local rc=$?
  set +e
  if [ -f "$T/run/slurmctld.pid" ]; then
    squeue -h -o %A 2>/dev/null | sort -u | xargs -r scancel 2>/dev/null
  fi
  if [ "$rc" -ne 0 ]; then
    for f in "$T"/log/*.log "$T"/out/logs/*; do
      [ -f "$f" ] && { echo "--- $f"; tail -n 25 "$f"; }
    done
  fi
  # SIGTERM to all three at once (each takes 1-2 s to exit), then wait.
  local d pid pids=()
  for d in slurmd slurmctld munged; do
    pid=$(cat "$T/run/$d.pid" 2>/dev/null) || continue
    kill "$pid" 2>/dev/null && pids+=("$d:$pid")
  done
  for _ in $(seq 100); do
    local alive=0 p
    for p in "${pids[@]}"; do kill -0 "${p#*:}" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do
    if kill -0 "${p#*:}" 2>/dev/null; then
      echo "${p%%:*} (pid ${p#*:}) still running 10 s after SIGTERM: SIGKILL" >&2
      kill -9 "${p#*:}" 2>/dev/null
    fi
  done
  echo "[$(elapsed) s] daemons stopped"
  if [ "${TRACER_KEEP_SLURM_TEST:-0}" = 1 ]; then echo "kept $T"; else rm -rf "$T"; fi
  exit "$rc"
}
trap cleanup EXIT

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
for _ in $(seq 20); do
  CTLD_PORT=$((20000 + RANDOM % 20000))
  SLURMD_PORT=$((CTLD_PORT + 1))
  port_free "$CTLD_PORT" && port_free "$SLURMD_PORT" && break
done
HOST=$(hostname -s)
MUNGE_SOCKET=$T/munge/munge.socket

mungekey --create --keyfile="$T/munge/munge.key" --force
chmod 0400 "$T/munge/munge.key"
munged --key-file="$T/munge/munge.key" --socket="$MUNGE_SOCKET" --pid-file="$T/run/munged.pid" \
  --log-file="$T/log/munged.log" --seed-file="$T/munge/munged.seed"
munge --socket="$MUNGE_SOCKET" -n | unmunge --socket="$MUNGE_SOCKET" >/dev/null || fail "munge round trip"

cat >"$T/slurm.conf" <<CONF
ClusterName=tracertest
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/run/slurmctld.pid
SlurmdPidFile=$T/run/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
MailProg=/bin/true
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$T/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 120); do
  state=$(sinfo -h -N -o %T 2>/dev/null | head -1 || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "node not idle after 60 s (state '$state')"
echo "[$(elapsed) s] cluster up: $HOST idle, slurmctld :$CTLD_PORT, slurmd :$SLURMD_PORT"

# 3. The reference: one process.
single_run "$TRACER" "$SPEC" "$T/single.sqlite" --set repeats=2 || fail "single-process run failed"
echo "[$(elapsed) s] single-process reference run done"

# job_end ID: waits until the job (every task of an array) has ended and
# prints its final states, e.g. "JobState=COMPLETED".
job_end() {
  local id=$1 states=""
  for _ in $(seq 600); do
    states=$(scontrol -o show job "$id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | paste -sd' ')
    if [ -n "$states" ] && ! echo "$states" | grep -qE 'PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUE|SUSPENDED'; then
      echo "$states"
      return 0
    fi
    sleep 0.5
  done
  fail "job $id not done after 300 s ($states)"
}
wait_job() {  # ID: fails unless the job ended COMPLETED (all of its tasks)
  local states
  states=$(job_end "$1")
  [ "$states" = JobState=COMPLETED ] || { scontrol -o show job "$1" >&2; fail "job $1 ended: $states"; }
}

# 4. Submit through tracer, wait for the merge job.
S0=$(date +%s.%N)
"$TRACER" submit slurm "$SPEC" --tasks 4 --set repeats=2 --out "$T/out" --now | tee "$T/submit.log"
ARRAY=$(sed -n 's/^array_job_id=//p' "$T/submit.log")
MERGE=$(sed -n 's/^merge_job_id=//p' "$T/submit.log")
[ -n "$ARRAY" ] && [ -n "$MERGE" ] || fail "no job ids printed"
job=$(scontrol -o show job "$MERGE")
echo "$job" | grep -qE "Dependency=afterok:${ARRAY}|JobState=COMPLETED" || fail "merge $MERGE not afterok:$ARRAY: $job"
wait_job "$MERGE"
wait_job "$ARRAY"
SUBMIT_S=$(echo "$(date +%s.%N) $S0" | awk '{printf "%.1f", $1 - $2}')
echo "[$(elapsed) s] array $ARRAY (4 tasks) and merge $MERGE completed ${SUBMIT_S} s after submission"
for i in 0 1 2 3; do
  [ -f "$T/out/shard_$i.sqlite" ] || fail "no shard_$i.sqlite"
  grep -q "shard $i of 4" "$T"/out/logs/shard_"$i"_job"$ARRAY".out || fail "task $i log"
done
same_rows "$T/out/merged.sqlite" "$T/single.sqlite"

# 5. Resubmit one task (as after a failure): it resumes, the merge reruns.
"$T/out/submit.sh" --array=1 | tee "$T/resubmit.log"
MERGE2=$(sed -n 's/^merge_job_id=//p' "$T/resubmit.log")
ARRAY2=$(sed -n 's/^array_job_id=//p' "$T/resubmit.log")
wait_job "$MERGE2"
grep -q "2 already stored, 0 run" "$T"/out/logs/shard_1_job"$ARRAY2".out || fail "resubmitted task did not resume"
same_rows "$T/out/merged.sqlite" "$T/single.sqlite"
echo "[$(elapsed) s] resubmitted task 1 resumed; merged database unchanged"

# 6. A failing task (id 4 is no shard of 4: tracer run refuses it) must not
# leave the merge pending: --kill-on-invalid-dep cancels it; merged.sqlite stays.
"$T/out/submit.sh" --array=4 | tee "$T/fail.log"
ARRAY3=$(sed -n 's/^array_job_id=//p' "$T/fail.log")
MERGE3=$(sed -n 's/^merge_job_id=//p' "$T/fail.log")
[ "$(job_end "$ARRAY3")" = JobState=FAILED ] || fail "task 4 of 4 did not fail"
[ "$(job_end "$MERGE3")" = JobState=CANCELLED ] || fail "merge after a failed task not cancelled"
same_rows "$T/out/merged.sqlite" "$T/single.sqlite" >/dev/null
echo "[$(elapsed) s] failed task: merge job $MERGE3 cancelled, merged database kept"
# 7. Training: the driver job submits one 3-task array per iteration
# (sbatch --wait) and gathers it; the policy equals one tracer train process.
TSPEC=$SRC/tests/fixtures/specs/train_tiny.json
TSETS=(--set 'execution.plugin="nmpc"' --set training.hidden_width=0 --set task.timeout_s=1.0)
weights() { awk '/^ "metadata": \{/ {skip = 1} !skip {print} skip && /^ \},?$/ {skip = 0}' "$1"; }
"$TRACER" train "$TSPEC" "${TSETS[@]}" --set "training.output=\"$T/train_one.json\"" --checkpoints "$T/ck_one" \
  --db "$T/train_one.sqlite" -j 1 -q >/dev/null
"$TRACER" submit slurm "$TSPEC" --tasks 3 "${TSETS[@]}" --set "training.output=\"$T/train_slurm.json\"" \
  --out "$T/train" --now | tee "$T/train_submit.log"
DRIVER=$(sed -n 's/^driver_job_id=//p' "$T/train_submit.log")
[ -n "$DRIVER" ] || fail "no driver job id printed"
wait_job "$DRIVER"
diff <(weights "$T/train_one.json") <(weights "$T/train_slurm.json") >/dev/null || fail "Slurm-trained policy differs"
[ "$(sqlite3 "$T/train/curve.sqlite" "SELECT count(*) FROM training_iteration")" = 2 ] || fail "expected 2 iterations"
echo "[$(elapsed) s] training driver $DRIVER: 2 iterations of 3-task arrays equal one tracer train process"
# 8. Diagnosis: the counterfactual episodes of the fault fixture's study as a
# 3-task array; the merge job merges and attributes; equal to one process.
"$TRACER" run "$SRC/tests/fixtures/specs/diagnose_faults.json" --db "$T/study.sqlite" -j 2 -q >/dev/null
"$TRACER" diagnose --db "$T/study.sqlite" --counterfactual-db "$T/diag_one.sqlite" -j 2 --format json \
  >"$T/diag_one.json"
"$TRACER" submit slurm --diagnose "$T/study.sqlite" --tasks 3 --out "$T/diag" --now | tee "$T/diag_submit.log"
DMERGE=$(sed -n 's/^merge_job_id=//p' "$T/diag_submit.log")
[ -n "$DMERGE" ] || fail "no diagnosis merge job id printed"
wait_job "$DMERGE"
same_rows "$T/diag/merged.sqlite" "$T/diag_one.sqlite"
diff <(grep -v '"counterfactual_db"' "$T/diag_one.json") \
  <(grep -v '"counterfactual_db"' "$T/diag/report/diagnose_interventional.json") ||
  fail "the Slurm diagnosis differs from the one-process diagnosis"
echo "[$(elapsed) s] diagnosis: 3-task array and merge job attribute as one process"
# 9. The sampled calibration sweep, CI-sized: contexts drawn by generators,
# a 3-task array and its merge equal one process.
CSPEC=$SRC/tests/fixtures/calibration/sweep_train.json
single_run "$TRACER" "$CSPEC" "$T/cal_one.sqlite"
"$TRACER" submit slurm "$CSPEC" --tasks 3 --out "$T/cal" --now | tee "$T/cal_submit.log"
CMERGE=$(sed -n 's/^merge_job_id=//p' "$T/cal_submit.log")
[ -n "$CMERGE" ] || fail "no calibration merge job id printed"
wait_job "$CMERGE"
same_rows "$T/cal/merged.sqlite" "$T/cal_one.sqlite"
echo "[$(elapsed) s] sampled calibration sweep: 3-task array and merge equal one process"
echo "slurm cluster: 4-task array + dependent merge equal a single run; training driver equals one process;" \
  "diagnosis array equals one process; sampled calibration sweep equals one process; total $(elapsed) s"
