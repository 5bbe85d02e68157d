#!/bin/bash
# Merges the shard folders of deploy/slurm/sweep-array.sbatch once every array task
# succeeded (submitted with --dependency=afterok:<array job id>).
#SBATCH --job-name=rotorsweep-merge
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=%x-%j.out
set -euo pipefail
work=${1:?shared output folder}
bin=${ROTORSWEEP:-rotorsweep}
# merge refuses a missing, duplicated, incomplete, damaged or foreign shard (every file
# is checked against its shard's checksums) and writes nothing then.
"$bin" merge --out "$work/merged" "$work"/shard-*
