#!/usr/bin/env bash
# A real single-node Slurm on this machine runs the shipped array job and its merge job for a
# small Q map and for a parameter study, and each merged CSV is compared with the unsharded
# run's, byte for byte.
# Installs Debian's slurm-wlm and munge if missing (root), starts munged, slurmctld and slurmd
# for localhost from a configuration of its own in a temporary folder, and stops them at the
# end. About 20 s once installed. Not part of .ci/run (it needs root and the packages).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
cargo build --release --quiet
repo=$PWD
bin=$repo/target/release/geardyn
work=$(mktemp -d)
chmod 755 "$work"
host=$(hostname -s)
cpus=$(nproc)
cleanup() {
    [ -f "$work/slurmd.pid" ] && kill "$(cat "$work/slurmd.pid")" 2>/dev/null || true
    [ -f "$work/slurmctld.pid" ] && kill "$(cat "$work/slurmctld.pid")" 2>/dev/null || true
    [ -n "${munged_pid:-}" ] && kill "$munged_pid" 2>/dev/null || true
    sleep 1
    rm -rf "$work"
}
trap cleanup EXIT
# munge: a key of our own and a socket in the work folder.
mkdir -p "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 700 "$work/munge" && chmod 400 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/socket" \
    --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
    --seed-file="$work/munge/seed"
munged_pid=$(cat "$work/munge/munged.pid")
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<CONF
ClusterName=geardyn-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPort=16817
SlurmdPort=16818
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -c -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
    sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
    sleep 1
done
sinfo
# Through the shipped scripts: a small map in 5 shards (5 does not divide its 12 cells), then a
# study of 8 cases in 3 shards.
run_study() {
    local command=$1 shards=$2 study=$3
    export COMMAND=$command STUDY=$study GEARDYN=$bin SHARDS=$shards OUT=$work/$command-shards
    # Submitted from the work folder, where the jobs' logs go.
    (cd "$work" && "$repo/scripts/cluster/slurm-submit.sh")
    for _ in $(seq 300); do
        [ -z "$(squeue -h 2>/dev/null)" ] && break
        sleep 1
    done
    squeue -h | grep -q . && { echo "slurm jobs did not finish:" >&2; squeue >&2; exit 1; }
    # shellcheck disable=SC2086 # STUDY is a list of arguments
    "$bin" "$command" $STUDY --csv "$work/$command-whole.csv" --save "$work/$command-whole.rrd" >/dev/null
    ls "$OUT"
    if cmp "$OUT/$command.csv" "$work/$command-whole.csv"; then
        echo "slurm: $command in $shards array tasks and the merge job gave the unsharded CSV, byte for byte ($(wc -l <"$work/$command-whole.csv") lines)"
    else
        echo "slurm: the merged $command CSV differs from the unsharded run" >&2
        exit 1
    fi
}
run_study vr-map 5 "--grid 3x4 --omega-h 4000:20000 --omega-l 500:1500 --periods 2 --min-transient 0.005"
run_study study 3 "--design ordinary --vary ground.damping_n_s_per_m=7071,3535,1000,500 --joint both --duration 0.004"
