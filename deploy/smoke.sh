#!/usr/bin/env bash
# Proves deploy/docker-compose.yml on this machine, which has podman but no Docker engine and no
# image registry: builds the image from a fresh clone, brings the stack up with docker-compose
# talking to podman's Docker-compatible API, runs simulated agents and a phone's HTTP calls
# against it, backs the store up, crashes services, scales kriging to two shards, moves every
# service behind a Discovery Server, restores the backup, then tears everything down. The
# checks are listed in docs/deploy.md ("The smoke test").
#
#   deploy/smoke.sh                  build from a clone of the committed HEAD (what CI sees)
#   deploy/smoke.sh --deploy-edits   the same clone with the working tree's deploy/ folder, to
#                                    try changes to the deployment against committed code
#   deploy/smoke.sh --worktree       the working tree's files (tracked and untracked, less what
#                                    .gitignore excludes), to try any change before a commit
#
# All traffic stays on this host: host networking, DDS on loopback (BIONIC_DDS_LOCALHOST=1) in
# a private domain, the gateway on ports of its own. Needs root; installs podman, runc,
# docker-compose and debootstrap when missing. The Debian base is cached under /var/tmp and
# podman keeps the image's layers, so a rerun of unchanged sources builds nothing.
#
# Environment: BIONIC_SMOKE_DOMAIN (77), BIONIC_SMOKE_HTTP_PORT (18080),
# BIONIC_SMOKE_HTTPS_PORT (18443), BIONIC_BASE_CACHE (/var/tmp/bionic-deploy).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(dirname "$here")"
source_mode=head
case "${1:-}" in
  "") ;;
  --deploy-edits) source_mode=deploy-edits ;;
  --worktree) source_mode=worktree ;;
  *) echo "usage: $0 [--deploy-edits | --worktree]" >&2; exit 2 ;;
esac

domain="${BIONIC_SMOKE_DOMAIN:-77}"
http_port="${BIONIC_SMOKE_HTTP_PORT:-18080}"
https_port="${BIONIC_SMOKE_HTTPS_PORT:-18443}"
project=bionic-smoke
image=localhost/bionic-swarm:smoke
gateway="http://127.0.0.1:$http_port"
start=$SECONDS

