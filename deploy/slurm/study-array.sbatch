#!/usr/bin/env bash
# One shard of a `bionic study` per array task, into an --out folder on a filesystem every node
# shares. Submit with deploy/slurm/submit-study.sh, or by hand:
#
#   sbatch --array=0-$((N-1)) --cpus-per-task=C --export=ALL,BIONIC_SHARDS=N[,BIONIC=/path/to/bionic] \
#          study-array.sbatch STUDY-ARGS --out /shared/DIR
#
# Task I runs `bionic study STUDY-ARGS --shard I/N --jobs C`. A failed or cancelled task is
# rerun with the same command and --array=I: it makes only the runs that are missing.
# Shards are 0-based, as Slurm's array task ids here: task I of --array=0-(N−1) is shard I/N.
#SBATCH --job-name=bionic-study
#SBATCH --cpus-per-task=1
set -euo pipefail

: "${BIONIC_SHARDS:?set the shard count: sbatch --export=ALL,BIONIC_SHARDS=N ...}"
: "${SLURM_ARRAY_TASK_ID:?submit as an array job: sbatch --array=0-(N-1) ...}"
if [ "$SLURM_ARRAY_TASK_ID" -lt 0 ] || [ "$SLURM_ARRAY_TASK_ID" -ge "$BIONIC_SHARDS" ]; then
  echo "study-array.sbatch: array task $SLURM_ARRAY_TASK_ID is outside 0-$((BIONIC_SHARDS - 1))" >&2
  exit 2
fi
bionic="${BIONIC:-bionic}"
# --cpus-per-task is what Slurm gave this task: one study thread per CPU.
jobs="${SLURM_CPUS_PER_TASK:-1}"
echo "study-array.sbatch: shard $SLURM_ARRAY_TASK_ID/$BIONIC_SHARDS on $(hostname) with $jobs CPUs"
exec "$bionic" study "$@" --shard "$SLURM_ARRAY_TASK_ID/$BIONIC_SHARDS" --jobs "$jobs"
