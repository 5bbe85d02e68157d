#!/bin/bash
# Submits N shard tasks (a job array, one GPU each) and the merge job that waits for them:
#   deploy/slurm/submit.sh SWEEP.toml N WORK_DIR
set -euo pipefail
sweep=${1:?sweep file}; n=${2:?number of shards}; work=${3:?shared output folder}
here=$(cd "$(dirname "$0")" && pwd)
array=$(sbatch --parsable --array=0-$((n - 1)) "$here/sweep-array.sbatch" "$sweep" "$work")
merge=$(sbatch --parsable --dependency=afterok:"${array%%;*}" "$here/merge.sbatch" "$work")
echo "shards: job array $array; merge: job $merge; results: $work/merged"
