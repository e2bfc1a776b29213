#!/bin/bash
# One array task = one shard of an experiment sweep; submitted by tools/sweep/slurm.sh, which
# also queues the report job after the array. Settings come from the environment:
#   SWEEP_BIN   the experiments binary (a path every node sees)
#   SWEEP_DIR   the shared results directory
#   SWEEP_ARGS  the sweep's arguments, e.g. "--random 1000 --seed 3 --gain 0.6:1.5"
#SBATCH --job-name=soccer-sweep
#SBATCH --cpus-per-task=1
set -euo pipefail
k=${SLURM_ARRAY_TASK_ID:?run this as a job array (tools/sweep/slurm.sh)}
n=${SLURM_ARRAY_TASK_COUNT:?}
# shellcheck disable=SC2086  # SWEEP_ARGS is a list of words
exec "$SWEEP_BIN" $SWEEP_ARGS --shard "$k/$n" --results "$SWEEP_DIR/shard_$k.csv" \
    -j "${SLURM_CPUS_PER_TASK:-1}" --no-pictures --no-progress
