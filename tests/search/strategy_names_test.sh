#!/usr/bin/env bash
# A strategy is named in the file under services/lib/search/strategies/ that registers it and
# nowhere else in the code: the study, the services, the gateway, the web app and the deployment take the
# names from the registry (search/strategy.h). The exceptions below say why they name one.
# Comments, tests and documentation may name any strategy.
#   strategy_names_test.sh PROJECT_ROOT
set -euo pipefail
cd "$1"

# file|names it may name|why
allowed=(
  "services/lib/search/strategy.h|sbs|the default strategy"
  "services/lib/study/paper_strategies.h|sbs ptp spiral|the strategies the paper compares"
  "services/lib/dds/strategy_field.cpp|sbs ptp spiral wander|messages stored with the legacy enum"
  "services/lib/study/study_config.cpp|spiral|the study switch \"spiral\" (inscribed or square)"
  "services/tools/cli/study_command.cpp|sbs|--ptp-goal sbs: PtP's goal rule named after SBS"
  "webapp/lib/dashboard-strategies.js|external|the API's flag of that name, not the strategy"
)
may_name() {  # may_name FILE NAME
  local entry file names
  for entry in "${allowed[@]}"; do
    IFS='|' read -r file names _ <<<"$entry"
    [ "$file" = "$1" ] && [[ " $names " == *" $2 "* ]] && return 0
  done
  return 1
}

mapfile -t strategy_files < <(git ls-files -co --exclude-standard 'services/lib/search/strategies/*.cpp' |
  xargs grep -l '^const StrategyInfo k')
if [ "${#strategy_files[@]}" -lt 2 ]; then
  echo "strategy_names_test.sh: no strategies found; is this the project root?" >&2
  exit 2
fi
mapfile -t code < <(git ls-files -co --exclude-standard | grep -vE \
  '^(tests|docs)/|^webapp/(test|node_modules)/|\.md$' |
  grep -E '\.(cpp|h|hpp|idl|proto|js|mjs|html|css|sh|py|json|yml|yaml|cmake|txt|ino)$|^deploy/')

violations=0
for f in "${strategy_files[@]}"; do
  name=$(sed -nE 's/^ *\.name = "([^"]+)",$/\1/p' "$f")
  if [ -z "$name" ]; then
    echo "$f: no '.name = \"…\",' line"
    violations=$((violations + 1))
    continue
  fi
  while IFS=: read -r file line text; do
    [ "$file" = "$f" ] && continue
    [[ "$text" =~ ^[[:space:]]*(//|#|\*) ]] && continue
    may_name "$file" "$name" && continue
    echo "$file:$line: names strategy '$name' (only $f may)"
    violations=$((violations + 1))
  done < <(grep -nE "[\"']${name}[\"']" "${code[@]}" 2>/dev/null || true)
done
if [ "$violations" -gt 0 ]; then
  echo "$violations place(s) name a strategy outside its file (services/lib/search/strategy.h)"
  exit 1
fi
echo "each of ${#strategy_files[@]} strategies is named only in its own file"
