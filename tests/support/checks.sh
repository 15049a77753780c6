# The frame of the project's shell tests: a scratch folder ($work) removed at exit, fail(),
# which reports a failed check and goes on, and finish, which ends the script with the number
# of failures as its status.
#
#   source "$(dirname "$0")/../support/checks.sh"
#   [ -s "$work/map.csv" ] || fail "no map"
#   finish "krige CLI"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
finish() {
  [ "$failures" -eq 0 ] && echo "$1 checks passed"
  exit "$failures"
}
