#!/usr/bin/env bash
# `bionic study`'s team readings on the command line: a bad value of each is refused naming the
# flag; --goal-weight-sweep writes its table and prints the rule; a rule, a start and a route
# given as flags reach study.json; --hurst changes the maps.
set -u
bionic="$1"
source "$(dirname "$0")/../support/checks.sh"

refused() {
  local flag="$1"; shift
  local err
  if err="$("$bionic" study --maps 1 --steps 20 --out "$work/refused" "$@" 2>&1)"; then
    fail "bionic study $* was accepted"
  fi
  grep -q -- "$flag" <<<"$err" || fail "bionic study $* does not name $flag: $err"
}
refused "--goal-weight" --goal-weight bogus
refused "--goal-weight" --goal-weight table:4=1,2=3
refused "--start" --start ring:0
refused "--ptp-route" --ptp-route diagonal
refused "--ablation-set" --ablation --ablation-set nope
refused "hurst" --hurst 1.5

out="$("$bionic" study --goal-weight-sweep 1,10 --agents 1,2 --maps 1 --steps 40 --jobs 2 \
  --out "$work/sweep" 2>&1)" || fail "the sweep exited non-zero: $out"
grep -q "^as a rule: --goal-weight table:1=[0-9.]*,2=[0-9.]*$" <<<"$out" || fail "no rule line: $out"
[ "$(grep -c '^| [12] | \(1\|10\) | 1 |' "$work/sweep/goal_weight_sweep.md")" -eq 4 ] ||
  fail "the sweep's table has not one row per team size and weight"

"$bionic" study --strategies ptp,sbs --agents 2 --maps 1 --steps 40 --jobs 1 --start ring:5 \
  --goal-weight fixed:3 --ptp-route line --out "$work/flags" >/dev/null 2>&1 ||
  fail "a study with the team flags exited non-zero"
for want in '"start": "ring:5"' '"goal_weight": "fixed:3"' '"ptp_route": "line"'; do
  grep -q "$want" "$work/flags/study.json" || fail "study.json lacks $want"
done

for h in 0.5 0.9; do
  "$bionic" study --strategies spiral --agents 1 --maps 1 --steps 40 --jobs 1 --hurst "$h" \
    --out "$work/h$h" >/dev/null 2>&1 || fail "--hurst $h exited non-zero"
done
cmp -s "$work/h0.5/runs/spiral-n01-none/map_000.csv" "$work/h0.9/runs/spiral-n01-none/map_000.csv" &&
  fail "--hurst 0.5 and 0.9 gave the same run"

finish "study team flag"
