# Reads ninja's output (NINJA_STATUS="[%f/%t] ") and writes a line to stderr when a build of at
# least `every` steps (default 40) starts and at each tenth of it; a small or empty build stays
# quiet. Used by ./bionic, whose first build takes minutes.
#
#   ... | awk -v every=40 -f deploy/build-progress.awk
BEGIN {
  if (every == "") every = 40
}
match($0, /^\[[0-9]+\/[0-9]+\]/) {
  split(substr($0, 2, RLENGTH - 2), n, "/")
  if (n[2] + 0 < every + 0) next
  tenth = int(10 * n[1] / n[2])
  if (!started) {
    printf "bionic: building, %d steps\n", n[2] > "/dev/stderr"
    started = 1
  }
  if (tenth > shown) {
    printf "bionic: built %d of %d steps (%d%%)\n", n[1], n[2], 10 * tenth > "/dev/stderr"
    shown = tenth
  }
  fflush("/dev/stderr")
}
