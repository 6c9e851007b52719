#!/bin/bash
#SBATCH --job-name={{JOB_NAME}}
#SBATCH --array=0-{{TASK_MAX}}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task={{CPUS}}
{{SBATCH_COMMON}}#SBATCH --output={{OUT_RAW}}/logs/{{LOG_PATTERN}}