say() { printf '[smoke %4ds] %s\n' "$((SECONDS - start))" "$*"; }
fail() {
  say "FAILED: $*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || { echo "smoke: run as root (podman runs the containers as root)" >&2; exit 1; }
needed=()
for tool in podman:podman runc:runc docker-compose:docker-compose debootstrap:debootstrap \
  curl:curl sqlite3:sqlite3 openssl:openssl git:git python3:python3 fastdds:fastdds-tools; do
  command -v "${tool%%:*}" >/dev/null || needed+=("${tool#*:}")
done
if [ "${#needed[@]}" -gt 0 ]; then
  say "installing ${needed[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${needed[@]}" >/dev/null
fi

work="$(mktemp -d /tmp/bionic-smoke.XXXXXX)"
service_pid=""
health_pid=""
compose() {
  docker-compose --project-name "$project" --file "$work/src/deploy/docker-compose.yml" \
    --profile sim --profile scale --profile discovery-server "$@"
}
cleanup() {
  local rc=$?
  set +e
  trap - EXIT INT TERM
  if [ -S "$work/podman.sock" ] && [ -f "$work/src/deploy/docker-compose.yml" ]; then
    if [ "$rc" -ne 0 ]; then
      say "logs of the failed run:"
      compose logs --no-color --tail 30 2>&1 | sed 's/^/    /'
    fi
    compose down --volumes --remove-orphans --timeout 10 >/dev/null 2>&1
  fi
  # One-off `run` containers and anything a killed run left behind.
  podman ps -aq --filter "label=com.docker.compose.project=$project" | xargs -r podman rm -f >/dev/null 2>&1
  podman volume ls -q --filter "label=com.docker.compose.project=$project" | xargs -r podman volume rm -f >/dev/null 2>&1
  [ -z "$health_pid" ] || kill "$health_pid" 2>/dev/null
  [ -z "$service_pid" ] || kill "$service_pid" 2>/dev/null
  wait 2>/dev/null
  # Shared-memory segments of DDS processes killed in the crash tests; `fastdds shm clean`
  # removes only segments nobody holds, so other DDS programs on this host are untouched.
  fastdds shm clean >/dev/null 2>&1
  rm -rf "$work"
  if [ "$rc" -eq 0 ]; then
    say "passed in $((SECONDS - start)) s"
  else
    say "failed after $((SECONDS - start)) s" >&2
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# podman here: runc, as crun is not installed; and no default ulimits, since podman's raising of
# the open-file limit is refused by this kernel (runc: "error setting rlimit type 7: operation
# not permitted"). A private file leaves the machine's own podman configuration alone.
cat >"$work/containers.conf" <<'EOF'
[containers]
default_ulimits = []

[engine]
runtime = "runc"
EOF
export CONTAINERS_CONF="$work/containers.conf"

# --- the source, the base and the image -----------------------------------------------------
# Files of the working tree that git would commit (tracked or untracked, not ignored) under $1.
worktree_files() {
  (cd "$repo" && git ls-files -z --cached --others --exclude-standard -- "$1" |
    while IFS= read -r -d '' f; do [ -e "$f" ] && printf '%s\0' "$f"; done |
    tar --null -T - -cf -)
}
if [ "$source_mode" != worktree ]; then
  git clone -q --no-hardlinks "$repo" "$work/src"
  say "source: clone of $(git -C "$work/src" log -1 --format='%h %s' | cut -c1-70)"
  if [ "$source_mode" = deploy-edits ]; then
    rm -rf "$work/src/deploy"
    worktree_files deploy | tar -C "$work/src" -xf -
    say "source: with the working tree's deploy/"
  fi
else
  mkdir "$work/src"
  worktree_files . | tar -C "$work/src" -xf -
  say "source: working tree of $repo"
fi
[ -f "$work/src/deploy/Dockerfile" ] || fail "the source has no deploy/Dockerfile"

base="$("$here/debian-base.sh")"
say "building $image (the first build installs the toolchain and compiles everything)"
build_start=$SECONDS
build_args=(--network host --build-arg "BASE_IMAGE=$base")
if ! podman build "${build_args[@]}" -f "$work/src/deploy/Dockerfile" -t "$image" "$work/src" \
  >"$work/build.log" 2>&1; then
  tail -40 "$work/build.log" >&2
  fail "podman build"
fi
say "image built in $((SECONDS - build_start)) s: $(podman image inspect --format '{{.Size}}' "$image" |
  awk '{printf "%.0f MB", $1 / 1e6}')"

# --- docker-compose against podman -----------------------------------------------------------
podman system service --time=0 "unix://$work/podman.sock" >"$work/podman-service.log" 2>&1 &
service_pid=$!
for _ in $(seq 50); do [ -S "$work/podman.sock" ] && break; sleep 0.1; done
[ -S "$work/podman.sock" ] || fail "podman system service did not open its socket"
export DOCKER_HOST="unix://$work/podman.sock"
export BIONIC_IMAGE="$image" BIONIC_DOMAIN_ID="$domain" BIONIC_DDS_LOCALHOST=1 \
  BIONIC_HTTP_PORT="$http_port" BIONIC_HTTPS_PORT="$https_port"
unset BIONIC_KRIGING_SHARD BIONIC_KRIGING_SHARD_1 BIONIC_DDS_PROFILES ROS_DISCOVERY_SERVER BIONIC_DISCOVERY_ADDRESS \
  BIONIC_DISCOVERY_PORT BIONIC_SIM_SESSION

# Docker runs health checks itself; podman leaves that to systemd timers, which this machine
# lacks. This loop stands in for them, so `depends_on: service_healthy` and the health states
# below mean what they mean under Docker.
(
  while :; do
    for c in $(podman ps -q --filter "label=com.docker.compose.project=$project" 2>/dev/null); do
      podman healthcheck run "$c" >/dev/null 2>&1 || true
    done
    sleep 2
  done
) &
health_pid=$!

compose down --volumes --remove-orphans --timeout 5 >/dev/null 2>&1 || true
say "up: gateway, recorder, kriging, planner (DDS domain $domain on loopback, HTTP :$http_port)"
compose up -d --no-build gateway recorder kriging planner >"$work/up.log" 2>&1 ||
  { cat "$work/up.log" >&2; fail "compose up"; }

container() { podman ps -q --filter "label=com.docker.compose.project=$project" \
  --filter "label=com.docker.compose.service=$1" | head -1; }
health() { podman inspect --format '{{.State.Health.Status}}' "$(container "$1")" 2>/dev/null || true; }
# wait_for SECONDS DESCRIPTION COMMAND...: polls COMMAND once a second.
wait_for() {
  local timeout="$1" what="$2"
  shift 2
  local deadline=$((SECONDS + timeout))
  until "$@"; do
    [ "$SECONDS" -lt "$deadline" ] || fail "$what (waited $timeout s)"
    sleep 1
  done
}
sql() { compose exec -T recorder sqlite3 -readonly -cmd '.timeout 5000' /data/store.sqlite "$1"; }
# json PATH: a field of the JSON on standard input ("a.b.0.c"); empty when absent, as proto3
# JSON leaves out fields at their default.
json() { python3 -c 'import json, sys
d = json.load(sys.stdin)
for k in sys.argv[1].split("."):
    d = (d[int(k)] if int(k) < len(d) else "") if isinstance(d, list) else d.get(k, "")
print(d)' "$1"; }
api() { curl -sS --max-time 10 --fail-with-body -H 'Content-Type: application/json' "$@"; }
# As the laptop: with the key the gateway keeps in its volume (read once it is healthy).
laptop() { api -H "Authorization: Bearer $laptop_key" "$@"; }

healthy() { [ "$(health "$1")" = healthy ]; }
wait_for 90 "the recorder became healthy" healthy recorder
wait_for 90 "the gateway became healthy" healthy gateway
wait_for 90 "kriging became healthy (bionic status heard its heartbeat)" healthy kriging
wait_for 90 "the planner became healthy" healthy planner
system_ok() { [ "$(curl -fsS --max-time 3 "$gateway/healthz" | json status)" = ok ]; }
wait_for 30 "the gateway heard kriging, planner and recorder (/healthz status ok)" system_ok
laptop_key="$(compose exec -T gateway cat /data/gateway/laptop.key)"
[ -n "$laptop_key" ] || fail "the gateway wrote no laptop key"
say "healthy: recorder, gateway, kriging, planner; /healthz: $(curl -fsS "$gateway/healthz" | cut -c1-90)…"

# The phones' side: HTTPS with the certificate /healthz names, and the pages of the web app.
fingerprint() {
  openssl s_client -connect "127.0.0.1:$https_port" </dev/null 2>/dev/null |
    openssl x509 -noout -fingerprint -sha256 | sed 's/.*=//'
}
certificate="$(curl -fsS "$gateway/healthz" | json certificateSha256)"
[ -n "$certificate" ] && [ "$(fingerprint)" = "$certificate" ] ||
  fail "the HTTPS listener on :$https_port does not present the certificate /healthz names"
curl -fsSk --max-time 5 -o /dev/null "https://127.0.0.1:$https_port/healthz" || fail "GET /healthz over HTTPS"
if [ -f "$work/src/webapp/app/index.html" ]; then
  curl -fsSk --max-time 5 "https://127.0.0.1:$https_port/app/" | cmp -s - "$work/src/webapp/app/index.html" ||
    fail "GET /app/ over HTTPS is not webapp/app/index.html"
  pages="the phone page /app/ served from the image's web app"
else
  pages="no web app in this source to serve"
fi
say "https: certificate ${certificate:0:23}… presented on :$https_port; $pages"

# --- simulated agents in a session made through the gateway (the compose `sim` profile) ------
export BIONIC_SIM_AGENTS=4 BIONIC_SIM_TIME_SCALE=20
compose up -d --no-build sim >>"$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "compose up sim"; }
sim_session() { compose logs --no-color sim 2>/dev/null | sed -n 's/.*created session \([^ ]*\) .*/\1/p' | head -1; }
has_sim_session() { [ -n "$(sim_session)" ]; }
wait_for 60 "the sim service created a session" has_sim_session
session="$(sim_session)"
say "sim: 4 agents in session $session"
count() { sql "SELECT count(*) FROM $1 WHERE session_id = '$2';"; }
at_least() { [ "$(count "$1" "$2")" -ge "$3" ]; }
wait_for 120 "60 readings of $session in the store" at_least readings "$session" 60
wait_for 60 "5 map versions of $session in the store" at_least map_versions "$session" 5
agents_with_goals() { sql "SELECT count(DISTINCT agent_id) FROM goals WHERE session_id = '$session';"; }
four_goals() { [ "$(agents_with_goals)" -ge 4 ]; }
wait_for 60 "goals for the 4 agents in the store" four_goals
exported="$(compose exec -T recorder bionic export --session "$session" --store /data/store.sqlite | wc -l)"
[ "$exported" -gt 60 ] || fail "bionic export in the recorder gave $exported lines"
map="$(laptop "$gateway/api/v1/sessions/$session/map")" || fail "GET map: $map"
say "stored: $(count readings "$session") readings, $(count map_versions "$session") maps," \
  "goals for $(agents_with_goals) agents; export $exported lines; gateway map $(
  json version <<<"$map") ($(json measurementCount <<<"$map") readings)"

# --- a phone's calls: join, state, readings over HTTP; the goal and the map come back --------
created="$(laptop -X POST --data '{"name": "smoke phone",
  "grid": {"originLatDeg": 40.7643, "originLonDeg": -74.1712, "cellSizeM": 10,
           "widthCells": 20, "heightCells": 20}}' "$gateway/api/v1/sessions")" ||
  fail "POST /api/v1/sessions: $created"
