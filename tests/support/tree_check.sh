# The verdict of a check over the project's source files (dependency_rule.sh, file_length.sh):
# status 2 when it read too few files to be at the project root, 1 when any file failed.
#
#   source "$(dirname "$0")/support/tree_check.sh"
#   verdict "file_length.sh" "$checked" "$long" "$long file(s) over $limit lines" \
#     "every one of $checked source files is at most $limit lines"
verdict() {
  local script=$1 checked=$2 failed=$3 failure=$4 success=$5
  if [ "$checked" -lt 50 ]; then
    echo "$script: only $checked files found; is this the project root?" >&2
    exit 2
  fi
  if [ "$failed" -gt 0 ]; then
    echo "$failure"
    exit 1
  fi
  echo "$success"
}
