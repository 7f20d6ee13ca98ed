#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for Glint's farm tests and for trying
# `glint farm submit` (docs/farm.md): munged, slurmctld and slurmd started directly (no
# systemd), as root, with every file under folders of its own.
#
#   scripts/slurm-local.sh start [--watch PID|parent]
#                                   start it (idempotent); prints the line to source. With
#                                   --watch, a watcher stops the cluster when process PID
#                                   (parent: the process that runs this script) ends,
#                                   however it ends (the farm tests' CTest fixture watches
#                                   ctest, so a killed test run leaves no daemons)
#   scripts/slurm-local.sh status   sinfo of the running cluster (exit 1 if it is down)
#   scripts/slurm-local.sh env      export SLURM_CONF=...   (eval "$(scripts/slurm-local.sh env)")
#   scripts/slurm-local.sh stop     cancel its jobs, stop the daemons it started, remove its folders
#
# GLINT_SLURM_DIR (default /tmp/glint-slurm) holds the config, the controller's state, the
# logs and the pid files; it may be any length. The daemons' Unix sockets (munge's, and
# the step sockets slurmd makes in its spool folder for every job step) must fit in 108
# bytes, so they live in a short folder of their own, /tmp/glint-slurm.XXXXXX (named in
# GLINT_SLURM_DIR/runtime), and the longest socket path is checked before anything starts.
# Ports: GLINT_SLURM_PORT fixes the controller's (the node daemon's is the next one);
# unset, a free pair is picked for this cluster, so that two clusters (two test runs) or a
# Slurm already running on the machine don't collide. Slurm 22.05 from Debian 12
# (`slurm-wlm`, `munge`; scripts/setup-deps.sh installs them). The node is
# NodeName=localhost with this machine's CPUs and memory (slurmd -C);
# ProctrackType=proctrack/linuxproc and TaskPlugin=task/none need no cgroups.
set -euo pipefail

dir="${GLINT_SLURM_DIR:-/tmp/glint-slurm}"
conf="$dir/slurm.conf"
self="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"

die() { echo "slurm-local: $*" >&2; exit 1; }

need_root() {
  [ "$(id -u)" -eq 0 ] || die "the daemons run as root here: run this script as root (or with sudo)"
  for tool in munged slurmctld slurmd sinfo; do
    command -v "$tool" >/dev/null 2>&1 || die "$tool not found: install slurm-wlm and munge (bash scripts/setup-deps.sh)"
  done
}

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

# The short folder of the sockets and the node's spool ("" when none was made).
runtime_dir() { [ -f "$dir/runtime" ] && cat "$dir/runtime" || true; }

# A port P such that P and P + 1 have no listener on this machine: tried at random in
# 20000..59998 (the controller binds P, the node daemon P + 1).
port_in_use() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
free_port_pair() {
  local i p
  for i in $(seq 1 200); do
    p=$((20000 + (RANDOM * 32768 + RANDOM) % 40000))
    port_in_use "$p" || port_in_use "$((p + 1))" || { echo "$p"; return 0; }
  done
  die "found no free pair of TCP ports for the cluster; set GLINT_SLURM_PORT"
}

write_config() {
  local port="$1" run="$2"
  mkdir -p "$dir/state" "$dir/log" "$run/munge" "$run/spool"
  chmod 700 "$run/munge"
  if [ ! -s "$run/munge/munge.key" ]; then
    # A fresh key for this cluster only: 1024 random bytes, readable by its owner alone.
    dd if=/dev/urandom of="$run/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$run/munge/munge.key"
  fi
  # This machine as the node: CPUs, boards, sockets, cores, threads and memory as slurmd sees them.
  local hw
  hw="$(slurmd -C | head -n 1 | tr ' ' '\n' | grep -E '^(CPUs|Boards|SocketsPerBoard|CoresPerSocket|ThreadsPerCore|RealMemory)=' | tr '\n' ' ')"
  cat > "$conf" <<CONF
# Written by scripts/slurm-local.sh: a one-node cluster on localhost.
ClusterName=glint
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$run/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$run/spool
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
CONF
}

# 0 when the node is up; 1 when it did not come up in 30 s (state in $node_state).
wait_idle() {
  local i
  node_state=""
  for i in $(seq 1 60); do
    node_state="$(SLURM_CONF="$conf" sinfo -h -n localhost -o %t 2>/dev/null || true)"
    case "$node_state" in
      idle*|mix*|alloc*) return 0 ;;
      down*|drain*) SLURM_CONF="$conf" scontrol update NodeName=localhost State=RESUME >/dev/null 2>&1 || true ;;
    esac
    sleep 0.5
  done
  return 1
}

