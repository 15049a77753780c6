#!/usr/bin/env bash
# `bionic export` into GIS formats, read by GDAL's own tools: a recorded `bionic demo` session
# (DDS domain 161) exported as GeoTIFF, cloud-optimised GeoTIFF, ESRI ASCII grids and a
# GeoPackage of its readings. gdalinfo and ogrinfo must open each, all in the GeoTIFF's CRS
# (compared as PROJ strings by gdalsrsinfo), the grids with the GeoTIFF's size and corners, the
# GeoPackage with one point per stored reading.
set -u
bionic="$1"
source "$(dirname "$0")/../support/checks.sh"
store="$work/store.sqlite"

out="$("$bionic" demo --duration 12 --time-scale 16 --domain 161 --agents 2 --seed 7 \
  --store "$store" 2>&1)" || fail "demo: $out"
session="$(awk '$1 == "session" {print $2}' <<<"$out")"
[ -n "$session" ] || { echo "FAIL: no session line in: $out"; exit 1; }
readings="$(sqlite3 "$store" "SELECT count(*) FROM readings WHERE session_id = '$session'")"
[ "$readings" -gt 0 ] || fail "the demo stored no readings"

export_as() {  # FORMAT OUT
  "$bionic" export --store "$store" --session "$session" --format "$1" --out "$2" 2>&1 ||
    fail "export --format $1: exit $?"
}
export_as geotiff "$work/map.tif" >/dev/null
export_as cog "$work/map_cog.tif" >/dev/null
asc_files="$(export_as asc "$work/grid")"
export_as gpkg "$work/readings.gpkg" >/dev/null
[ "$(sort <<<"$asc_files" | tr '\n' ' ')" = \
  "$work/grid.asc $work/grid.prj $work/grid_variance.asc $work/grid_variance.prj " ] ||
  fail "--format asc wrote: $asc_files"

crs() { gdalsrsinfo -o proj4 "$1" 2>&1 | sed '/^$/d' | tr -d "'"; }
tif_crs="$(crs "$work/map.tif")"
grep -q "+proj=aeqd" <<<"$tif_crs" || fail "the GeoTIFF's CRS is not azimuthal equidistant: $tif_crs"
for f in map_cog.tif grid.asc grid_variance.asc readings.gpkg; do
  [ "$(crs "$work/$f")" = "$tif_crs" ] || fail "$f's CRS $(crs "$work/$f") is not the GeoTIFF's $tif_crs"
done

corners() { gdalinfo "$1" | grep -E '^(Size is|Upper Left|Lower Right)'; }
tif_corners="$(corners "$work/map.tif")"
[ -n "$tif_corners" ] || fail "gdalinfo cannot read map.tif"
for f in map_cog.tif grid.asc grid_variance.asc; do
  [ "$(corners "$work/$f")" = "$tif_corners" ] || fail "$f's size or corners differ from the GeoTIFF's"
done
gdalinfo "$work/map_cog.tif" | grep -q "LAYOUT=COG" || fail "map_cog.tif is not a COG"
gdalinfo "$work/grid.asc" | grep -q "Driver: AAIGrid" || fail "grid.asc is not an ESRI ASCII grid"
[ "$(gdalinfo "$work/map.tif" | grep -c '^Band ')" = 2 ] || fail "the GeoTIFF has not two bands"

layer="$(ogrinfo -so "$work/readings.gpkg" readings 2>&1)"
grep -q "^Geometry: Point" <<<"$layer" || fail "the GeoPackage's layer is not points: $layer"
grep -q "^Feature Count: $readings$" <<<"$layer" || fail "not $readings features: $layer"
for column in "taken_utc: DateTime" "value: Real" "person: String" "unit: String"; do
  grep -q "^$column" <<<"$layer" || fail "no column $column: $layer"
done
# Every point inside the map's extent (metres of the same CRS), give or take 10 m of GPS error:
# the points are where the readings were taken, not somewhere else in the world.
numbers() { tr -c '0-9.\n-' ' ' | xargs; }
extent="$(sed -n 's/^Extent: //p' <<<"$layer" | numbers)"
map="$(gdalinfo "$work/map.tif" | grep -E '^(Upper Left|Lower Right)' | sed 's/).*//' | numbers)"
awk -v e="$extent" -v m="$map" 'BEGIN {
  split(e, p, " "); split(m, g, " ")  # p: xmin ymin xmax ymax; g: left top right bottom
  exit !(p[1] >= g[1] - 10 && p[3] <= g[3] + 10 && p[2] >= g[4] - 10 && p[4] <= g[2] + 10 &&
         g[3] > g[1] && g[2] > g[4])
}' || fail "the readings' extent ($extent) is not within the map's ($map)"

err="$("$bionic" export --store "$store" --session "$session" --format gpkg 2>&1)" &&
  fail "gpkg to standard output was accepted"
grep -q "needs --out" <<<"$err" || fail "no clear error for gpkg without --out: $err"
err="$("$bionic" export --store "$store" --session "$session" --format shp --out x 2>&1)" &&
  fail "--format shp was accepted"
grep -q "must be csv, geojson, gpkg" <<<"$err" || fail "no clear error for --format shp: $err"

finish "export GIS ($readings readings)"
