#!/usr/bin/env bash
# The dependency rule of docs/architecture.md, checked on the sources: a library includes only
# libraries; a service (a process: kriging, planner, recorder, simagent, the gateway) includes
# libraries and its own folder; tools (cli, launcher, bench) may include anything. Each
# violation is printed with its file and line; the test fails if there is one.
#   dependency_rule.sh PROJECT_ROOT
set -euo pipefail
cd "$1"

libraries=(core dds geostat fields planning metrics session store study analysis)
services=(kriging planner recorder simagent)
tools=(cli launcher bench)

# The folder an include names, for the project's own headers ("geostat/…", "gateway/…").
violations=0
check() {  # check FILE OWN_FOLDER ALLOWED...
  local file=$1 own=$2
  shift 2
  local allowed=" $* $own "
  while IFS=: read -r line include; do
    local folder=${include%%/*}
    case " ${libraries[*]} ${services[*]} ${tools[*]} gateway " in
      *" $folder "*) ;;
      *) continue ;;  # generated, third party or firmware headers
    esac
    if [[ "$allowed" != *" $folder "* ]]; then
      echo "$file:$line: includes $include (a ${own} file may include only: $*)"
      violations=$((violations + 1))
    fi
  done < <(grep -noE '^#include "[a-z_]+/[^"]+"' "$file" | sed -E 's/:#include "/:/; s/"$//')
}

for lib in "${libraries[@]}"; do
  while IFS= read -r f; do check "$f" "$lib" "${libraries[@]}"; done \
    < <(git ls-files -co --exclude-standard "services/$lib/*.cpp" "services/$lib/*.h")
done
for service in "${services[@]}"; do
  while IFS= read -r f; do check "$f" "$service" "${libraries[@]}"; done \
    < <(git ls-files -co --exclude-standard "services/$service/*.cpp" "services/$service/*.h")
done
while IFS= read -r f; do check "$f" gateway "${libraries[@]}"; done \
  < <(git ls-files -co --exclude-standard 'gateway/*.cpp' 'gateway/*.h')

if [ "$violations" -gt 0 ]; then
  echo "$violations include(s) against the dependency rule (docs/architecture.md)"
  exit 1
fi
echo "the dependency rule holds: libraries include libraries; services, libraries and their own folder"
