#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on loopback, for trying `softpath sweep --slurm` and for
# the cluster test (tests/cluster/test_slurm_sweep.sh). No systemd, no cgroups, no accounting:
# munged with its own key and socket, slurmctld and slurmd in the foreground as background
# processes, everything (config, state, logs, pid files) under one private directory.
#
#   scripts/slurm-local.sh start DIR    # prints `export SLURM_CONF=DIR/slurm.conf`
#   scripts/slurm-local.sh stop DIR     # cancels the jobs, stops the daemons, waits for them
#
# Needs Debian's slurm-wlm and munge (scripts/install-deps.sh). Slurm's ports 6817 (slurmctld)
# and 6818 (slurmd) exist once per host: `start` fails when something listens on them already.
# Exit codes: 0 done, 1 the cluster did not come up (its logs are printed), 2 bad usage or
# missing programs, 3 the ports are taken.
set -euo pipefail

usage() {
  echo "usage: $0 start|stop DIR" >&2
  exit 2
}
[ $# -eq 2 ] || usage
cmd=$1
dir=$2
case "$cmd" in start | stop) ;; *) usage ;; esac
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)

CTLD_PORT=6817
SLURMD_PORT=6818
START_TIMEOUT=${SLURM_LOCAL_START_TIMEOUT:-30}

alive() { [ -n "${1:-}" ] && kill -0 "$1" 2>/dev/null; }
# The pid recorded in DIR/run/NAME.pid while a process named NAME runs under it, else nothing:
# a pid file left by an earlier cluster may name a pid that another program got since.
daemon_pid() {
  local pid
  pid=$(cat "$dir/run/$1.pid" 2>/dev/null || true)
  case "$pid" in '' | *[!0-9]*) return 0 ;; esac
  [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$1" ] && echo "$pid" || true
}

