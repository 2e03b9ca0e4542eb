#!/bin/sh
# run.sh - make check-cluster: `shimmy screen` as a real Slurm job array on a
# single-node cluster that this script starts and stops itself (munged,
# slurmctld and slurmd as root, no systemd, a slurm.conf in a scratch folder:
# proctrack/linuxproc, task/none, no accounting, the node named as `hostname`
# prints). The campaign (7 entries, one broken) runs as an array of 3 tasks
# with contrib/slurm/screen.sbatch, the merge as a job with
# --dependency=afterany on the array; the merged campaign.csv and events.csv
# must equal those of one `shimmy screen` run on this machine.
#
# Every wait is bounded and the daemons are always stopped (trap). When the
# daemons cannot run here (not root, packages missing, a daemon that does not
# come up), the script says why and exits 0 with "SKIPPED".
# Environment: SHIMMY (binary), PYTHON; CLUSTER_WAIT (s, default 180).
set -u
: "${SHIMMY:=build/shimmy}"
: "${PYTHON:=/usr/bin/python3}"
WAIT=${CLUSTER_WAIT:-180}
SHIMMY=$(cd "$(dirname "$SHIMMY")" && pwd)/$(basename "$SHIMMY")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SBATCH_SCRIPT=$ROOT/contrib/slurm/screen.sbatch

skip() {
    echo "check-cluster: SKIPPED: $*"
    exit 0
}
failures=0
ok()   { echo "[       OK ] $1"; }
fail() { echo "[  FAILED  ] $1"; failures=$((failures + 1)); }

[ "$(id -u)" = 0 ] || skip "the test cluster's daemons run as root (this is uid $(id -u))"
for c in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
    command -v $c >/dev/null 2>&1 || skip "'$c' is not installed (make deps-cluster installs slurm-wlm and munge)"
done

