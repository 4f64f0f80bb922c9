#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for trying the job-array scripts (and for the test
# suite): Debian's slurmctld, slurmd and munge (apt-get install slurmctld slurmd slurm-client munge).
#   scripts/slurm/local-cluster.sh start DIR   # config, state and logs under DIR; prints SLURM_CONF
#   scripts/slurm/local-cluster.sh stop DIR
# Then: export SLURM_CONF=DIR/slurm.conf and use sbatch/squeue/sinfo as usual.
set -euo pipefail
cmd=${1:-}
dir=${2:-}
if [ -z "$cmd" ] || [ -z "$dir" ]; then
  echo "usage: $0 start|stop DIR" >&2
  exit 2
fi
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
conf=$dir/slurm.conf
case $cmd in
start)
  for tool in slurmctld slurmd munged sbatch sinfo; do
    command -v "$tool" >/dev/null || { echo "$tool not installed" >&2; exit 3; }
  done
  # munge: reuse a running daemon, else start one with the package's key.
  if ! munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; then
    mkdir -p /run/munge
    munged --force
  fi
  host=$(hostname)
  mkdir -p "$dir/state" "$dir/spool"
  cat >"$conf" <<CONF
ClusterName=nacsim
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -f "$conf"
  slurmd -f "$conf"
  export SLURM_CONF=$conf
  for _ in $(seq 1 60); do
    if sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      echo "$conf"
      exit 0
    fi
    sleep 0.5
  done
  echo "the node did not come up; see $dir/slurmctld.log and $dir/slurmd.log" >&2
  exit 1
  ;;
stop)
  pids=()
  for pid in "$dir/slurmd.pid" "$dir/slurmctld.pid"; do
    if [ -f "$pid" ]; then
      pids+=("$(cat "$pid")")
      kill "${pids[-1]}" 2>/dev/null || true
    fi
  done
  # Wait (up to 5 s) until they are gone, so that a new cluster can take their ports.
  for _ in $(seq 1 50); do
    alive=0
    for p in "${pids[@]}"; do
      if kill -0 "$p" 2>/dev/null && ! grep -q '^State:.*Z' "/proc/$p/status" 2>/dev/null; then
        alive=1
      fi
    done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  ;;
*)
  echo "usage: $0 start|stop DIR" >&2
  exit 2
  ;;
esac