# One try at starting the daemons on `port`; 0 when the node came up.
start_daemons() {
  local port="$1" run="$2"
  write_config "$port" "$run"
  munged --force --socket="$run/munge/munge.socket" --key-file="$run/munge/munge.key" \
         --pid-file="$run/munge/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$run/munge/munged.seed" \
    || die "munged did not start; see $dir/log/munged.log"
  # -c: a clean controller state (no jobs of an earlier cluster in this folder).
  SLURM_CONF="$conf" slurmctld -c -f "$conf" || return 1
  SLURM_CONF="$conf" slurmd -f "$conf" -N localhost || return 1
  wait_idle
}

# Starts a process that stops this cluster when process $1 has ended. Its output goes to
# the log, and it leaves the caller's stdout and stderr (CTest waits for those to close).
start_watcher() {
  local watched="$1"
  kill -0 "$watched" 2>/dev/null || die "--watch $watched: no such process"
  GLINT_SLURM_DIR="$dir" setsid bash -c '
    while kill -0 "$1" 2>/dev/null; do sleep 2; done
    [ -f "$2/slurm.conf" ] && bash "$3" stop' glint-slurm-watch "$watched" "$dir" "$self" \
    </dev/null >>"$dir/log/watcher.log" 2>&1 &
  echo $! >"$dir/watcher.pid"
}

start() {
  local watch=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --watch) watch="${2:?--watch needs a process id (or parent)}"; shift
               [ "$watch" = parent ] && watch="$PPID" ;;
      *) die "start: unknown option $1 (--watch PID)" ;;
    esac
    shift
  done
  need_root
  local run
  run="$(runtime_dir)"
  if [ -n "$run" ] && pid_alive "$dir/slurmctld.pid" && pid_alive "$dir/slurmd.pid" && pid_alive "$run/munge/munged.pid"; then
    echo "slurm-local: already running in $dir"
    echo "export SLURM_CONF=$conf"
    return 0
  fi
  stop_daemons
  mkdir -p "$dir"
  [ -n "$run" ] && rm -rf "$run"
  run="$(mktemp -d /tmp/glint-slurm.XXXXXX)"
  echo "$run" >"$dir/runtime"
  # slurmd's step sockets are SPOOL/NODE_JOBID.STEPID: the longest ids are 10 digits each.
  local longest="$run/spool/localhost_4294967294.4294967294"
  [ "${#longest}" -le 107 ] || die "the socket path $longest is ${#longest} bytes, more than Unix sockets allow (107)"
  local tries=1 port
  [ -n "${GLINT_SLURM_PORT:-}" ] && tries=1 || tries=3
  for i in $(seq 1 "$tries"); do
    port="${GLINT_SLURM_PORT:-$(free_port_pair)}"
    if start_daemons "$port" "$run"; then
      [ -n "$watch" ] && start_watcher "$watch"
      echo "slurm-local: running in $dir, port $port ($(SLURM_CONF="$conf" sinfo -h -o '%D node, %c CPUs, partition %P'))"
      echo "export SLURM_CONF=$conf"
      return 0
    fi
    # Another cluster took the port between the check and the bind, or the node did not
    # register: stop what started and try other ports.
    echo "slurm-local: the node did not come up on port $port (state '${node_state:-none}'); $([ "$i" -lt "$tries" ] && echo "trying other ports" || echo "giving up")" >&2
    stop_daemons
  done
  die "the node did not come up; logs in $dir/log"
}

# Stops the daemons this script started (by their pid files), waiting for each to exit.
stop_daemons() {
  local pidfile pid i run
  run="$(runtime_dir)"
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" ${run:+"$run/munge/munged.pid"}; do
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
  local run
  run="$(runtime_dir)"
  if [ -f "$conf" ] && pid_alive "$dir/slurmctld.pid"; then
    # Jobs still running (a failed test) are cancelled first, so no task outlives the cluster.
    SLURM_CONF="$conf" scancel --full --quiet --user=root 2>/dev/null || true
  fi
  stop_daemons
  # The watcher, unless it is what runs this (its shell may have exec'd this script).
  if pid_alive "$dir/watcher.pid"; then
    local watcher
    watcher="$(cat "$dir/watcher.pid")"
    [ "$watcher" = "$$" ] || [ "$watcher" = "$PPID" ] || kill "$watcher" 2>/dev/null || true
  fi
  [ -n "$run" ] && rm -rf "$run"
  rm -rf "$dir"
  echo "slurm-local: stopped"
}

status() {
  [ -f "$conf" ] && pid_alive "$dir/slurmctld.pid" || { echo "slurm-local: not running"; return 1; }
  SLURM_CONF="$conf" sinfo
}

case "${1:-}" in
  start) shift; start "$@" ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: $0 start [--watch PID|parent]|status|env|stop" >&2; exit 2 ;;
esac
