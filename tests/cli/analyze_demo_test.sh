#!/usr/bin/env bash
# The field experiment's analysis on recorded sessions: three `bionic demo` runs on one field
# (the same seed), started at the centre, at the edges and spread out, into one store; then
# `bionic analyze` labels them by start, scores each against the truth kriged from the other
# two (leave-one-out), and writes the per-reading curves and the maps after K readings
# (DDS domain 132).
set -u
bionic="$1"
source "$(dirname "$0")/../support/checks.sh"

declare -A session_of
for start in centre edges spread; do
  out="$("$bionic" demo --duration 15 --time-scale 16 --domain 132 --agents 3 --seed 7 \
    --start "$start" --store "$work/store.sqlite" 2>&1)" || fail "demo --start $start: $out"
  session_of[$start]="$(awk '$1 == "session" {print $2}' <<<"$out")"
  [ -n "${session_of[$start]}" ] || fail "no session line for --start $start in: $out"
  # Different starts are different first positions: the first readings of the sessions differ.
  first="$(sqlite3 "$work/store.sqlite" "SELECT col || ',' || row FROM readings WHERE \
    session_id = '${session_of[$start]}' ORDER BY received_unix_ms LIMIT 1")"
  firsts+=("$first")
done
[ "${firsts[0]}" != "${firsts[1]}" ] || fail "centre and edges started in the same cell ${firsts[0]}"

a="${session_of[centre]}" b="${session_of[edges]}" c="${session_of[spread]}"
report="$("$bionic" analyze --store "$work/store.sqlite" --sessions "$a,$b,$c" \
  --starts "$a=centre,$b=edges,$c=spread" --map-after 10 --out "$work/analysis" 2>&1)" ||
  fail "analyze: $report"
md="$work/analysis/report.md"
[ -f "$md" ] || fail "no report.md: $report"
grep -q "leave-one-out" "$md" || fail "the report does not say the truth is leave-one-out"
for start in centre edges spread; do
  id="${session_of[$start]}"
  row="$(grep "^| $id |" "$md")"
  [ -n "$row" ] || fail "no row for $id in the report"
  grep -q "| $start |" <<<"$row" || fail "the row of $id is not labelled $start: $row"
  grep -q "others (" <<<"$row" || fail "$id is not scored against the other sessions: $row"
  [ -f "$work/analysis/$id.csv" ] || fail "no curve file $id.csv"
  [ "$(head -1 "$work/analysis/$id.csv")" = "reading,ca50,ca75,ca90,ca95,ca99,sse" ] ||
    fail "$id.csv has another header"
  [ "$(wc -l <"$work/analysis/$id.csv")" -gt 10 ] || fail "$id.csv has 10 readings or fewer"
  [ -s "$work/analysis/${id}_after.png" ] || fail "no map of $id after 10 readings"
  # Every CA in [0, 1] and every SSE finite and non-negative.
  awk -F, 'NR > 1 { for (i = 2; i <= 6; ++i) if ($i < 0 || $i > 1) bad = 1; if (!($7 >= 0)) bad = 1 }
           END { exit bad }' "$work/analysis/$id.csv" || fail "$id.csv has a CA outside [0, 1] or a bad SSE"
done

# The comparison by start: one row per start label, each over its one session.
for start in centre edges spread; do
  sed -n '/^## By start/,/^!\[/p' "$md" | grep -q "^| $start | 1 |" ||
    fail "the by-start table has no row for $start"
done

finish "analyze"
