set -euo pipefail
TRACER={{TRACER}}
SPEC={{SPEC}}
OUT={{OUT}}
TASK_COUNT={{TASKS}}   # shards; fixed at generation (regenerate with `tracer submit slurm --tasks` to change)
SETS=({{SETS}} )
{{PLUGIN_PATH}}
