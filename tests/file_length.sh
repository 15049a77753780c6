#!/usr/bin/env bash
# The 600-line rule of docs/development.md: no source file is longer. A file that grows past
# it holds more than one idea: split it (a class's files by concern, a test's helpers into a
# header beside it).
#   file_length.sh PROJECT_ROOT [LIMIT]
set -euo pipefail
source "$(dirname "$0")/support/tree_check.sh"
cd "$1"
limit=${2:-600}

long=0
checked=0
while IFS= read -r f; do
  checked=$((checked + 1))
  lines=$(wc -l <"$f")
  [ "$lines" -le "$limit" ] && continue
  echo "$f: $lines lines, over $limit: split it"
  long=$((long + 1))
done < <(git ls-files -co --exclude-standard -- '*.cpp' '*.h' '*.js' '*.mjs' '*.sh' '*.py' \
           '*.cmake' 'CMakeLists.txt' '*/CMakeLists.txt' ':!:*/node_modules/*')

verdict file_length.sh "$checked" "$long" "$long file(s) over $limit lines" \
  "every one of $checked source files is at most $limit lines"
