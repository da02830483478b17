#!/usr/bin/env bash
# A bench_exploration sweep as a Slurm job array: array task k runs shard k+1 of N (N = the array's size).
#
#   sbatch --array=0-3 scripts/slurm_sweep.sh OUT_DIR [bench_exploration options...]
#   # when every task has finished (e.g. sbatch --dependency=afterok:JOBID):
#   /usr/bin/python3 scripts/merge_benchmark_logs.py OUT_DIR/logs OUT_DIR/shards/*.log
#   bash scripts/ompl_benchmark_db.sh OUT_DIR/logs OUT_DIR/explore.db
#
# Each task writes OUT_DIR/shards/MAP.shardIofN.log and OUT_DIR/shards/shard-I-of-N.csv (the same files
# scripts/sweep.py's Dask tasks write). OUT_DIR and the build must be on a file system every node sees.
# SRM_BENCH overrides the program (default: build/bin/bench_exploration next to this script). Outside Slurm, set
# SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT yourself to run one shard.
#SBATCH --job-name=srm-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=srm-sweep-%A_%a.out
set -euo pipefail

[[ $# -ge 1 ]] || { echo "usage: $0 OUT_DIR [bench_exploration options...]" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?not a Slurm array task (set SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT)}"
: "${SLURM_ARRAY_TASK_COUNT:?not a Slurm array task (set SLURM_ARRAY_TASK_COUNT)}"
out=$1
shift
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bench=${SRM_BENCH:-$here/../build/bin/bench_exploration}
[[ -x $bench ]] || { echo "$0: $bench is not an executable (build first: bash scripts/build.sh)" >&2; exit 2; }
i=$((SLURM_ARRAY_TASK_ID + 1))
n=$SLURM_ARRAY_TASK_COUNT
mkdir -p "$out/shards"
exec "$bench" "$@" --shard "$i/$n" --ompl-log "$out/shards" --csv "$out/shards/shard-$i-of-$n.csv" --quiet
