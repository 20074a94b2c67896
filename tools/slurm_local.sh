#!/usr/bin/env bash
# tools/slurm_local.sh start DIR | stop DIR
# A single-node Slurm on localhost for the campaign test: munged with its own
# key, socket and pid file, slurmctld and slurmd from a configuration generated
# under DIR, on non-default ports, as root (Debian's slurm-wlm 22.05 and munge).
# `start` prints the environment to use (export SLURM_CONF=...); `stop` ends
# the daemons by their pid files.  Nothing outside DIR is written or started.
set -euo pipefail
cmd="${1:?usage: slurm_local.sh start|stop DIR}"
DIR="$(mkdir -p "${2:?usage: slurm_local.sh start|stop DIR}" && cd "$2" && pwd)"
# Ports away from Slurm's defaults (6817/6818) and from each other's runs.
CTLD_PORT="${REEMVS_SLURMCTLD_PORT:-16817}"
SLURMD_PORT="${REEMVS_SLURMD_PORT:-16818}"

stop_pid() {
  local f="$1"
  [[ -f "$f" ]] || return 0
  local pid
  pid="$(cat "$f")"
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

case "$cmd" in
  start)
    mkdir -p "$DIR/munge" "$DIR/state" "$DIR/spool" "$DIR/log"
    chmod 700 "$DIR/munge"
    [[ -f "$DIR/munge/munge.key" ]] || mungekey --create --keyfile="$DIR/munge/munge.key" >/dev/null 2>&1 ||
      dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$DIR/munge/munge.key"
    munged --force --key-file="$DIR/munge/munge.key" --socket="$DIR/munge/munge.sock" \
      --pid-file="$DIR/munge/munged.pid" --log-file="$DIR/log/munged.log" --seed-file="$DIR/munge/munge.seed"
    host="$(hostname -s)"
    cpus="$(nproc)"
    mem="$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)"
    cat > "$DIR/slurm.conf" <<CONF
ClusterName=reemvs
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$DIR/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$DIR/slurm.conf"
    slurmctld -f "$DIR/slurm.conf"
    slurmd -f "$DIR/slurm.conf"
    # Wait until the node is idle (the controller has heard from slurmd).
    for _ in $(seq 100); do
      if sinfo -h -o '%t' 2>/dev/null | grep -q idle; then
        echo "export SLURM_CONF=$DIR/slurm.conf"
        exit 0
      fi
      sleep 0.2
    done
    echo "slurm_local.sh: the node did not come up; logs in $DIR/log" >&2
    exit 1
    ;;
  stop)
    stop_pid "$DIR/slurmd.pid"
    stop_pid "$DIR/slurmctld.pid"
    stop_pid "$DIR/munge/munged.pid"
    ;;
  *)
    echo "usage: slurm_local.sh start|stop DIR" >&2
    exit 2
    ;;
esac