port_in_use() {
  # Any socket listening on the port, on any address (ss lists them as *:PORT or ADDR:PORT).
  if command -v ss >/dev/null; then
    ss -Hltn "sport = :$1" 2>/dev/null | grep -q .
  else
    (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
  fi
}

show_logs() {
  for f in "$dir"/log/*.log; do
    [ -f "$f" ] || continue
    echo "---- $f (last 20 lines)" >&2
    tail -n 20 "$f" >&2
  done
}

# Waits up to $2 seconds for pid $1 to end; 0 when it did. By the clock, not by a count of
# sleeps: on a loaded machine each round takes far longer than its sleep.
wait_gone() {
  local pid=$1 deadline=$((SECONDS + $2))
  while alive "$pid" && [ $SECONDS -le "$deadline" ]; do
    sleep 0.1
  done
  ! alive "$pid"
}

stop_cluster() {
  export SLURM_CONF="$dir/slurm.conf"
  local ctld slurmd munged
  ctld=$(daemon_pid slurmctld)
  slurmd=$(daemon_pid slurmd)
  munged=$(daemon_pid munged)
  if alive "$ctld"; then
    # Jobs first, so that no slurmstepd or job process outlives the daemons.
    # Each client command is bounded: against a controller that is going down they would
    # retry for MessageTimeout (10 s) each.
    timeout 5 scancel --quiet --full -u "$(id -un)" 2>/dev/null || true
    local deadline=$((SECONDS + 5))
    while [ $SECONDS -le $deadline ] && alive "$ctld" && [ -n "$(timeout 2 squeue -h -o %i 2>/dev/null)" ]; do
      sleep 0.1
    done
    alive "$ctld" && timeout 5 scontrol shutdown >/dev/null 2>&1 || true
    wait_gone "$ctld" 10 || true
  fi
  # slurmd ends with the controller's shutdown; without a controller it is told directly.
  for pid in $ctld $slurmd; do
    if alive "$pid"; then
      kill -TERM "$pid" 2>/dev/null || true
      wait_gone "$pid" 5 || kill -KILL "$pid" 2>/dev/null || true
    fi
  done
  # Job steps and job processes whose slurmd is gone (only after a failed shutdown): they carry
  # this cluster's SLURM_CONF in their environment (slurmstepd from slurmd, jobs from sbatch).
  # This script and the shells that started it may carry it too: they are spared.
  local spare=" " p=$$
  while [ -n "$p" ] && [ "$p" != 0 ]; do
    spare="$spare$p "
    p=$(awk '/^PPid:/ {print $2}' "/proc/$p/status" 2>/dev/null || true)
  done
  # One grep over every environment: a tr and a grep per process take seconds on a busy host.
  local env pid
  for env in $(grep -lzxF "SLURM_CONF=$dir/slurm.conf" /proc/[0-9]*/environ 2>/dev/null); do
    pid=${env#/proc/}
    pid=${pid%/environ}
    case "$spare" in *" $pid "*) continue ;; esac
    if grep -qz '^SLURM_JOB_ID=' "$env" 2>/dev/null || [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = slurmstepd ]; then
      kill -KILL "$pid" 2>/dev/null || true
    fi
  done
  if alive "$munged"; then
    kill -TERM "$munged" 2>/dev/null || true
    wait_gone "$munged" 5 || kill -KILL "$munged" 2>/dev/null || true
  fi
  local left=""
  for pid in $ctld $slurmd $munged; do
    alive "$pid" && left="$left $pid"
  done
  if [ -n "$left" ]; then
    echo "slurm-local: processes still running:$left" >&2
    return 1
  fi
  rm -f "$dir"/run/*.pid
  return 0
}

if [ "$cmd" = stop ]; then
  stop_cluster
  exit $?
fi

# ------------------------------------------------------------------------------------- start
for prog in munged mungekey slurmctld slurmd scontrol sinfo squeue sbatch; do
  if ! command -v "$prog" >/dev/null && [ ! -x "/usr/sbin/$prog" ]; then
    echo "slurm-local: $prog not found: install slurm-wlm and munge (scripts/install-deps.sh)" >&2
    exit 2
  fi
done
PATH=$PATH:/usr/sbin
for port in $CTLD_PORT $SLURMD_PORT; do
  if port_in_use "$port"; then
    echo "slurm-local: port $port is in use (another Slurm on this host?): slurmctld needs $CTLD_PORT and slurmd $SLURMD_PORT; stop it first" >&2
    command -v ss >/dev/null && ss -Hltnp "sport = :$port" 2>/dev/null | sed 's/^/  held by: /' >&2
    exit 3
  fi
done
if [ -n "$(daemon_pid slurmctld)$(daemon_pid slurmd)$(daemon_pid munged)" ]; then
  echo "slurm-local: a cluster from $dir runs already (or part of one): $0 stop $dir" >&2
  exit 2
fi

umask 022  # munged refuses a socket directory that others cannot traverse
mkdir -p "$dir/munge" "$dir/run" "$dir/log" "$dir/state" "$dir/spool"
chmod 755 "$dir" "$dir/munge"
rm -f "$dir"/log/*.log
user=$(id -un)
host=$(hostname -s)
[ -f "$dir/munge.key" ] || mungekey --create --keyfile="$dir/munge.key" --bits=1024
chmod 400 "$dir/munge.key"

# munged forks and writes its pid file; --force because the private directory may sit under a
# sticky, world-writable /tmp, which it would otherwise refuse.
munged --force --key-file="$dir/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/run/munged.seed" \
  --num-threads=2 || {
  echo "slurm-local: munged did not start" >&2
  show_logs
  exit 1
}

# Bind to loopback only when the host name resolves there (Debian's /etc/hosts does).
comm=""
addr=$(getent ahostsv4 "$host" 2>/dev/null | awk 'NR == 1 {print $1}')
case "$addr" in 127.*) comm="CommunicationParameters=NoCtldInAddrAny,NoInAddrAny" ;; esac
cpus=$(nproc)

cat >"$dir/slurm.conf" <<EOF
# Written by scripts/slurm-local.sh: a single-node cluster on loopback.
ClusterName=softpath-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
$comm
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.own.pid
SlurmdPidFile=$dir/run/slurmd.own.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"

# Foreground daemons as background processes: their pids are known, nothing daemonizes.
slurmctld -D -c -f "$SLURM_CONF" >>"$dir/log/slurmctld.out" 2>&1 </dev/null &
echo $! >"$dir/run/slurmctld.pid"
slurmd -D -f "$SLURM_CONF" >>"$dir/log/slurmd.out" 2>&1 </dev/null &
echo $! >"$dir/run/slurmd.pid"

# Up when the node is idle.
deadline=$((SECONDS + START_TIMEOUT))
state=""
while [ $SECONDS -lt $deadline ]; do
  for name in slurmctld slurmd; do
    if [ -z "$(daemon_pid $name)" ]; then
      echo "slurm-local: $name exited during start" >&2
      show_logs
      stop_cluster || true
      exit 1
    fi
  done
  # Bounded: against a controller that died meanwhile sinfo would retry for 10 s.
  state=$(timeout 5 sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
if [ "$state" != idle ]; then
  echo "slurm-local: node $host not idle after ${START_TIMEOUT}s (state '${state}')" >&2
  show_logs
  stop_cluster || true
  exit 1
fi
echo "export SLURM_CONF=$SLURM_CONF"
