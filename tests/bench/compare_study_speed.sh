#!/bin/bash
# Times the whole study of two builds of bionic against each other on a 2-core machine, fairly:
# each build is pinned to one core, in two rounds that swap the cores. Round 1 runs shard 0/2
# (A on cpu0, B on cpu1), round 2 shard 1/2 (A on cpu1, B on cpu0), so each build runs every
# run of the study once, spends about half its time on each core, and shares the machine's
# minutes with the other. Measured one after the other, or side by side unpinned, the figures
# moved by up to 20 % on a shared VM whose two cores were not equally fast.
#
#   tests/bench/compare_study_speed.sh A_BINARY B_BINARY OUT_DIR [-- B's extra study flags]
#
# A's study flags are "--paper --maps 100 --jobs 1"; B gets the same plus the flags after "--"
# (for example the readings A's --paper had, when B's --paper has other defaults). Prints each
# round and the totals (wall and user seconds) and the speed-up of B over A. Asserts nothing.
set -eu
if [ $# -lt 3 ]; then
  sed -n 2,13p "$0" >&2
  exit 2
fi
a=$1 b=$2 out=$3
shift 3
[ "${1:-}" = "--" ] && shift
maps=${MAPS:-100}
mkdir -p "$out"
rm -rf "$out/a" "$out/b"
for r in 0 1; do
  ca=$r cb=$((1 - r))
  /usr/bin/time -f "%e %U" -o "$out/a.$r" taskset -c $ca "$a" study --paper --maps "$maps" \
    --jobs 1 --shard $r/2 --out "$out/a" >"$out/a.$r.log" 2>&1 &
  /usr/bin/time -f "%e %U" -o "$out/b.$r" taskset -c $cb "$b" study --paper --maps "$maps" \
    --jobs 1 --shard $r/2 --out "$out/b" "$@" >"$out/b.$r.log" 2>&1 &
  wait
  echo "round $r (shard $r/2): A on cpu$ca $(cat "$out/a.$r") | B on cpu$cb $(cat "$out/b.$r")" \
    "(wall s, user s)"
done
python3 - "$out" <<'PY'
import sys
out = sys.argv[1]
def total(x):
    rounds = [open(f"{out}/{x}.{r}").read().split() for r in (0, 1)]
    return [sum(float(t[i]) for t in rounds) for i in (0, 1)]
a, b = total("a"), total("b")
print(f"A: {a[0]:.1f} s wall, {a[1]:.1f} s user; B: {b[0]:.1f} s wall, {b[1]:.1f} s user; "
      f"B is {a[0] / b[0]:.3f}x as fast (wall), {a[1] / b[1]:.3f}x (user)")
PY
