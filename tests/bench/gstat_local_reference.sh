#!/usr/bin/env bash
# Times `bionic krige --nmax` (the whole process) against R's gstat krige(nmax =) (its call
# alone) on the same readings, grid and fixed spherical model, in one run, and checks that the
# two maps agree. Not a test: it prints figures. Needs Debian's r-cran-gstat.
#   tests/bench/gstat_local_reference.sh build/release/bin/bionic [READINGS] [CELLS] [NMAX]
# Defaults: 8000 readings on a 1 km square, 250 × 250 cells of 4 m, nmax 64, range 200 m.
set -euo pipefail
bionic="$1"
n="${2:-8000}"
width="${3:-250}"
nmax="${4:-64}"
cell=4
side=$((width * cell))
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
command -v Rscript >/dev/null || { echo "Rscript not found: apt-get install r-cran-gstat" >&2; exit 2; }

Rscript - "$n" "$side" "$work/points.csv" <<'R'
a <- commandArgs(trailingOnly = TRUE)
set.seed(1)
n <- as.integer(a[1]); side <- as.numeric(a[2])
x <- runif(n, 0, side); y <- runif(n, 0, side)
v <- 0.25 + 0.08 * sin(x / 90) * cos(y / 130) + rnorm(n, 0, 0.01)
write.csv(data.frame(x = sprintf("%.17g", x), y = sprintf("%.17g", y), value = sprintf("%.17g", v)),
          a[3], row.names = FALSE, quote = FALSE)
R

start=$(date +%s.%N)
"$bionic" krige --points "$work/points.csv" --grid "${width}x${width}" --cell "$cell" \
  --variogram spherical:nugget=0,psill=0.006,range=200 --nmax "$nmax" --out "$work/bionic.csv" \
  2>/dev/null
end=$(date +%s.%N)
bionic_s=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')

gstat_s=$(Rscript - "$work/points.csv" "$width" "$cell" "$nmax" "$work/gstat.csv" <<'R'
suppressMessages({ library(sp); library(gstat) })
a <- commandArgs(trailingOnly = TRUE)
pts <- read.csv(a[1]); w <- as.integer(a[2]); cell <- as.numeric(a[3]); nmax <- as.integer(a[4])
grid <- expand.grid(x = (0:(w - 1) + 0.5) * cell, y = (0:(w - 1) + 0.5) * cell)
grid <- grid[order(grid$y, grid$x), ]
coordinates(pts) <- ~x + y
coordinates(grid) <- ~x + y
model <- vgm(psill = 0.006, model = "Sph", range = 200, nugget = 0)
t <- system.time(k <- krige(value ~ 1, pts, grid, model = model, nmax = nmax,
                            debug.level = 0))[["elapsed"]]
write.csv(data.frame(estimate = sprintf("%.17g", k$var1.pred),
                     variance = sprintf("%.17g", k$var1.var)), a[5], row.names = FALSE, quote = FALSE)
cat(t)
R
)

worst=$(paste -d, <(cut -d, -f3,4 "$work/bionic.csv") "$work/gstat.csv" | awk -F, '
  NR > 1 { for (k = 1; k <= 2; k++) { d = ($k - $(k + 2)) / $(k + 2); if (d < 0) d = -d; if (d > w) w = d } }
  END { printf "%.2g", w }')
printf 'readings %d, %dx%d cells of %d m, nmax %d\n' "$n" "$width" "$width" "$cell" "$nmax"
printf '  bionic krige (whole process): %.2f s\n' "$bionic_s"
printf '  gstat krige (call alone):     %.2f s\n' "$gstat_s"
printf '  gstat / bionic: %.1fx; largest relative difference: %s\n' \
  "$(awk -v g="$gstat_s" -v b="$bionic_s" 'BEGIN { print g / b }')" "$worst"