phone_session="$(json session.sessionId <<<"$created")"
join_token="$(json joinToken <<<"$created")"
joined="$(api -X POST -H "Authorization: Bearer $join_token" --data '{"displayName": "Smoke"}' \
  "$gateway/api/v1/sessions/$phone_session/agents")" || fail "POST agents: $joined"
agent="$(json agentId <<<"$joined")"
agent_token="$(json agentToken <<<"$joined")"
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
post_state() {
  api -X POST -H "Authorization: Bearer $agent_token" "$gateway/api/v1/sessions/$phone_session/agents/$agent/state" \
    --data "{\"fix\": {\"latDeg\": $1, \"lonDeg\": $2, \"accuracyM\": 4}, \"stampUnixMs\": \"$(now_ms)\"}" >/dev/null
}
post_state 40.76475 -74.17061 || fail "POST state"
# Five readings inside the 200 m × 200 m field, a few tens of metres apart.
i=0
for point in "40.76475 -74.17061 0.21" "40.76502 -74.17025 0.25" "40.76448 -74.17002 0.31" \
  "40.76521 -74.17090 0.18" "40.76460 -74.17100 0.27"; do
  read -r lat lon value <<<"$point"
  i=$((i + 1))
  answer="$(api -X POST -H "Authorization: Bearer $agent_token" \
    "$gateway/api/v1/sessions/$phone_session/measurements" --data "{\"readingId\": \"smoke-$i\",
    \"takenUnixMs\": \"$(now_ms)\", \"fix\": {\"latDeg\": $lat, \"lonDeg\": $lon, \"accuracyM\": 4},
    \"value\": $value, \"source\": \"manual\"}")" || fail "POST measurement $i: $answer"
  [ "$(json accepted <<<"$answer")" = True ] || fail "measurement $i not accepted: $answer"
