#!/usr/bin/env bash
# ./bionic's build progress (deploy/build-progress.awk): a line when a build of 40 or more steps
# starts and at each tenth; nothing for a small build or one with no work; nothing on stdout.
#
#   build_progress_test.sh PROJECT_ROOT
set -euo pipefail
awk_file="$1/deploy/build-progress.awk"
fail=0
expect() {  # name, expected stderr, input
  local out err
  err=$(printf '%b' "$3" | awk -f "$awk_file" 2>&1 >/dev/null)
  out=$(printf '%b' "$3" | awk -f "$awk_file" 2>/dev/null)
  if [ "$err" != "$2" ] || [ -n "$out" ]; then
    printf 'FAIL %s\n--- expected stderr\n%s\n--- got stderr\n%s\n--- got stdout\n%s\n' \
      "$1" "$2" "$err" "$out"
    fail=1
  fi
}
steps=""
for i in $(seq 1 200); do steps+="[$i/200] Building CXX object o$i.o\\n"; done
expect "a long build" "bionic: building, 200 steps
bionic: built 20 of 200 steps (10%)
bionic: built 40 of 200 steps (20%)
bionic: built 60 of 200 steps (30%)
bionic: built 80 of 200 steps (40%)
bionic: built 100 of 200 steps (50%)
bionic: built 120 of 200 steps (60%)
bionic: built 140 of 200 steps (70%)
bionic: built 160 of 200 steps (80%)
bionic: built 180 of 200 steps (90%)
bionic: built 200 of 200 steps (100%)" "$steps"
expect "a few files" "" "[1/3] Building CXX object a.o\n[2/3] Building CXX object b.o\n[3/3] Linking bionic\n"
expect "no work" "" "ninja: no work to do.\n"
expect "compiler output between steps" "bionic: building, 50 steps
bionic: built 50 of 50 steps (100%)" "[1/50] a\nwarning: something [-Wall]\n[50/50] Linking bionic\n"
[ "$fail" -eq 0 ] && echo "build progress: 4 cases pass"
exit "$fail"
