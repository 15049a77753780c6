#!/usr/bin/env bash
# A sharded study through a real Slurm on this machine: starts munged, slurmctld and slurmd
# (as root; own key, socket, ports, state and spool in a temporary folder), submits a small
# study with deploy/slurm/submit-study.sh as an array job plus its afterok report job, waits,
# and checks the merged results equal a single-process run of the same study byte for byte.
# Stops the daemons it started, also on failure. Exit 77 (ctest: skipped) with the reason when
# Slurm cannot be started here; never a silent pass.
#
# BIONIC_SLURM_TEST_DROP_SHARD=K (0-based) deletes shard K's run files after the array job and merges
# again through Slurm, to show the test failing when a shard is missing from the merge.
set -u
bionic="$1"
root="$2"
here="$root/tests/study"
config="$here/small_study.json"
shards=3
skip() { echo "SKIPPED: $*"; exit 77; }
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

[ "$(id -u)" -eq 0 ] || skip "slurmctld and slurmd need root here (run as root)"
for tool in munged mungekey munge unmunge slurmctld slurmd sbatch squeue scontrol sinfo scancel \
  unshare ip timeout; do
  command -v "$tool" >/dev/null ||
    skip "$tool is not installed (deploy/setup-debian.sh installs slurm-wlm, munge, slurm-client)"
done
# The daemons run in a network namespace of their own, so their ports meet nobody else's. Slurm
# binds through getaddrinfo(AI_ADDRCONFIG), which finds nothing with loopback alone: a veth pair
# inside the namespace carries an address of the range reserved for tests (198.18.0.0/15).
if [ -z "${BIONIC_SLURM_TEST_NETNS:-}" ]; then
  BIONIC_SLURM_TEST_NETNS=1 exec unshare --net -- "$0" "$@" ||
    skip "cannot make a network namespace (unshare --net)"
fi
ip link set lo up && ip link add bslurm0 type veth peer name bslurm1 &&
  ip addr add 198.18.17.1/30 dev bslurm0 && ip link set bslurm0 up && ip link set bslurm1 up ||
  skip "cannot set up the namespace's network (ip link add ... type veth)"

work="$(mktemp -d /tmp/bionic-slurm.XXXXXX)"
chmod 755 "$work"  # munged wants every folder on its socket's path searchable by all
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log" "$work/jobs"
chmod 755 "$work/munge"
pids=()
logs() {
  for f in "$work"/log/*.log; do
    [ -f "$f" ] || continue
    echo "---- last lines of $(basename "$f")"
    tail -n 15 "$f"
  done
}
cleanup() {
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ] && [ ${#pids[@]} -ge 2 ]; then
    scancel --quiet --full --state=PENDING,RUNNING "${array_id:-0}" "${report_id:-0}" \
      "${rereport_id:-0}" "${bad_array:-0}" "${bad_report:-0}" 2>/dev/null || true
  fi
  # Newest first: slurmd, slurmctld, munged.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill "${pids[$i]}" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "${pids[$i]}" 2>/dev/null || break; sleep 0.1; done
    kill -9 "${pids[$i]}" 2>/dev/null || true
    wait "${pids[$i]}" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 143' TERM INT
# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local deadline=$((SECONDS + $1)); shift
  while [ "$SECONDS" -lt "$deadline" ]; do
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.2
  done
  return 1
}

# munged with its own key and socket.
mungekey --create --keyfile="$work/munge/munge.key" >/dev/null 2>&1 || skip "mungekey failed"
munged --foreground --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/seed" \
  --log-file="$work/log/munged.log" >/dev/null 2>&1 &
pids+=($!)
munge_ok() { munge -n -S "$work/munge/socket" | unmunge -S "$work/munge/socket"; }
wait_for 10 munge_ok || { logs; skip "munged did not start (its log is above)"; }

port=16817  # slurmctld; slurmd the next (in this namespace alone)
host="$(hostname -s)"
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=bionictest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MinJobAge=600
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=bionic Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -i >/dev/null 2>&1 &
pids+=($!)
ctld_up() { timeout 5 scontrol ping | grep -q "is UP"; }
wait_for 30 ctld_up || { logs; skip "slurmctld did not start (its log is above)"; }
slurmd -D >/dev/null 2>&1 &
pids+=($!)
node_idle() { [ "$(timeout 5 sinfo -h -o %t)" = "idle" ]; }
wait_for 30 node_idle || { logs; sinfo; skip "slurmd did not register an idle node (logs above)"; }
echo "Slurm up: slurmctld on port $port, node $host with $(nproc) CPUs"

# The state of a job, once per array task: COMPLETED, FAILED, PENDING, ...
states() { timeout 10 scontrol -o show job "$1" | grep -o 'JobState=[A-Z_]*' | sed 's/JobState=//'; }
# Waits (at most $1 seconds) until every task of the jobs given has ended.
wait_jobs() {
  local deadline=$((SECONDS + $1)); shift
  while [ "$SECONDS" -lt "$deadline" ]; do
    local all="" id
    for id in "$@"; do all+="$(states "$id" || echo UNKNOWN) "; done
    grep -Eq 'PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED|REQUEUED|RESIZING|UNKNOWN|^ *$' \
      <<<"$all" || return 0
    sleep 0.5
  done
  timeout 10 squeue
  return 1
}

cd "$work/jobs"
study_out="$work/study/sharded"
submitted="$("$root/deploy/slurm/submit-study.sh" --shards "$shards" --cpus 1 --bionic "$bionic" \
  --sbatch "--output=$work/log/%x-%A_%a.log" -- --config "$config" --out "$study_out")" ||
  { logs; fail "submit-study.sh failed"; exit 1; }
array_id="$(sed -n 's/^array=\([0-9]*\) .*/\1/p' <<<"$submitted")"
report_id="$(sed -n 's/.* report=\([0-9]*\)$/\1/p' <<<"$submitted")"
[ -n "$array_id" ] && [ -n "$report_id" ] || { fail "submit-study.sh printed '$submitted'"; exit 1; }
echo "submitted: array job $array_id ($shards tasks), report job $report_id"
wait_jobs 240 "$array_id" "$report_id" || { logs; fail "the jobs did not finish in 240 s"; exit 1; }
array_states="$(states "$array_id" | sort | uniq -c | xargs)"
[ "$array_states" = "$shards COMPLETED" ] || fail "array tasks ended as: $array_states"
[ "$(states "$report_id")" = "COMPLETED" ] || fail "report job ended as $(states "$report_id")"
for i in $(seq 0 $((shards - 1))); do
  grep -q "shard $i/$shards done" "$work/log/bionic-study-${array_id}_$i.log" 2>/dev/null ||
    fail "shard $i/$shards's log does not say it is done"
done
ran="$(cat "$work"/log/bionic-study-"${array_id}"_*.log |
  awk '/^bionic study: [0-9]+ runs in/ { n += $3 } END { print n + 0 }')"
