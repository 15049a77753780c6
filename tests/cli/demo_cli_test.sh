#!/usr/bin/env bash
# `bionic demo`, the README's first command, end to end: it runs the services and simulated
# agents on its own DDS domain, reports a session with readings, a map and accuracy, leaves the
# session in the store it names marked finished, and the store exports it.
set -u
bionic="$1"
source "$(dirname "$0")/../support/checks.sh"

out="$("$bionic" demo --duration 12 --domain 130 --agents 3 --store "$work/store.sqlite" 2>&1)" ||
  fail "demo exited non-zero: $out"
session="$(awk '$1 == "session" {print $2}' <<<"$out")"
readings="$(awk '$1 == "readings" {print $2}' <<<"$out")"
[ -n "$session" ] || fail "no session line in: $out"
[ "${readings:-0}" -gt 3 ] || fail "want more than 3 readings, got '${readings:-}'"
grep -q "^store     $work/store.sqlite$" <<<"$out" || fail "the store line does not name --store"
grep -q "^map       v[1-9]" <<<"$out" || fail "no map in: $out"
grep -q "^accuracy  CA50 0\.[0-9]*" <<<"$out" || fail "no accuracy line"
[ "$(grep -c '^  sim-[0-9]*: [0-9]* readings' <<<"$out")" -eq 3 ] || fail "want a line per agent"

active="$(sqlite3 "$work/store.sqlite" "SELECT active FROM sessions WHERE session_id = '$session'")"
[ "$active" = "0" ] || fail "the finished demo session is still active ('$active')"
stored="$(sqlite3 "$work/store.sqlite" "SELECT COUNT(*) FROM readings WHERE session_id = '$session'")"
[ "$stored" -ge "$readings" ] || fail "the store has $stored readings, the demo reported $readings"
lines="$("$bionic" export --session "$session" --store "$work/store.sqlite" --format csv | wc -l)"
[ "$lines" -eq $((stored + 1)) ] || fail "export has $lines lines for $stored readings"

finish "demo"