done
has_goal() { curl -fsS --max-time 3 -H "Authorization: Bearer $agent_token" \
  "$gateway/api/v1/sessions/$phone_session/agents/$agent/goal" >"$work/goal.json" 2>/dev/null; }
wait_for 30 "a goal for the phone agent $agent" has_goal
has_map() { curl -fsS --max-time 3 -H "Authorization: Bearer $join_token" \
  "$gateway/api/v1/sessions/$phone_session/map" >"$work/map.json" 2>/dev/null &&
  [ "$(json measurementCount <"$work/map.json")" -ge 5 ]; }
wait_for 30 "a map of the phone's 5 readings" has_map
at_least readings "$phone_session" 5 || fail "the phone's readings are not in the store"
say "phone: session $phone_session, agent $agent: 5 readings stored, goal → waypoint" \
  "($(json waypoint.col <"$work/goal.json"), $(json waypoint.row <"$work/goal.json")), map v$(json version <"$work/map.json")"

# --- a backup of the running store, as docs/deploy.md says to take one -----------------------
compose exec -T recorder sh -c 'sqlite3 /data/store.sqlite ".backup /tmp/backup.sqlite" &&
  cat /tmp/backup.sqlite && rm /tmp/backup.sqlite' >"$work/backup.sqlite" || fail "backup of the running store"
