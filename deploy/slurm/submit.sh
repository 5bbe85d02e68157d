#!/bin/bash
# Submits N shard tasks (a job array, one GPU each) and the merge job that waits for them:
#   deploy/slurm/submit.sh [OPTIONS] SWEEP.toml N WORK_DIR
# Options (each overrides the #SBATCH line of sweep-array.sbatch for the shard tasks):
#   --gres SPEC            generic resources per shard task [gpu:1]; `--gres none` on
#                          nodes without GPUs (sbatch refuses gpu:1 there), e.g. to run
#                          the CPU path: rotorsweep's --backend auto falls back to it
#   --cpus-per-task N      CPUs per shard task [4] and of the merge job [2]
#   --partition NAME       the partition of both jobs [the cluster's default]
#   --time HH:MM:SS        time limit of each shard task [02:00:00]
# ROTORSWEEP names the binary if it is not on PATH (the jobs inherit the environment).
# Prints the two job ids: "shards: job array A; merge: job M; results: WORK_DIR/merged".
set -euo pipefail
usage() { sed -n '2,13p' "$0" >&2; exit 2; }
gres=gpu:1
shard_args=()
both_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --gres) gres=${2:?--gres needs a value}; shift 2 ;;
    --cpus-per-task) both_args+=(--cpus-per-task="${2:?--cpus-per-task needs a value}"); shift 2 ;;
    --partition) both_args+=(--partition="${2:?--partition needs a value}"); shift 2 ;;
    --time) shard_args+=(--time="${2:?--time needs a value}"); shift 2 ;;
    -h|--help) usage ;;
    --) shift; break ;;
    -*) echo "submit.sh: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -eq 3 ] || usage
sweep=$1; n=$2; work=$3
case "$n" in ''|*[!0-9]*|0) echo "submit.sh: N must be a whole number >= 1, not '$n'" >&2; exit 2 ;; esac
# --gres=none replaces the script's --gres=gpu:1 (sbatch: "none" requests no GRES).
shard_args+=(--gres="$gres")
here=$(cd "$(dirname "$0")" && pwd)
# (${a[@]+"${a[@]}"}: an empty list under `set -u` in any bash.)
array=$(sbatch --parsable ${both_args[@]+"${both_args[@]}"} "${shard_args[@]}" --array=0-$((n - 1)) \
  "$here/sweep-array.sbatch" "$sweep" "$work")
merge=$(sbatch --parsable ${both_args[@]+"${both_args[@]}"} --dependency=afterok:"${array%%;*}" \
  "$here/merge.sbatch" "$work")
echo "shards: job array ${array%%;*}; merge: job ${merge%%;*}; results: $work/merged"
