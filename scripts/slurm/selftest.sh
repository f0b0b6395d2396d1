#!/usr/bin/env bash
# Proof on a real SLURM: a single-node cluster in a temporary directory runs
# studies/mass_rigidity.toml through submit.sh as a 4-task job array plus the merge job, and
# the merged tables are checked byte for byte against a single-machine run.
#
#   scripts/slurm/selftest.sh            # needs root when SLURM is not installed
#
# Steps: build the sweep binary (or take SWEEP_BIN); install Debian's slurm-wlm with apt-get
# if slurmctld is missing; write a slurm.conf (auth/none, cred/none, no munge, no cgroups,
# no accounting; state, spool, logs and pid files under the temporary directory; ports from
# this shell's pid, so two selftests on one host do not meet); start slurmctld and slurmd
# (both detach), poll `sinfo` until the node is idle; run the study on this machine; submit
# it (SWEEP_CPUS=1: two shards run at once on two cores, side by side in one results
# directory); poll `squeue` until both jobs are gone; check every job COMPLETED with exit 0,
# no shard file left, and every table and matrix identical; stop the daemons it started, by
# pid, and delete the directory. Prints the time of each step. Exit 0 passed, 1 failed.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
study="$repo/studies/mass_rigidity.toml"
shards=4
t0=$(date +%s.%N)
last=$t0
times=()
step() { # step NAME: record the time since the previous step
  local now; now=$(date +%s.%N)
  times+=("$(printf '%-34s %6.1f s' "$1" "$(echo "$now - $last" | bc)")")
  last=$now
}
fail() { echo "selftest: FAIL: $*" >&2; exit 1; }

# 1. The binary.
if [ -z "${SWEEP_BIN:-}" ]; then
  (cd "$repo" && cargo build --release --locked --bin sweep --quiet)
  SWEEP_BIN="$repo/target/release/sweep"
fi
export SWEEP_BIN
step "build"

# 2. SLURM.
if ! command -v slurmctld > /dev/null || ! command -v slurmd > /dev/null; then
  [ "$(id -u)" = 0 ] || fail "slurm-wlm is not installed and this is not root (apt-get install -y slurm-wlm)"
  echo "selftest: installing slurm-wlm" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -qq slurm-wlm > /dev/null 2>&1 || {
    apt-get update -qq > /dev/null && apt-get install -y -qq slurm-wlm > /dev/null
  } || fail "apt-get install slurm-wlm failed"
  step "install slurm-wlm"
fi
command -v bc > /dev/null || fail "bc is needed for the timings"

# 3. The cluster.
tmp="$(mktemp -d /tmp/sweep-slurm-selftest.XXXXXX)"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$p" 2> /dev/null || true
  done
  if [ "${KEEP:-0}" = 1 ]; then echo "selftest: kept $tmp" >&2; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
mkdir -p "$tmp"/{state,spool,log,run,logs}
host="$(hostname -s)"
port=$((20000 + ($$ % 20000) * 2))
node="$(slurmd -C | head -n 1)"
case "$node" in NodeName=*) ;; *) fail "slurmd -C printed no node line: $node" ;; esac
node="NodeName=$host ${node#NodeName=* }"
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=selftest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/none
CredType=cred/none
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=sched_interval=1
ReturnToService=2
MinJobAge=600
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
$node State=UNKNOWN
PartitionName=selftest Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
logs() { tail -n 20 "$tmp"/log/*.log >&2 || true; }
wait_pidfile() { # wait_pidfile FILE: the daemon's pid once it has written it
  for _ in $(seq 100); do
    if [ -s "$1" ] && kill -0 "$(cat "$1")" 2> /dev/null; then cat "$1"; return 0; fi
    sleep 0.1
  done
  return 1
}
slurmctld -i || { logs; fail "slurmctld did not start"; }
pid="$(wait_pidfile "$tmp/run/slurmctld.pid")" || { logs; fail "slurmctld wrote no pid file"; }
pids+=("$pid")
slurmd || { logs; fail "slurmd did not start"; }
pid="$(wait_pidfile "$tmp/run/slurmd.pid")" || { logs; fail "slurmd wrote no pid file"; }
pids+=("$pid")
state=""
for _ in $(seq 300); do
  state="$(sinfo -h -o %T 2> /dev/null | head -n 1 || true)"
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { logs; fail "the node is '$state', not idle, after 60 s"; }
step "start slurmctld + slurmd (idle)"

# 4. The single-machine reference.
"$SWEEP_BIN" run "$study" --out "$tmp/single" --jobs 2 --quiet || fail "the single-machine run exited $?"
step "single-machine run (2 threads)"

# 5. The array and the merge, through submit.sh.
ids="$(cd "$tmp" && SWEEP_OUT="$tmp/sharded" SWEEP_CPUS=1 SWEEP_LOGS="$tmp/logs" \
  "$repo/scripts/slurm/submit.sh" "$study" "$shards" | tail -n 1)"
array="$(echo "$ids" | sed -n 's/^array=\([0-9]*\) merge=[0-9]*$/\1/p')"
merge="$(echo "$ids" | sed -n 's/^array=[0-9]* merge=\([0-9]*\)$/\1/p')"
[ -n "$array" ] && [ -n "$merge" ] || fail "submit.sh printed '$ids'"
for _ in $(seq 3000); do
  [ -z "$(squeue -h -j "$array,$merge" 2> /dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$array,$merge" 2> /dev/null)" ] || { squeue >&2; fail "jobs still queued after 600 s"; }
step "4-task array + merge (1 CPU each)"

# 6. Checks.
show() { scontrol -o show job "$1" 2> /dev/null || true; }
for j in $(seq 0 $((shards - 1))) merge; do
  if [ "$j" = merge ]; then info="$(show "$merge")"; else info="$(show "${array}_$j")"; fi
  case "$info" in
    *JobState=COMPLETED*ExitCode=0:0*) ;;
    *) cat "$tmp"/logs/* >&2 || true; fail "job ${j}: ${info:-no record in scontrol}" ;;
  esac
done
cat "$tmp"/logs/sweep-merge-*.out >&2
ls "$tmp/sharded"/points.*-of-*.jsonl > /dev/null 2>&1 && fail "shard record files left after the merge"
for k in $(seq 0 $((shards - 1))); do
  [ -s "$tmp/sharded/run.$k-of-$shards.json" ] || fail "no run.$k-of-$shards.json"
done
n=0
for f in "$tmp"/single/table.csv "$tmp"/single/table.json "$tmp"/single/*.csv; do
  name="$(basename "$f")"
  cmp -s "$f" "$tmp/sharded/$name" || fail "$name differs between the single-machine run and the merge"
  n=$((n + 1))
done
[ "$n" -ge 3 ] || fail "only $n table files compared"
cmp -s <(sort "$tmp/single/points.jsonl" | cut -d, -f1-4) <(sort "$tmp/sharded/points.jsonl" | cut -d, -f1-4) \
  || fail "the merged points.jsonl does not hold the records of the single run"
step "checks"

echo "selftest: PASS: $(basename "$study") as a $shards-task SLURM array + merge: $((n - 1)) files identical to the single-machine run (table.csv, table.json, $((n - 3)) matrices)"
for t in "${times[@]}"; do echo "  $t"; done
printf '  %-34s %6.1f s\n' "total" "$(echo "$(date +%s.%N) - $t0" | bc)"
