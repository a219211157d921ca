#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, to try (and test) pba-bench's hydra/launcher=slurm.
#   bash scripts/local_slurm.sh start    # install Debian's slurm + munge if missing, write the config, start
#   bash scripts/local_slurm.sh status   # which daemons run; sinfo
#   bash scripts/local_slurm.sh stop     # stop the daemons that start started (by their pid files)
# Needs root (apt-get, the daemons). Safe to run twice: start leaves running daemons alone, stop
# leaves stopped ones. It writes /etc/slurm/slurm.conf and slurmdbd.conf only if absent or
# written by this script, so a real cluster's config is never touched. Accounting runs (slurmdbd
# on a local MariaDB), because submitit reads every job's state with sacct: without it each poll
# prints "Bypassing sacct error", and a job that Slurm kills is never seen to end.
set -euo pipefail
STATE=${PBA_SLURM_STATE:-/var/tmp/pba-slurm}
CONF=/etc/slurm/slurm.conf
DBD_CONF=/etc/slurm/slurmdbd.conf
PACKAGES="slurmctld slurmd slurm-client slurmdbd munge mariadb-server"
MARK="# written by pba-bench scripts/local_slurm.sh"

running() {  # running NAME PIDFILE: the pid file names a live process called NAME (not a zombie, not a reused pid)
  local pid
  pid=$(cat "$2" 2>/dev/null) || return 1
  [ -n "$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$1" ] \
    && [ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" != Z ]
}

install_packages() {
  local tool missing=""
  for tool in slurmctld slurmd slurmdbd sbatch munged mariadbd; do
    command -v "$tool" >/dev/null || missing=1
  done
  [ -n "$missing" ] || return 0
  echo "local_slurm: installing $PACKAGES (Debian packages)"
  apt-get update -qq
  # shellcheck disable=SC2086
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $PACKAGES >/dev/null
}

write_config() {
  local f
  for f in "$CONF" "$DBD_CONF"; do
    if [ -f "$f" ] && ! grep -qF "$MARK" "$f"; then
      echo "local_slurm: $f exists and was not written by this script: leaving it (and this machine) alone" >&2
      exit 1
    fi
  done
  local cpus mem_mb
  cpus=$(nproc)
  mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))  # leave 1 GiB to the system
  mkdir -p "$STATE/ctld" "$STATE/d" /etc/slurm
  cat > "$CONF" <<EOF
$MARK
ClusterName=pba
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=1
JobAcctGatherParams=OverMemoryKill
NodeName=localhost CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  cat > "$DBD_CONF" <<EOF
$MARK
AuthType=auth/munge
DbdHost=localhost
SlurmUser=root
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=slurm
StoragePass=pba-local
StorageLoc=slurm_acct_db
PidFile=$STATE/slurmdbd.pid
LogFile=$STATE/slurmdbd.log
EOF
  chmod 600 "$DBD_CONF"
}

wait_for() {  # wait_for WHAT COMMAND...: up to 30 s for COMMAND to succeed
  local what=$1
  shift
  for _ in $(seq 1 60); do
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.5
  done
  echo "local_slurm: $what did not come up; see the logs in $STATE" >&2
  exit 1
}

start_database() {
  mkdir -p /run/mysqld
  chown mysql:mysql /run/mysqld
  if ! running mariadbd /run/mysqld/mysqld.pid; then
    (nohup mariadbd --user=mysql --pid-file=/run/mysqld/mysqld.pid >"$STATE/mariadb.log" 2>&1 &)
  fi
  wait_for "MariaDB" mariadb -e "SELECT 1"
  mariadb -e "CREATE DATABASE IF NOT EXISTS slurm_acct_db;
    CREATE USER IF NOT EXISTS 'slurm'@'localhost' IDENTIFIED BY 'pba-local';
    ALTER USER 'slurm'@'localhost' IDENTIFIED BY 'pba-local';
    GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost'; FLUSH PRIVILEGES;"
}

start() {
  install_packages
  write_config
  mkdir -p /run/munge
  chown munge:munge /run/munge
  if ! running munged /run/munge/munged.pid; then
    runuser -u munge -- munged
  fi
  start_database
  if ! running slurmdbd "$STATE/slurmdbd.pid"; then
    slurmdbd
  fi
  wait_for "slurmdbd" sacctmgr -n list cluster
  sacctmgr -i -Q add cluster pba >/dev/null 2>&1 || true  # already there on a second start
  if ! running slurmctld "$STATE/slurmctld.pid"; then
    slurmctld
  fi
  if ! running slurmd "$STATE/slurmd.pid"; then
    slurmd -N localhost
  fi
  for _ in $(seq 1 60); do  # the node registers within a few seconds
    if sinfo -h -o "%T" 2>/dev/null | grep -qE "^(idle|mixed|allocated)"; then
      echo "local_slurm: running ($(sinfo -h -o '%P %D node(s) %c CPUs %m MB %T'))"
      return
    fi
    sleep 1
  done
  echo "local_slurm: the node did not come up; see $STATE/slurmctld.log and $STATE/slurmd.log" >&2
  exit 1
}

stop_pid() {  # stop_pid NAME PIDFILE
  if running "$1" "$2"; then
    kill "$(cat "$2")"
    for _ in $(seq 1 50); do running "$1" "$2" || break; sleep 0.1; done
    echo "local_slurm: stopped $1"
  fi
}

stop() {
  stop_pid slurmd "$STATE/slurmd.pid"
  stop_pid slurmctld "$STATE/slurmctld.pid"
  stop_pid slurmdbd "$STATE/slurmdbd.pid"
  stop_pid mariadbd /run/mysqld/mysqld.pid
  stop_pid munged /run/munge/munged.pid
}

status() {
  for pair in "munged:/run/munge/munged.pid" "mariadbd:/run/mysqld/mysqld.pid" "slurmdbd:$STATE/slurmdbd.pid" \
      "slurmctld:$STATE/slurmctld.pid" "slurmd:$STATE/slurmd.pid"; do
    if running "${pair%%:*}" "${pair#*:}"; then echo "${pair%%:*}: running"; else echo "${pair%%:*}: stopped"; fi
  done
  sinfo 2>/dev/null || true
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) echo "usage: bash scripts/local_slurm.sh start|stop|status" >&2; exit 2 ;;
esac