[ "$(sqlite3 "$work/backup.sqlite" 'PRAGMA integrity_check;')" = ok ] || fail "the backup fails integrity_check"
backup_sim_readings="$(sqlite3 "$work/backup.sqlite" "SELECT count(*) FROM readings WHERE session_id = '$session';")"
[ "$(sqlite3 "$work/backup.sqlite" "SELECT count(*) FROM readings WHERE session_id = '$phone_session';")" = 5 ] ||
  fail "the backup lacks the phone's 5 readings"
say "backup: $(du -k "$work/backup.sqlite" | cut -f1) KiB while running, integrity ok, $backup_sim_readings + 5 readings"

# --- crashes: the restart policy brings services back and the loop goes on -------------------
crash() {
  local id pid
  id="$(container "$1")"
  pid="$(podman inspect --format '{{.State.Pid}}' "$id")"
  kill -KILL "$pid"
  running_again() {
    local now
    now="$(podman inspect --format '{{.State.Running}} {{.State.Pid}}' "$id")"
    [ "${now% *}" = true ] && [ "${now#* }" != "$pid" ] && [ "${now#* }" != 0 ]
  }
  wait_for 60 "$1 restarted after kill -9" running_again
}
maps_before="$(count map_versions "$session")"
readings_before="$(count readings "$session")"
crash kriging
crash recorder
wait_for 90 "the recorder healthy again" healthy recorder
wait_for 90 "kriging healthy again" healthy kriging
more_readings() { at_least readings "$session" $((readings_before + 20)); }
more_maps() { at_least map_versions "$session" $((maps_before + 3)); }
wait_for 90 "readings stored again after the crashes" more_readings
wait_for 90 "maps made again after the crashes" more_maps
say "crashes: kriging and recorder killed and restarted; store now $(count readings "$session") readings," \
  "$(count map_versions "$session") maps"

# --- two kriging shards (the compose `scale` profile) ----------------------------------------
compose stop sim >/dev/null 2>&1
# Static shards here (the rendezvous sharing and takeover are proven by tests/services/
# multi_host_test.cpp, across network namespaces).
export BIONIC_KRIGING_SHARD=0/2 BIONIC_KRIGING_SHARD_1=1/2
compose up -d --no-build kriging kriging-1 >>"$work/up.log" 2>&1 ||
  { cat "$work/up.log" >&2; fail "compose up kriging-1"; }
# The shard of a session is FNV-1a of its id modulo the count (session::ShardOf).
shard_of() { python3 -c 'import sys
h = 2166136261
for c in sys.argv[1].encode(): h = ((h ^ c) * 16777619) % 2**32
print(h % int(sys.argv[2]))' "$1" 2; }
declare -A by_shard=()
for _ in $(seq 16); do
  [ -n "${by_shard[0]:-}" ] && [ -n "${by_shard[1]:-}" ] && break
  made="$(laptop -X POST --data '{"name": "smoke shard", "grid": {"originLatDeg": 40.7643,
    "originLonDeg": -74.1712, "cellSizeM": 10, "widthCells": 15, "heightCells": 15}}' \
    "$gateway/api/v1/sessions")" || fail "POST /api/v1/sessions: $made"
  s="$(json session.sessionId <<<"$made")"
  by_shard[$(shard_of "$s")]="${by_shard[$(shard_of "$s")]:-$s}"
done
[ -n "${by_shard[0]:-}" ] && [ -n "${by_shard[1]:-}" ] || fail "16 sessions all hashed to one shard"
for k in 0 1; do
  compose run -d --no-deps \
    -e BIONIC_SIM_SESSION="${by_shard[$k]}" -e BIONIC_SIM_AGENTS=2 sim >/dev/null 2>&1 ||
    fail "compose run sim for ${by_shard[$k]}"