[ "$ran" = "24" ] || fail "the shards made ${ran:-no} runs, want 24 (8 configurations × 3 maps)"

if [ -n "${BIONIC_SLURM_TEST_DROP_SHARD:-}" ]; then
  k="$BIONIC_SLURM_TEST_DROP_SHARD"
  echo "dropping shard $k/$shards's runs and merging again through Slurm"
  "$bionic" study --config "$config" --out "$work/probe" --shard "$k/$shards" >/dev/null 2>&1
  (cd "$work/probe/runs" && find . -name 'map_*.csv') | while read -r f; do rm -f "$study_out/runs/$f"; done
  rereport_id="$(sbatch --parsable --dependency="afterok:$array_id" --kill-on-invalid-dep=yes \
    --export="ALL,BIONIC=$bionic" --output="$work/log/rereport.log" \
    "$root/deploy/slurm/study-report.sbatch" --config "$config" --out "$study_out")"
  wait_jobs 120 "$rereport_id" || fail "the second report job did not finish"
  [ "$(states "$rereport_id")" = "COMPLETED" ] ||
    fail "report job without shard $k ended as $(states "$rereport_id"): $(tail -n 2 "$work/log/rereport.log")"
fi

# A shard that fails (array task 2 of a 2-shard study is refused by study-array.sbatch): the
# report job's afterok dependency can never be met, and --kill-on-invalid-dep ends it.
bad_array="$(sbatch --parsable --array=0-2 --export="ALL,BIONIC_SHARDS=2,BIONIC=$bionic" \
  --output="$work/log/bad-%a.log" "$root/deploy/slurm/study-array.sbatch" --config "$config" \
  --out "$work/study/bad")"
bad_report="$(sbatch --parsable --dependency="afterok:$bad_array" --kill-on-invalid-dep=yes \
  --export="ALL,BIONIC=$bionic" --output="$work/log/bad-report.log" \
  "$root/deploy/slurm/study-report.sbatch" --config "$config" --out "$work/study/bad")"
wait_jobs 120 "$bad_array" "$bad_report" || fail "the failing array job did not end"
grep -q "outside 0-1" "$work/log/bad-2.log" 2>/dev/null || fail "task 2 of 2 shards was not refused"
[ "$(states "$bad_report")" = "CANCELLED" ] ||
  fail "the report after a failed shard ended as $(states "$bad_report"), want CANCELLED"

"$bionic" study --config "$config" --out "$work/study/one" --jobs 2 >"$work/log/one.log" 2>&1 ||
  fail "the single-process study failed"
"$here/same_results.sh" "$work/study/one" "$study_out" || fail "the merge differs from one process"
[ -s "$study_out/table1.csv" ] && [ -s "$study_out/factorial.csv" ] ||
  fail "the report job wrote no table1.csv / factorial.csv"

[ "$failures" -eq 0 ] || logs
[ "$failures" -eq 0 ] && echo "Slurm array study checks passed"
exit "$failures"
