#!/usr/bin/env bash
# The dependency rule of docs/architecture.md, checked on the sources. The rooms are read from
# the tree, so a new folder is covered without editing this file:
#   services/lib/<x>     a library: includes only libraries;
#   services/<x>         a service process (kriging, planner, recorder, simagent) and gateway/:
#                        libraries and its own folder;
#   services/tools/<x>   a tool (cli, launcher, bench): anything;
#   firmware/            none of the above (it builds for the ESP32 without them).
# Each violation is printed with its file and line; the test fails if there is one.
#   dependency_rule.sh PROJECT_ROOT
set -euo pipefail
source "$(dirname "$0")/support/tree_check.sh"
cd "$1"

folders_in() { find "$1" -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | sort; }
mapfile -t libraries < <(folders_in services/lib)
mapfile -t services < <(folders_in services | grep -vx 'lib\|tools')
mapfile -t tools < <(folders_in services/tools)
if [ "${#libraries[@]}" -eq 0 ] || [ "${#services[@]}" -eq 0 ] || [ "${#tools[@]}" -eq 0 ]; then
  echo "dependency_rule.sh: services/lib, services/<service> or services/tools is empty" >&2
  exit 2
fi
known=" ${libraries[*]} ${services[*]} ${tools[*]} gateway "

# The folder an include names, for the project's own headers ("geostat/…", "gateway/…").
violations=0
checked=0
check() {  # check FILE ROOM ALLOWED...
  local file=$1 room=$2
  shift 2
  local allowed=" $* "
  checked=$((checked + 1))
  while IFS=: read -r line include; do
    local folder=${include%%/*}
    [[ "$known" == *" $folder "* ]] || continue  # generated, third party or firmware headers
    if [[ "$allowed" != *" $folder "* ]]; then
      echo "$file:$line: includes $include (a $room file may include only: ${*:-none of them})"
      violations=$((violations + 1))
    fi
  done < <(grep -noE '^#include "[a-z_0-9]+/[^"]+"' "$file" | sed -E 's/:#include "/:/; s/"$//')
}
sources() { git ls-files -co --exclude-standard "$1/*.cpp" "$1/*.h" "$1/*.hpp" "$1/*.ino"; }

for lib in "${libraries[@]}"; do
  while IFS= read -r f; do check "$f" "library ($lib)" "${libraries[@]}"; done \
    < <(sources "services/lib/$lib")
done
for service in "${services[@]}"; do
  while IFS= read -r f; do check "$f" "service ($service)" "${libraries[@]}" "$service"; done \
    < <(sources "services/$service")
done
while IFS= read -r f; do check "$f" "service (gateway)" "${libraries[@]}" gateway; done \
  < <(sources gateway)
while IFS= read -r f; do check "$f" firmware; done < <(sources firmware)

verdict dependency_rule.sh "$checked" "$violations" \
  "$violations include(s) against the dependency rule (docs/architecture.md)" \
  "the dependency rule holds in $checked files: libraries (${libraries[*]}) include libraries; services (${services[*]} gateway), libraries and their own folder"
