#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, for the tests of `formation sweep --slurm`
# and for trying a sweep on a laptop as it would run on a cluster. Debian's slurm-wlm and
# munge, daemons as root, every file under one state directory, ports picked free.
#   tools/slurm_local.sh start    installs what is missing, starts munged, slurmctld, slurmd
#                                 and waits for the node; prints `export SLURM_CONF=...`
#   tools/slurm_local.sh status   sinfo and squeue of the running cluster
#   tools/slurm_local.sh stop     stops the daemons (jobs still running are killed)
# State directory: $FORMATION_SLURM_DIR (default /tmp/formation-slurm).
set -euo pipefail

dir=${FORMATION_SLURM_DIR:-/tmp/formation-slurm}
conf=$dir/slurm.conf
command=${1:-}

die() {
  echo "slurm_local: $*" >&2
  for log in "$dir"/log/*.log; do
    [ -s "$log" ] && { echo "--- last lines of $log:" >&2; tail -n 15 "$log" >&2; }
  done
  exit 1
}

stop_daemon() {  # pid file, name
  [ -f "$1" ] || return 0
  local pid
  pid=$(cat "$1" 2>/dev/null || true)
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$1"
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

case "$command" in
  start)
    [ "$(id -u)" -eq 0 ] || die "start needs root (slurmd runs jobs as their users; try sudo)"
    missing=()
    for package in slurm-wlm munge python3; do
      dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" \
        || missing+=("$package")
    done
    if [ ${#missing[@]} -gt 0 ]; then
      echo "slurm_local: installing ${missing[*]}" >&2
      # munge's post-install script makes its key as the munge user (su munge -c mungekey),
      # which fails in containers and sandboxes that cannot switch users; with a key already
      # there it only sets the key's owner. This cluster uses its own key, not this one.
      if [ ! -e /etc/munge/munge.key ]; then
        mkdir -p /etc/munge
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
        chmod 400 /etc/munge/munge.key
      fi
      export DEBIAN_FRONTEND=noninteractive
      apt-get update -q >/dev/null
      apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
    fi
    if [ -f "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null; then
      echo "export SLURM_CONF=$conf"
      exit 0
    fi
    mkdir -p "$dir"/{munge,state,spool,log}
    chmod 700 "$dir/munge"
    [ -f "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key" 2>/dev/null \
      || dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 600 "$dir/munge/munge.key"
    socket=$dir/munge/munge.socket
    munged --force --socket="$socket" --key-file="$dir/munge/munge.key" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
      --seed-file="$dir/munge/munged.seed"
    host=$(hostname -s)
    cat > "$conf" <<CONF
# Written by tools/slurm_local.sh: one node, everything under $dir.
ClusterName=formation-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
    # slurmd loads a cgroup plugin even when nothing uses cgroups; v1 over an empty directory
    # keeps it from requiring a mounted /sys/fs/cgroup (absent in containers and sandboxes).
    mkdir -p "$dir/cgroup"
    printf 'CgroupPlugin=cgroup/v1\nCgroupMountpoint=%s\n' "$dir/cgroup" > "$dir/cgroup.conf"
    export SLURM_CONF=$conf
    slurmctld -f "$conf" || die "slurmctld did not start; see $dir/log/slurmctld.log"
    slurmd -f "$conf" || die "slurmd did not start; see $dir/log/slurmd.log"
    for _ in $(seq 100); do
      state=$(sinfo -h -o %T 2>/dev/null | head -1 || true)
      case "$state" in idle*|mixed*|allocated*) break ;; esac
      sleep 0.2
    done
    case "$state" in
      idle*|mixed*|allocated*) ;;
      *) die "the node did not come up (state '$state'); see $dir/log/" ;;
    esac
    echo "slurm_local: cluster up, node $host ($(nproc) CPUs), state in $dir" >&2
    echo "export SLURM_CONF=$conf"
    ;;
  stop)
    stop_daemon "$dir/slurmd.pid"
    stop_daemon "$dir/slurmctld.pid"
    stop_daemon "$dir/munge/munged.pid"
    echo "slurm_local: stopped" >&2
    ;;
  status)
    [ -f "$conf" ] || die "no cluster in $dir (tools/slurm_local.sh start)"
    export SLURM_CONF=$conf
    sinfo && squeue
    ;;
  *)
    echo "usage: $0 start|status|stop   (state in \$FORMATION_SLURM_DIR, default /tmp/formation-slurm)" >&2
    exit 2
    ;;
esac
