#!/bin/bash
# Runs walkthrough-array.sbatch on a real one-node Slurm cluster on this machine (munge,
# slurmctld and slurmd from Debian's packages, all state in a temporary folder, ports
# 16817/16818 on 127.0.0.1), as an array of 3 chunks, and compares the frames with one
# run over the whole walkthrough, byte for byte; then removes 5 frames of chunk 2, reruns
# that task alone (WT_CHUNKS=3 sbatch --array=2: --resume renders only what is missing)
# and compares again. Needs root (slurmd starts jobs as the
# submitting user) and `apt-get install slurmctld slurmd slurm-client munge`.
#
#   tools/slurm/try-local-slurm.sh [path/to/walkthrough]
set -euo pipefail

BIN=$(realpath "${1:-build/tools/walkthrough}")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
ARGS="--scene cornell --length 60 --key-every 10 --size 64x48"
for tool in munged slurmctld slurmd sbatch squeue; do
  command -v "$tool" > /dev/null || { echo "try-local-slurm: $tool is missing (apt-get install slurmctld slurmd slurm-client munge)" >&2; exit 1; }
done
[[ -x "$BIN" ]] || { echo "try-local-slurm: no walkthrough binary at $BIN" >&2; exit 1; }

WORK=$(mktemp -d /tmp/wt-slurm.XXXXXX)
PIDS=()
KEEP=1
cleanup() {
  # Only the daemons this script started, by their process ids.
  for pid in "${PIDS[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2> /dev/null || true; done
  if [[ $KEEP == 1 ]]; then echo "try-local-slurm: logs and frames are in $WORK"; else rm -rf "$WORK"; fi
}
trap cleanup EXIT

# munge: a key of our own, a socket of our own.
mkdir -p "$WORK/munge" "$WORK/spool" "$WORK/state"
chmod 711 "$WORK/munge"
mungekey --create --keyfile="$WORK/munge/munge.key" > /dev/null
munged --foreground --force --key-file="$WORK/munge/munge.key" --socket="$WORK/munge/munge.socket" \
  --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" --seed-file="$WORK/munge/seed" > "$WORK/munge/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [[ -S "$WORK/munge/munge.socket" ]] && break; sleep 0.1; done

HOST=$(hostname -s)
CPUS=$(nproc)
cat > "$WORK/slurm.conf" << EOF
ClusterName=wtlocal
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$WORK/munge/munge.socket
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN
PartitionName=local Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$WORK/slurm.conf"
slurmctld -D -i > "$WORK/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D > "$WORK/slurmd.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do
  sinfo -h -o %t 2> /dev/null | grep -qE '^idle' && break
  sleep 0.2
done
sinfo -h -o '%P %D %t %c' || { echo "try-local-slurm: the cluster did not come up; see $WORK/*.log" >&2; exit 1; }

# The whole run, for comparison, then the array: 3 tasks of one CPU each.
"$BIN" render $ARGS --quiet --out "$WORK/whole/%04d.exr"
cd "$ROOT"
# Submits the array (sbatch options in "$@"), waits until it has left the queue.
submit() {
  local job
  job=$(WT_BIN="$BIN" WT_OUT="$WORK/farm/%04d.exr" WT_ARGS="$ARGS" \
    sbatch --parsable --cpus-per-task=1 --output="$WORK/task-%A_%a.log" "$@" tools/slurm/walkthrough-array.sbatch)
  echo "try-local-slurm: submitted array job $job ($*)"
  for _ in $(seq 600); do
    [[ -z "$(squeue -h -j "$job" 2> /dev/null)" ]] && break
    sleep 0.5
  done
  [[ -z "$(squeue -h -j "$job")" ]] || { echo "try-local-slurm: job $job still queued after 5 minutes" >&2; squeue; exit 1; }
  for log in "$WORK"/task-"${job}"_*.log; do echo "== $log"; grep -E 'range|resume|error' "$log" || true; done
}
# Every frame once, byte for byte the whole run's.
compare() {
  local fail=0 whole farm
  whole=$(ls "$WORK/whole" | wc -l)
  farm=$(ls "$WORK/farm" 2> /dev/null | wc -l)
  [[ "$whole" == 60 && "$farm" == 60 ]] || { echo "try-local-slurm: $whole whole frames, $farm from the array (want 60 each)" >&2; fail=1; }
  for f in "$WORK"/whole/*.exr; do
    cmp -s "$f" "$WORK/farm/$(basename "$f")" || { echo "try-local-slurm: $(basename "$f") differs" >&2; fail=1; }
  done
  [[ $fail == 0 ]] || exit 1
  echo "try-local-slurm: $1: the 60 frames of the whole run, byte for byte"
}
submit --array=1-3
compare "3 array tasks"
rm "$WORK"/farm/002[5-9].exr
submit --array=2 --export=ALL,WT_CHUNKS=3
compare "task 2 of 3 rerun with --resume after frames 25-29 were removed"
KEEP=0
