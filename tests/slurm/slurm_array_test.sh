#!/usr/bin/env bash
# Starts a single-node Slurm cluster on localhost, entirely inside a temporary
# folder (munged with a generated key and its own socket, slurmctld and slurmd
# with a generated slurm.conf on a free port pair; clients reach it through
# SLURM_CONF), submits SUITE with tools/slurm/submit.sh as a 2-task job array
# plus the dependent summarize job, waits (bounded) for the summarize job to
# end, and compares its summary with a local unsharded `thermo suite` run,
# timings aside. The daemons are stopped and the folder removed on every exit.
# Exit 0 pass, 1 fail, 77 skip (slurm-wlm or munge missing and not installable).
# Usage: slurm_array_test.sh THERMO SOURCE_DIR SUITE [TIMEOUT_S]
set -uo pipefail
thermo=$1 source_dir=$2 suite=$3 timeout_s=${4:-600}
start=$SECONDS

need() {
  for c in munged mungekey slurmctld slurmd sbatch scontrol; do
    command -v "$c" >/dev/null 2>&1 || return 1
  done
}
if ! need; then
  if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
    echo "slurm test: installing slurm-wlm munge" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge \
      >/dev/null 2>&1 || { apt-get update -qq >/dev/null 2>&1 &&
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge \
        >/dev/null 2>&1; }
  fi
  if ! need; then
    echo "SKIP: slurm-wlm and munge (munged, mungekey, slurmctld, slurmd, sbatch, scontrol) are not" \
      "installed and cannot be installed here (tools/setup.sh installs them as root)" >&2
    exit 77
  fi
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/thermo-slurm.XXXXXX")
chmod 0755 "$tmp"  # munged refuses a world-writable socket folder and its parents
pids=()
watchdog=
cleanup() {
  local rc=$?
  [ -n "$watchdog" ] && kill -9 "$watchdog" 2>/dev/null  # it ignores SIGTERM
  if [ -f "$tmp/slurm.conf" ]; then
    SLURM_CONF=$tmp/slurm.conf timeout 10 scancel --quiet --user="$(id -un)" >/dev/null 2>&1 || true
    sleep 1
  fi
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    for log in "$tmp"/log/*.log "$tmp"/out/slurm/*.out; do
      [ -f "$log" ] && { echo "---- $log (last 30 lines)"; tail -n 30 "$log"; }
    done
  fi
  rm -rf "$tmp"
  echo "slurm test: $((SECONDS - start)) s, exit $rc"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP
fail() { echo "FAIL: $*" >&2; exit 1; }

mkdir -p "$tmp"/{munge,log,state,spool,run}
chmod 0700 "$tmp/munge"
# munged: a generated key, every path in the folder.
mungekey --create --keyfile="$tmp/munge/munge.key" --bits=1024 >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1 count=1024 2>/dev/null
chmod 0400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
munged --force --foreground --socket="$socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/run/munged.pid" --log-file="$tmp/log/munged.log" \
  --seed-file="$tmp/munge/munged.seed" >/dev/null 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || fail "munged did not start (its log follows)"

# Two free TCP ports for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks: s.bind(("127.0.0.1", 0))
print(*[s.getsockname()[1] for s in socks])')
host=$(hostname -s)
user=$(id -un)
cpus=$(nproc)
: >"$tmp/plugstack.conf"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=thermotest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
PlugStackConfig=$tmp/plugstack.conf
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ReturnToService=2
SchedulerType=sched/backfill
MinJobAge=600
InactiveLimit=0
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=thermo Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -c -f "$SLURM_CONF" >"$tmp/log/slurmctld.stdout" 2>&1 &
pids+=($!)
slurmd -D -N "$host" -f "$SLURM_CONF" >"$tmp/log/slurmd.stdout" 2>&1 &
pids+=($!)
# Should this script be killed with SIGKILL (no trap runs, e.g. a ctest
# timeout), a watchdog stops the daemons and removes the folder.
# It cancels the jobs first, so that slurmd's job steps end with them, then
# stops the daemons and the local run (their pids: $tmp/run/pids).
printf '%s\n' "${pids[@]}" >"$tmp/run/pids"
(
  trap '' INT TERM HUP
  while kill -0 $$ 2>/dev/null; do sleep 2; done
  timeout 10 scancel --quiet --user="$(id -un)"
  sleep 3
  mapfile -t all <"$tmp/run/pids"
  kill "${all[@]}"
  sleep 6
  kill -9 "${all[@]}"
  rm -rf "$tmp"
) >/dev/null 2>&1 &
watchdog=$!
# The node is up when scontrol reports it idle.
up=0
for _ in $(seq 120); do
  if scontrol show node "$host" 2>/dev/null | grep -qE "State=IDLE"; then up=1; break; fi
  sleep 0.5
done
[ "$up" -eq 1 ] || { scontrol show node "$host" 2>&1 | head -5; fail "the Slurm node did not come up"; }
echo "slurm test: cluster up after $((SECONDS - start)) s (ports $ctld_port/$slurmd_port)"

# The sharded run on Slurm and the local unsharded run.
out=$tmp/out
ids=$(THERMO="$thermo" "$source_dir/tools/slurm/submit.sh" "$suite" "$out" 2 --cpus-per-task=1 \
  --time=10) || fail "submit.sh failed"
read -r array_id summary_id <<<"$ids"
echo "slurm test: array job $array_id, summarize job $summary_id"
"$thermo" suite "$suite" --out "$tmp/local" --threads 1 --no-progress >"$tmp/log/local.log" 2>&1 &
local_pid=$!
pids+=("$local_pid")
echo "$local_pid" >>"$tmp/run/pids"
wait "$local_pid" || fail "the local run failed: $(tail -5 "$tmp/log/local.log")"
state=
deadline=$((SECONDS + timeout_s))
while [ $SECONDS -lt $deadline ]; do
  state=$(scontrol show job "$summary_id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -1)
  case $state in
    JobState=COMPLETED) break ;;
    JobState=FAILED | JobState=CANCELLED | JobState=TIMEOUT | JobState=NODE_FAIL | \
      JobState=OUT_OF_MEMORY | JobState=BOOT_FAIL | JobState=DEADLINE)
      scontrol show job "$array_id" 2>&1 | grep -E "JobId|JobState|ExitCode"
      fail "summarize job $summary_id ended in $state" ;;
    JobState=PENDING)
      # A failed shard leaves the summarize job pending forever (DependencyNeverSatisfied).
      if scontrol show job "$summary_id" | grep -q DependencyNeverSatisfied; then
        scontrol show job "$array_id" 2>&1 | grep -E "JobId|JobState|ExitCode"
        fail "a shard failed; the summarize job can never start"
      fi ;;
  esac
  sleep 1
done
[ "$state" = "JobState=COMPLETED" ] || fail "timed out after ${timeout_s} s waiting for job $summary_id ($state)"
for k in 0 1; do
  [ -f "$out/shards/$k-of-2.json" ] || fail "no manifest of shard $k/2"
done
python3 - "$out/summary.json" "$tmp/local/summary.json" <<'PY' || fail "the Slurm summary differs from the local run's"
import json, sys
def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in ("runtime_s", "timings", "timings_s")}
    if isinstance(j, list):
        return [strip(v) for v in j]
    return j
a, b = (strip(json.load(open(f))) for f in sys.argv[1:3])
if a != b:
    for k in sorted(set(a) | set(b)):
        if a.get(k) != b.get(k):
            print("differs:", k, file=sys.stderr)
    sys.exit(1)
print("slurm test: summaries equal (%d rooms)" % a["rooms"])
PY
diff <(grep -v "runtime" "$out/summary.md") <(grep -v "runtime" "$tmp/local/summary.md") >&2 ||
  fail "summary.md differs from the local run's"
echo "PASS"
