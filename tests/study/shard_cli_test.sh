#!/usr/bin/env bash
# `bionic study --shard I/N` in two processes at once into one folder, merged with
# --report-only, gives the same files as one process; a missing run is reported with exit
# status 3; --dry-run counts runs and writes nothing; bad --shard values are refused.
set -u
bionic="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
config="$here/small_study.json"
source "$(dirname "$0")/../support/checks.sh"

"$bionic" study --config "$config" --out "$work/one" --jobs 2 >"$work/one.log" 2>&1 ||
  { cat "$work/one.log"; fail "single-process study exited non-zero"; }

pids=()
for i in 0 1; do
  "$bionic" study --config "$config" --out "$work/two" --shard "$i/2" --jobs 1 \
    >"$work/shard$i.log" 2>&1 &
  pids+=($!)
done
for i in 0 1; do
  wait "${pids[$i]}" || { cat "$work/shard$i.log"; fail "shard $i/2 exited non-zero"; }
done
grep -q "shard 1/2 done" "$work/shard1.log" || fail "shard 1/2 did not say it is done"
[ ! -e "$work/two/report.md" ] || fail "a shard wrote the report (only --report-only merges)"
runs="$(find "$work/two/runs" -name 'map_*.csv' | wc -l)"
[ "$runs" -eq 24 ] || fail "the two shards wrote $runs run files, want 24"

"$bionic" study --config "$config" --out "$work/two" --report-only >"$work/merge.log" 2>&1
rc=$?
[ "$rc" -eq 0 ] || { cat "$work/merge.log"; fail "--report-only of a complete study: exit $rc"; }
"$here/same_results.sh" "$work/one" "$work/two" || fail "merged shards differ from one process"
[ -s "$work/two/factorial.csv" ] || fail "no factorial.csv in the merge"

# A shard's run lost: the merge still writes the tables, says what is missing, exits 3.
rm "$work/two/runs/ptp-n02-none/map_001.csv"
err="$("$bionic" study --config "$config" --out "$work/two" --report-only 2>&1 >/dev/null)"
rc=$?
[ "$rc" -eq 3 ] || fail "--report-only with a missing run: exit $rc, want 3"
grep -q "1 of 24 runs are missing" <<<"$err" || fail "missing run not reported: $err"
grep -q '^\*\*Incomplete:\*\* 1 of 24 runs' "$work/two/report.md" || fail "report.md not flagged"
# Running its shard again (run 7 of the canonical order: shard 1 of 2) makes only the lost run.
out="$("$bionic" study --config "$config" --out "$work/two" --shard 1/2 2>&1)" ||
  fail "rerun of shard 1/2 failed: $out"
grep -q "1 runs in .* (11 found from an earlier invocation)" <<<"$out" ||
  fail "rerun of shard 1/2 did not make exactly the lost run: $out"
"$bionic" study --config "$config" --out "$work/two" --report-only >/dev/null 2>&1 ||
  fail "--report-only after the rerun"
"$here/same_results.sh" "$work/one" "$work/two" >/dev/null || fail "rerun merge differs"

# The dry run: counts, an estimate, nothing written.
dry="$("$bionic" study --config "$config" --out "$work/dry" --dry-run --sample 4 --shard 1/3 2>/dev/null)" ||
  fail "--dry-run exited non-zero"
grep -q "runs: 8 configurations × 3 maps = 24 runs; 24 not yet run" <<<"$dry" || fail "dry run: $dry"
grep -q "estimate: [0-9.]* CPU-hours for the whole study" <<<"$dry" || fail "dry run: $dry"
grep -q "shard 1/3: 8 runs" <<<"$dry" || fail "dry run shard: $dry"
[ ! -e "$work/dry" ] || fail "--dry-run wrote into its --out"

expect_error() {
  local what="$1" pattern="$2"; shift 2
  local err rc
  err="$("$bionic" study --config "$config" --out "$work/bad" "$@" 2>&1 >/dev/null)"; rc=$?
  [ "$rc" -eq 1 ] || fail "$what: exit status $rc"
  grep -q -- "$pattern" <<<"$err" || fail "$what: error does not mention '$pattern': $err"
}
expect_error "shard beyond the count" "must be I/N" --shard 2/2
expect_error "no shards" "must be I/N" --shard 0/0
expect_error "shard not a fraction" "must be I/N" --shard 2
expect_error "report of one shard" "takes no --shard" --report-only --shard 0/2
[ ! -e "$work/bad/runs" ] || fail "a refused command wrote runs"

finish "study shard CLI"
