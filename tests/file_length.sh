#!/usr/bin/env bash
# The 600-line rule of docs/architecture.md: no source file is longer unless it says why in its
# first 15 lines, in a comment that starts "Long file:" (a reason a reader can check, such as
# "one algorithm whose incremental update must stay beside its full solve").
#   file_length.sh PROJECT_ROOT [LIMIT]
set -euo pipefail
cd "$1"
limit=${2:-600}

long=0
checked=0
while IFS= read -r f; do
  checked=$((checked + 1))
  lines=$(wc -l <"$f")
  [ "$lines" -le "$limit" ] && continue
  if head -n 15 "$f" | grep -qE '^\s*(//|#|\*|/\*) ?Long file: .{20,}'; then
    continue
  fi
  echo "$f: $lines lines, over $limit, and its first lines give no reason (\"// Long file: why\")"
  long=$((long + 1))
done < <(git ls-files -co --exclude-standard -- '*.cpp' '*.h' '*.js' '*.mjs' '*.sh' '*.py' \
           '*.cmake' 'CMakeLists.txt' '*/CMakeLists.txt' ':!:*/node_modules/*')

if [ "$checked" -lt 50 ]; then
  echo "file_length.sh: only $checked files found; is this the project root?" >&2
  exit 2
fi
if [ "$long" -gt 0 ]; then
  echo "$long file(s) over $limit lines without a reason at the top"
  exit 1
fi
echo "every one of $checked source files is at most $limit lines or says why at its top"
