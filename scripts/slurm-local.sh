#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for Glint's farm tests and for trying
# `glint farm submit` (docs/farm.md): munged, slurmctld and slurmd started directly (no
# systemd), as root, with every file (config, munge key, state, logs, sockets) under one
# temporary folder.
#
#   scripts/slurm-local.sh start    start it (idempotent); prints the line to source
#   scripts/slurm-local.sh status   sinfo of the running cluster (exit 1 if it is down)
#   scripts/slurm-local.sh env      export SLURM_CONF=...   (eval "$(scripts/slurm-local.sh env)")
#   scripts/slurm-local.sh stop     stop the daemons it started and remove the folder
#
# GLINT_SLURM_DIR (default /tmp/glint-slurm) is the folder; GLINT_SLURM_PORT (default
# 6817) the controller's port, the node daemon's is the next one. Slurm 22.05 from
# Debian 12 (`slurm-wlm`, `munge`; scripts/setup-deps.sh installs them). The node is
# NodeName=localhost with this machine's CPUs and memory (slurmd -C);
# ProctrackType=proctrack/linuxproc and TaskPlugin=task/none need no cgroups.
set -euo pipefail

dir="${GLINT_SLURM_DIR:-/tmp/glint-slurm}"
port="${GLINT_SLURM_PORT:-6817}"
conf="$dir/slurm.conf"

die() { echo "slurm-local: $*" >&2; exit 1; }

need_root() {
  [ "$(id -u)" -eq 0 ] || die "the daemons run as root here: run this script as root (or with sudo)"
  for tool in munged slurmctld slurmd sinfo; do
    command -v "$tool" >/dev/null 2>&1 || die "$tool not found: install slurm-wlm and munge (bash scripts/setup-deps.sh)"
  done
}

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

write_config() {
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 700 "$dir/munge"
  if [ ! -s "$dir/munge/munge.key" ]; then
    # A fresh key for this cluster only: 1024 random bytes, readable by its owner alone.
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$dir/munge/munge.key"
  fi
  # This machine as the node: CPUs, boards, sockets, cores, threads and memory as slurmd sees them.
  local hw
  hw="$(slurmd -C | head -n 1 | tr ' ' '\n' | grep -E '^(CPUs|Boards|SocketsPerBoard|CoresPerSocket|ThreadsPerCore|RealMemory)=' | tr '\n' ' ')"
  cat > "$conf" <<EOF
# Written by scripts/slurm-local.sh: a one-node cluster on localhost.
ClusterName=glint
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
KillWait=5
InactiveLimit=0
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=localhost $hw State=UNKNOWN
PartitionName=glint Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

wait_idle() {
  local i
  for i in $(seq 1 60); do
    state="$(SLURM_CONF="$conf" sinfo -h -n localhost -o %t 2>/dev/null || true)"
    case "$state" in
      idle*|mix*|alloc*) return 0 ;;
      down*|drain*) SLURM_CONF="$conf" scontrol update NodeName=localhost State=RESUME >/dev/null 2>&1 || true ;;
    esac
    sleep 0.5
  done
  die "the node did not come up (state '${state:-none}'); logs in $dir/log"
}

start() {
  need_root
  if pid_alive "$dir/slurmctld.pid" && pid_alive "$dir/slurmd.pid" && pid_alive "$dir/munge/munged.pid"; then
    echo "slurm-local: already running in $dir"
    echo "export SLURM_CONF=$conf"
    return 0
  fi
  stop_daemons
  write_config
  munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
         --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" \
    || die "munged did not start; see $dir/log/munged.log"
  # -c: a clean controller state (no jobs of an earlier cluster in this folder).
  SLURM_CONF="$conf" slurmctld -c -f "$conf" || die "slurmctld did not start; see $dir/log/slurmctld.log"
  SLURM_CONF="$conf" slurmd -f "$conf" -N localhost || die "slurmd did not start; see $dir/log/slurmd.log"
  wait_idle
  echo "slurm-local: running in $dir ($(SLURM_CONF="$conf" sinfo -h -o '%D node, %c CPUs, partition %P'))"
  echo "export SLURM_CONF=$conf"
}

# Stops the daemons this script started (by their pid files), waiting for each to exit.
stop_daemons() {
  local pidfile pid i
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    pid_alive "$pidfile" || continue
    pid="$(cat "$pidfile")"
    kill "$pid" 2>/dev/null || true
    for i in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null || true
  done
  return 0
}

stop() {
  if [ -f "$conf" ]; then
    # Jobs still running (a failed test) are cancelled first, so no task outlives the cluster.
    SLURM_CONF="$conf" scancel --full --quiet --user=root 2>/dev/null || true
  fi
  stop_daemons
  rm -rf "$dir"
  echo "slurm-local: stopped"
}

status() {
  [ -f "$conf" ] && pid_alive "$dir/slurmctld.pid" || { echo "slurm-local: not running"; return 1; }
  SLURM_CONF="$conf" sinfo
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: $0 start|status|env|stop" >&2; exit 2 ;;
esac
