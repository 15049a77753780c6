#!/usr/bin/env bash
# `bionic --config FILE` (TOML, a section per command), as `bionic up --config` uses it: a flag
# on the command line wins over the file and the file over the default; `up` hands the file to
# the services it starts, which read their own sections; deploy/bionic.toml parses and names
# every option of up and of the four services; a key that names no option, and a file that is
# not there, are clear errors. `up` runs without the gateway, its services on DDS domain 163
# and this host only.
set -u
bionic="$1"
root="$2"
source "$(dirname "$0")/../support/checks.sh"

cat >"$work/field.toml" <<TOML
[up]
domain = 165
localhost = true
store = "$work/from-file.sqlite"
[kriging]
id = "kriging-from-file"
[planner]
id = "planner-from-file"
agent-timeout = 45
TOML
out="$("$bionic" up --config "$work/field.toml" --no-gateway --duration 2 --domain 163 2>&1)" ||
  fail "up --config: exit $?: $out"
grep -q "on DDS domain 163 (loopback)" <<<"$out" ||
  fail "the command line's --domain 163 did not win over the file's 165, or the file's localhost was lost: $out"
grep -q "store $work/from-file.sqlite" <<<"$out" || fail "the file's store was not used: $out"
grep -q "kriging: kriging-from-file@" <<<"$out" || fail "kriging did not read [kriging]: $out"
grep -q "planner: planner-from-file@" <<<"$out" || fail "planner did not read [planner]: $out"
grep -q "recorder: recorder@" <<<"$out" || fail "the recorder's default id changed: $out"
[ -f "$work/from-file.sqlite" ] || fail "no store at the file's path"

# Without the file, the defaults.
out="$("$bionic" up --no-gateway --duration 1 --domain 163 --localhost --store "$work/flag.sqlite" 2>&1)" ||
  fail "up without --config: exit $?"
grep -q "kriging: kriging@" <<<"$out" || fail "kriging's default id is not kriging: $out"

# The example parses, and names every long option of up and of the services in its section.
example="$root/deploy/bionic.toml"
"$bionic" --config "$example" version >/dev/null 2>&1 || fail "deploy/bionic.toml does not parse: $("$bionic" --config "$example" version 2>&1)"
for command in up gateway kriging planner recorder; do
  section="$(awk -v s="[$command]" '$0 == s {on = 1; next} /^\[/ {on = 0} on' "$example")"
  [ -n "$section" ] || { fail "deploy/bionic.toml has no [$command] section"; continue; }
  # Each option line of --help ("  --port,--https-port INT=8443"): one of its names is a key.
  while read -r names; do
    found=0
    for option in ${names//,/ }; do
      grep -qE "^#? *${option#--} = " <<<"$section" && found=1
    done
    [ "$found" -eq 1 ] || fail "deploy/bionic.toml's [$command] does not name $names"
  done < <("$bionic" "$command" --help | grep -oE '^  (-[a-z],)?--[a-z][a-z0-9,-]*' |
           sed -E 's/^ *(-[a-z],)?//' | grep -vx -- --help)
done

# A typo is an error that names it; so is a file that is not there.
printf '[up]\nhttp-prot = 8080\n' >"$work/typo.toml"
err="$("$bionic" up --config "$work/typo.toml" --no-gateway --duration 1 2>&1)" && fail "a typo was accepted"
grep -q "'up.http-prot' is not an option of 'bionic up'" <<<"$err" || fail "no clear error for a typo: $err"
err="$("$bionic" up --config "$work/nothing.toml" 2>&1)"
[ $? -eq 2 ] || fail "a missing file did not exit 2"
grep -q "File does not exist" <<<"$err" || fail "no clear error for a missing file: $err"
printf '[up]\nhttp-port = "eighty"\n' >"$work/type.toml"
err="$("$bionic" up --config "$work/type.toml" --no-gateway 2>&1)" && fail "a text port was accepted"
grep -q "http-port" <<<"$err" || fail "no clear error for a text port: $err"

finish "config file"
