#!/usr/bin/env bash
# Golden tests of `bionic krige`: the map it writes for a fixed model matches R's gstat, its
# variogram JSON has the documented keys, and bad input is a one-line error with no output file.
set -u
bionic="$1"
data="$2"
source "$(dirname "$0")/../support/checks.sh"

"$bionic" krige --points "$data/gstat/points.csv" --grid 30x20 --cell 5 \
  --variogram spherical:nugget=0.0004,psill=0.005,range=45 \
  --out "$work/map.csv" --variogram-out "$work/v.json" 2>/dev/null || fail "krige exited non-zero"
[ "$(head -1 "$work/map.csv")" = "x,y,estimate,variance" ] || fail "map header"
[ "$(wc -l <"$work/map.csv")" -eq 601 ] || fail "map has $(wc -l <"$work/map.csv") lines, want 601"
worst="$(paste -d, "$work/map.csv" "$data/gstat/golden_spherical_nugget.csv" | awk -F, '
  NR > 1 {
    if ($1 != $5 || $2 != $6) { print "misordered"; exit }
    for (k = 3; k <= 4; k++) { d = ($k - $(k + 4)) / $(k + 4); if (d < 0) d = -d; if (d > w) w = d }
  }
  END { printf "%.3g\n", w }')"
awk -v w="$worst" 'BEGIN { exit !(w != "misordered" && w + 0 <= 1e-9) }' ||
  fail "map differs from gstat by $worst (relative)"
for key in model nugget psill range n_points converged; do
  grep -q "\"$key\"" "$work/v.json" || fail "v.json lacks \"$key\""
done
grep -q '"n_points": 60' "$work/v.json" || fail "v.json n_points"

# The moving neighbourhood: gstat's krige(nmax = 8, maxdist = 9), NA where no point is within
# 9 m (the CSV then says nan).
"$bionic" krige --points "$data/gstat/local_points.csv" --grid 30x20 --cell 5 \
  --variogram spherical:nugget=0.0004,psill=0.005,range=45 --nmax 8 --maxdist 9 \
  --out "$work/local.csv" --variogram-out "$work/local.json" 2>/dev/null || fail "local krige exited non-zero"
worst="$(paste -d, "$work/local.csv" "$data/gstat/golden_local_spherical_nugget_nmax8_maxdist9.csv" | awk -F, '
  NR > 1 {
    if ($1 != $5 || $2 != $6) { print "misordered"; exit }
    if ($7 == "NA") { if ($3 != "nan" || $4 != "nan") { print "not-nan"; exit } na++; next }
    for (k = 3; k <= 4; k++) { d = ($k - $(k + 4)) / $(k + 4); if (d < 0) d = -d; if (d > w) w = d }
  }
  END { if (na == 0) print "no-na"; else printf "%.3g\n", w }')"
awk -v w="$worst" 'BEGIN { exit !(w ~ /^[0-9.e+-]+$/ && w + 0 <= 1e-9) }' ||
  fail "local map differs from gstat: $worst"
grep -q '"kriging": "local"' "$work/local.json" || fail "local.json does not say local"
grep -q '"nmax": 8' "$work/local.json" || fail "local.json nmax"
grep -q '"kriging": "global"' "$work/v.json" || fail "v.json does not say global"

expect_error() {
  local what="$1" pattern="$2"; shift 2
  rm -f "$work/bad.csv"
  local err rc
  err="$("$bionic" krige "$@" --out "$work/bad.csv" 2>&1 >/dev/null)"; rc=$?
  [ "$rc" -ne 0 ] || fail "$what: exit status 0"
  [ "$(wc -l <<<"$err")" -eq 1 ] || fail "$what: $(wc -l <<<"$err") lines of error: $err"
  grep -q -- "$pattern" <<<"$err" || fail "$what: error does not mention '$pattern': $err"
  [ ! -e "$work/bad.csv" ] || fail "$what: wrote a partial output file"
}
printf 'x,y,value\n1,1,0.2\n2,2,0.3\n3,1,0.1\n4,4,0.5\n' >"$work/ok.csv"
printf 'x,y,val\n1,1,0.2\n2,2,0.3\n3,1,0.1\n' >"$work/nocol.csv"
printf 'x,y,value\n1,1,0.2\n2,2,NaN\n3,1,0.1\n' >"$work/nan.csv"
printf 'x,y,value\n1,1,0.2\n2,two,0.3\n3,1,0.1\n' >"$work/text.csv"
printf 'x,y,value\n1,1,0.2\n2,2,0.3\n' >"$work/two.csv"
expect_error "missing column" "no column 'value'" --points "$work/nocol.csv" --grid 5x5 --cell 1
expect_error "NaN value" "line 3" --points "$work/nan.csv" --grid 5x5 --cell 1
expect_error "non-numeric" "'two'" --points "$work/text.csv" --grid 5x5 --cell 1
expect_error "two points" "at least 3" --points "$work/two.csv" --grid 5x5 --cell 1
expect_error "empty grid" "--grid" --points "$work/ok.csv" --grid 0x5 --cell 1
expect_error "zero cell" "cell_size" --points "$work/ok.csv" --grid 5x5 --cell 0
expect_error "missing file" "cannot open" --points "$work/none.csv" --grid 5x5 --cell 1
expect_error "maxdist alone" "--maxdist needs --nmax" --points "$work/ok.csv" --grid 5x5 --cell 1 --maxdist 3
expect_error "bad model" "unknown variogram model" --points "$work/ok.csv" --grid 5x5 --cell 1 --model cubic

finish "krige CLI"
