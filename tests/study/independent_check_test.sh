#!/usr/bin/env bash
# The study's metrics recomputed by tests/study/check_metrics.py (Python, not the project's C++)
# from --dump files match the run files: with the truth's threshold and with each map's own,
# on S-curve maps (ties at the top) as well as plain ones.
set -u
bionic="$1"
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
for threshold in truth own; do
  for transform in none scurve; do
    out="$work/$threshold-$transform"
    "$bionic" study --maps 2 --agents 1,4 --strategies ptp,sbs --steps 120 --jobs 2 \
      --ca-threshold "$threshold" --map-transform "$transform" \
      --out "$out" --dump "$out/dump" >/dev/null 2>&1 || {
      echo "FAIL: bionic study ($threshold, $transform) exited non-zero"
      failures=$((failures + 1))
      continue
    }
    python3 "$here/check_metrics.py" "$out" "$out/dump" || failures=$((failures + 1))
  done
done
# The check itself fails on a wrong run file.
out="$work/truth-none"
sed -i '2,$s/^\(30,120\),[0-9.e-]*/\1,0.123456789/' "$out/runs/sbs-n04-none/map_000.csv"
if python3 "$here/check_metrics.py" "$out" "$out/dump" >/dev/null; then
  echo "FAIL: a corrupted run file passed the check"
  failures=$((failures + 1))
fi
exit $((failures > 0))
