#!/bin/bash
# One shard of a rotorsweep sweep per array task, one GPU each (on nodes without GPUs:
# submit.sh --gres none, or sbatch --gres=none). A task that Slurm stops (scancel, time
# limit: SIGTERM) exits 143 and leaves no partial shard folder.
# Submit with deploy/slurm/submit.sh (it adds the dependent merge job), or by hand:
#   sbatch --array=0-15 deploy/slurm/sweep-array.sbatch sweeps/bench_10m_trimmed.toml /scratch/$USER/run1
#SBATCH --job-name=rotorsweep-shard
#SBATCH --gres=gpu:1
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
sweep=${1:?sweep file}
work=${2:?shared output folder}
bin=${ROTORSWEEP:-rotorsweep}
mkdir -p "$work"
# SLURM_ARRAY_TASK_COUNT is the number of tasks of the array: the N of --shard I/N.
"$bin" run "$sweep" --backend auto --quiet \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --out "$work/shard-${SLURM_ARRAY_TASK_ID}"