S=$(mktemp -d /tmp/shimmy-cluster.XXXXXX)
chmod 755 "$S" # munged wants its socket's folder searchable by all
pids=""
cleanup() {
    for p in $pids; do kill "$p" 2>/dev/null; done
    [ -f "$S/munged.pid" ] && kill "$(cat "$S/munged.pid")" 2>/dev/null
    # bounded: the daemons exit within a few seconds of SIGTERM
    i=0
    while [ $i -lt 50 ]; do
        alive=0
        for p in $pids; do kill -0 "$p" 2>/dev/null && alive=1; done
        [ $alive -eq 0 ] && break
        sleep 0.2; i=$((i + 1))
    done
    for p in $pids; do kill -9 "$p" 2>/dev/null; done
    [ -f "$S/munged.pid" ] && kill -9 "$(cat "$S/munged.pid")" 2>/dev/null
    rm -rf "$S"
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP

show_logs() {
    for f in "$S"/munged.log "$S"/slurmctld.log "$S"/slurmd.log "$S"/*.out; do
        [ -f "$f" ] || continue
        echo "--- $(basename "$f") (last lines)"
        tail -n 8 "$f" | sed 's/^/    /'
    done
}

# ------------------------------------------------------------ campaign --
D=$S/data
mkdir -p "$D"
for s in shimmy damped forced quiet roll flight228; do
    "$SHIMMY" simulate $s -o "$D/$s.csv" >/dev/null || { fail "simulate $s"; exit 1; }
done
printf 'time,ACC_JD_Y\nhello,world\n' > "$D/text.csv"
M=$S/campaign.csv
{
    echo "id,recording,gear"
    for s in shimmy damped forced quiet roll flight228; do echo "$s,data/$s.csv,data/$s.gear"; done
    echo "text,data/text.csv,data/shimmy.gear"
} > "$M"
"$SHIMMY" screen "$M" -o "$S/single" -j 2 >/dev/null 2>"$S/single.err"
[ $? -eq 1 ] && grep -q "1 of 7 entries failed" "$S/single.err" \
    || { fail "the single run (reference)"; cat "$S/single.err"; exit 1; }

# ------------------------------------------------------------- cluster --
dd if=/dev/urandom of="$S/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$S/munge.key"
timeout 20 munged --force --key-file="$S/munge.key" --socket="$S/munge.socket" \
    --pid-file="$S/munged.pid" --log-file="$S/munged.log" --seed-file="$S/munged.seed" \
    >/dev/null 2>&1 || { show_logs; skip "munged does not start in this container"; }
ports=$("$PYTHON" -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(" ".join(str(x.getsockname()[1]) for x in s))')
set -- $ports
H=$(hostname)
mkdir -p "$S/state" "$S/spool"
cat > "$S/slurm.conf" <<EOF
ClusterName=shimmycheck
SlurmctldHost=$H
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$1
SlurmdPort=$2
AuthType=auth/munge
AuthInfo=socket=$S/munge.socket
CredType=cred/munge
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=2
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=$H CPUs=$(nproc) State=UNKNOWN
PartitionName=check Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$S/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$S/slurmctld.out" 2>&1 &
pids="$pids $!"
slurmd -D -f "$SLURM_CONF" >"$S/slurmd.out" 2>&1 &
pids="$pids $!"
i=0
until timeout 5 sinfo -h -N -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; do
    i=$((i + 1))
    if [ $i -gt 30 ]; then
        show_logs
        skip "slurmctld/slurmd did not bring node '$H' up within 30 s in this container"
    fi
    sleep 1
done
ok "cluster: slurmctld, slurmd and munged up, node $H idle"

# ------------------------------------------------------ array and merge --
C=$S/cluster
array=$(cd "$S" && timeout 20 sbatch --parsable --array=0-2 --output="$S/task-%A_%a.out" \
    --export=ALL,MANIFEST="$M",CAMPAIGN="$C",SHIMMY="$SHIMMY" "$SBATCH_SCRIPT") \
    || { show_logs; fail "sbatch of the array"; exit 1; }
merge=$(cd "$S" && timeout 20 sbatch --parsable --dependency=afterany:"$array" \
    --output="$S/merge.out" --wrap "'$SHIMMY' screen '$M' -o '$C' --merge") \
    || { show_logs; fail "sbatch of the merge"; exit 1; }
ok "sbatch: array job $array (3 tasks for 7 entries), merge job $merge (afterany)"

state() { timeout 10 scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1; }
t0=$(date +%s)
while :; do
    st=$(state "$merge")
    case "$st" in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY) break ;; esac
    if [ $(( $(date +%s) - t0 )) -gt "$WAIT" ]; then
        show_logs
        fail "the merge job did not finish within $WAIT s (state '$st')"
        exit 1
    fi
    sleep 1
done
echo "    array and merge finished in $(( $(date +%s) - t0 )) s; merge job state $st"
# the merge exits 1 (the broken entry), so its state is FAILED: both are expected
[ "$st" = FAILED ] && grep -q "1 of 7 entries failed" "$S/merge.out" \
    && ok "merge job: ran after the array, reports '1 of 7 entries failed'" \
    || { fail "merge job (state $st)"; show_logs; }
n=0
for k in 0 1 2; do
    grep -q "(this shard)" "$S/task-${array}_$k.out" 2>/dev/null && n=$((n + 1))
done
[ $n -eq 3 ] && ok "array: each of the 3 tasks screened its shard" || { fail "array tasks ($n of 3)"; show_logs; }
if cmp -s "$S/single/campaign.csv" "$C/campaign.csv" && cmp -s "$S/single/events.csv" "$C/events.csv"; then
    ok "cluster: the merged campaign.csv and events.csv equal the single run"
else
    fail "cluster: merged result differs from the single run"
    diff "$S/single/campaign.csv" "$C/campaign.csv" | head -10
fi
if [ $failures -eq 0 ]; then
    echo "check-cluster: passed"
    exit 0
fi
echo "check-cluster: $failures failed"
exit 1
