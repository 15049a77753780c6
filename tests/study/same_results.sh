#!/usr/bin/env bash
# Exits 0 when two study folders hold the same results byte for byte: every run file, curve,
# table, plot and factorial.csv, and report.md but for its wall-time line (a merge made with
# --report-only has none). study.json is left out: it records --jobs and --out.
# Usage: same_results.sh FOLDER_A FOLDER_B
set -u
a="$1" b="$2"
status=0
list() { (cd "$1" && find . -type f ! -name study.json ! -name '*.tmp.*' | LC_ALL=C sort); }
if ! diff <(list "$a") <(list "$b") >/dev/null; then
  echo "the two studies hold different files:"
  diff <(list "$a") <(list "$b") | head -20
  status=1
fi
# report.md without its "Wall time of this invocation" paragraph.
no_wall_time() { awk '/^Wall time of this invocation/ { skip = 1; next } skip && $0 == "" { skip = 0; next } { skip = 0; print }' "$1"; }
compared=0
while read -r f; do
  [ -f "$b/$f" ] || continue
  if [ "$f" = "./report.md" ]; then
    if ! cmp -s <(no_wall_time "$a/$f") <(no_wall_time "$b/$f"); then
      echo "differs: $f"
      status=1
    fi
  elif ! cmp -s "$a/$f" "$b/$f"; then
    echo "differs: $f"
    status=1
  fi
  compared=$((compared + 1))
done < <(list "$a")
[ "$compared" -gt 0 ] || { echo "no files compared in $a"; status=1; }
[ "$status" -eq 0 ] && echo "same results: $compared files of $a and $b"
exit "$status"
