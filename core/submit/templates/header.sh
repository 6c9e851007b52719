set -euo pipefail
TRACER={{TRACER}}
{{INPUT_VARS}}OUT={{OUT}}
TASK_COUNT={{TASKS}}   # shards; fixed at generation (regenerate with `tracer submit slurm --tasks` to change)
{{PLUGIN_PATH}}
