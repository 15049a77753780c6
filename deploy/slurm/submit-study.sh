#!/usr/bin/env bash
# Submits a `bionic study` to Slurm: an array job with one task per shard, and the report job
# that merges them once every task has succeeded (--dependency=afterok).
#
#   deploy/slurm/submit-study.sh --shards 64 --cpus 4 -- --factorial --maps 100 --out /shared/fact
#
# Options (before --):
#   --shards N       array tasks, one shard each (required)
#   --cpus C         --cpus-per-task of each shard; the shard runs C study threads (default 1)
#   --max-running M  at most M shards at once (--array=0-(N-1)%M)
#   --bionic PATH    the bionic executable, on a path every node sees (default: this checkout's
#                    build/release/bin/bionic, else `bionic` on PATH)
#   --sbatch "OPTS"  more sbatch options for both jobs (e.g. "--partition=long --time=4:00:00
#                    --output=/shared/logs/%x-%A_%a.out")
# After --: the study's arguments; --out must name a folder on a filesystem every node shares.
# Prints "array=ID report=ID" on stdout.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
shards="" cpus=1 max_running="" bionic="" extra=""
usage() { sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="${2:-}"; shift 2 ;;
    --cpus) cpus="${2:-}"; shift 2 ;;
    --max-running) max_running="${2:-}"; shift 2 ;;
    --bionic) bionic="${2:-}"; shift 2 ;;
    --sbatch) extra="${2:-}"; shift 2 ;;
    --) shift; break ;;
    -h | --help) usage ;;
    *) echo "submit-study.sh: unknown option $1 (study arguments go after --)" >&2; usage ;;
  esac
done
positive() { [[ "$1" =~ ^[1-9][0-9]*$ ]]; }
positive "$shards" || { echo "submit-study.sh: --shards N is required (N ≥ 1)" >&2; exit 2; }
positive "$cpus" || { echo "submit-study.sh: --cpus must be ≥ 1" >&2; exit 2; }
[ -z "$max_running" ] || positive "$max_running" ||
  { echo "submit-study.sh: --max-running must be ≥ 1" >&2; exit 2; }
[ $# -gt 0 ] || { echo "submit-study.sh: give the study's arguments after --" >&2; exit 2; }
if [ -z "$bionic" ]; then
  if [ -x "$here/../../build/release/bin/bionic" ]; then
    bionic="$(cd "$here/../../build/release/bin" && pwd)/bionic"
  else
    bionic="$(command -v bionic)" || { echo "submit-study.sh: no bionic; use --bionic" >&2; exit 2; }
  fi
fi

# Refuse a study that cannot run (bad flags, another study in --out) before it reaches the
# queue: the dry run checks both; one sampled run keeps it short.
if ! check="$("$bionic" study "$@" --dry-run --sample 1 2>&1)"; then
  echo "$check" >&2
  echo "submit-study.sh: the study's arguments are refused (above); nothing submitted" >&2
  exit 2
fi

array_spec="0-$((shards - 1))${max_running:+%$max_running}"
# shellcheck disable=SC2086  # $extra is a list of sbatch options
array_id="$(sbatch --parsable --array="$array_spec" --cpus-per-task="$cpus" \
  --export="ALL,BIONIC_SHARDS=$shards,BIONIC=$bionic" $extra "$here/study-array.sbatch" "$@")"
array_id="${array_id%%;*}"
# shellcheck disable=SC2086
report_id="$(sbatch --parsable --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
  --export="ALL,BIONIC=$bionic" $extra "$here/study-report.sbatch" "$@")"
report_id="${report_id%%;*}"
echo "submit-study.sh: array job $array_id ($shards shards × $cpus CPUs), report job $report_id" \
  "after it" >&2
echo "array=$array_id report=$report_id"