done
for k in 0 1; do
  wait_for 120 "maps of ${by_shard[$k]} (shard $k)" at_least map_versions "${by_shard[$k]}" 3
  producers="$(sql "SELECT group_concat(DISTINCT producer) FROM map_versions WHERE session_id = '${by_shard[$k]}';")"
  [ "$producers" = "kriging-$k" ] || fail "session ${by_shard[$k]} (shard $k) was kriged by '$producers'"
done
say "shards: ${by_shard[0]} kriged only by kriging-0, ${by_shard[1]} only by kriging-1"

# --- past one machine: every service a client of a Discovery Server (on loopback here) -------
compose stop sim >/dev/null 2>&1
podman ps -aq --filter "label=com.docker.compose.project=$project" --filter "label=com.docker.compose.oneoff=True" |
  xargs -r podman rm -f >/dev/null 2>&1
discovery_port="$((http_port + 3731))"
export BIONIC_DISCOVERY_ADDRESS=127.0.0.1 BIONIC_DISCOVERY_PORT="$discovery_port"
compose up -d --no-build discovery >>"$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "compose up discovery"; }
export ROS_DISCOVERY_SERVER="127.0.0.1:$discovery_port"
compose up -d --no-build gateway recorder kriging kriging-1 planner >>"$work/up.log" 2>&1 ||
  { cat "$work/up.log" >&2; fail "compose up with ROS_DISCOVERY_SERVER"; }
wait_for 90 "the recorder healthy as a Discovery Server client" healthy recorder
wait_for 90 "the gateway healthy as a Discovery Server client" healthy gateway
[ "$(fingerprint)" = "$certificate" ] || fail "the recreated gateway made a new certificate"
wait_for 30 "the gateway heard every service through the Discovery Server" system_ok
# The recorder was recreated: the sessions it republished at start are still there.
at_least readings "$session" "$readings_before" || fail "readings of $session lost across the recreation"
export BIONIC_SIM_AGENTS=3
compose up -d --no-build --force-recreate sim >>"$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "compose up sim"; }
wait_for 60 "the sim service created a session through the Discovery Server setup" has_sim_session
ds_session="$(sim_session)"
wait_for 120 "30 readings of $ds_session in the store" at_least readings "$ds_session" 30
wait_for 60 "3 map versions of $ds_session" at_least map_versions "$ds_session" 3
ds_goals() { [ "$(sql "SELECT count(DISTINCT agent_id) FROM goals WHERE session_id = '$ds_session';")" -ge 3 ]; }
wait_for 60 "goals for the 3 agents of $ds_session" ds_goals
say "discovery server: services as clients of 127.0.0.1:$discovery_port; session $ds_session:" \
  "$(count readings "$ds_session") readings, $(count map_versions "$ds_session") maps"

# --- restore the backup: stop, replace the store, start; the recorder republishes it ---------
compose stop --timeout 15 >/dev/null 2>&1
compose run --rm --no-deps -T --entrypoint sh recorder -c 'cat >/data/store.sqlite.restore &&
  rm -f /data/store.sqlite-wal /data/store.sqlite-shm && mv /data/store.sqlite.restore /data/store.sqlite' \
  <"$work/backup.sqlite" 2>>"$work/up.log" || fail "restoring the backup into the store volume"
restarted_at="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
compose up -d --no-build discovery gateway recorder kriging kriging-1 planner >>"$work/up.log" 2>&1 ||
  { cat "$work/up.log" >&2; fail "compose up after the restore"; }
wait_for 90 "the recorder healthy after the restore" healthy recorder
wait_for 30 "the gateway heard every service after the restore" system_ok
[ "$(count readings "$session")" = "$backup_sim_readings" ] || fail "the store is not the backup's"
[ "$(count readings "$ds_session")" = 0 ] || fail "a session newer than the backup survived the restore"
republished() { podman logs --since "$restarted_at" "$(container recorder)" 2>&1 |
  grep -q "republished session $phone_session: 5 readings"; }
wait_for 30 "the recorder republished the restored session $phone_session" republished
say "restore: the store is the backup again ($backup_sim_readings + 5 readings), republished at start"
