#!/usr/bin/env bash
# The merge of every shard of a `bionic study`: tables, plots, report.md (and factorial.csv for
# a factorial) in the shared --out folder. Submit after the array job:
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID --kill-on-invalid-dep=yes [--export=ALL,BIONIC=...] \
#          study-report.sbatch STUDY-ARGS --out /shared/DIR
#
# The STUDY-ARGS are the array job's. It fails (exit status 3, the tables written anyway) when
# runs are missing, so a lost shard cannot pass for a finished study.
#SBATCH --job-name=bionic-study-report
#SBATCH --cpus-per-task=1
set -euo pipefail

bionic="${BIONIC:-bionic}"
exec "$bionic" study "$@" --report-only
