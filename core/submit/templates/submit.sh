#!/bin/bash
# Submits the job array, then the merge as a job that starts when every task of the
# array has succeeded: what `tracer submit slurm --now` does. Arguments go to the
# array's sbatch, e.g. `submit.sh --array=2,5` reruns tasks 2 and 5 and then the merge.
set -euo pipefail
OUT={{OUT}}
array=$(sbatch --parsable "$@" "$OUT/array.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterok:"$array" "$OUT/merge.sbatch")
merge=${merge%%;*}
echo "array_job_id=$array"
echo "merge_job_id=$merge"
