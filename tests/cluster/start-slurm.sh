#!/usr/bin/env bash
# A real one-node SLURM cluster on this machine, for the workflow's cluster route
# (workflow/profiles/slurm): munge, MariaDB with the accounting database, slurmdbd, slurmctld
# and slurmd, all started by this script and stopped by it on exit, by their process ids.
#
#   tests/cluster/start-slurm.sh -- COMMAND [ARGS...]
#
# starts the cluster, runs COMMAND with SLURM_CONF pointing at it (sbatch, squeue, sacct and
# Snakemake's SLURM executor then use this cluster), and stops every daemon when COMMAND ends
# (or on an error or a signal). Its exit status is COMMAND's.
#
# Everything lives under one directory (WRINKLE_SLURM_DIR, default /tmp/wrinkle-slurm): the
# configuration, the munge key, the database, the spools, the logs. Nothing under /etc is
# written and no system service is started; the Debian packages are installed when missing
# (slurmctld slurmd slurm-client slurmdbd munge mariadb-server; needs root and apt).
# Daemons run as root (SlurmUser=root) with ProctrackType=proctrack/linuxproc and
# TaskPlugin=task/none: a container without a cgroup hierarchy runs them. Job accounting is
# gathered from /proc (jobacct_gather/linux), so sacct reports MaxRSS and Elapsed, and a job
# above its --mem is killed (JobAcctGatherParams=OverMemoryKill).
set -euo pipefail

if [ "${1:-}" != "--" ] || [ $# -lt 2 ]; then
  echo "usage: $0 -- COMMAND [ARGS...]" >&2
  exit 2
fi
shift
if [ "$(id -u)" -ne 0 ]; then
  echo "$0: needs root (it starts the SLURM daemons)" >&2
  exit 2
fi

DIR=${WRINKLE_SLURM_DIR:-/tmp/wrinkle-slurm}
CLUSTER=wrinkle
HOST=$(hostname -s)
CPUS=$(nproc)
# leave 1 GiB to the system and the daemons
MEM_MB=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024))
DB_PORT=${WRINKLE_SLURM_DB_PORT:-33061}
CTLD_PORT=${WRINKLE_SLURM_CTLD_PORT:-16817}
SLURMD_PORT=$((CTLD_PORT + 1))
DBD_PORT=$((CTLD_PORT + 2))
DB_PASS=wrinkle-local-only

install_missing() {
  local missing=()
  for cmd in slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client slurmdbd:slurmdbd \
    munged:munge mariadbd:mariadb-server; do
    command -v "${cmd%%:*}" > /dev/null 2>&1 || missing+=("${cmd#*:}")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "start-slurm: installing ${missing[*]}" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      "${missing[@]}" > "$DIR/log/apt.log" 2>&1 || {
      apt-get update -qq > /dev/null 2>&1
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        "${missing[@]}" > "$DIR/log/apt.log" 2>&1
    }
    # the packages' own services are not this cluster's: stop any they started
    for svc in munge mariadb slurmdbd slurmctld slurmd; do
      if command -v systemctl > /dev/null 2>&1; then systemctl stop "$svc" > /dev/null 2>&1 || true; fi
      if command -v service > /dev/null 2>&1; then service "$svc" stop > /dev/null 2>&1 || true; fi
    done
  fi
}

PIDS=()
stop_all() {
  local status=$?
  # slurmd, slurmctld, slurmdbd, mariadb, munged: the reverse of the start order
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    kill "${PIDS[i]}" 2> /dev/null || true
  done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 1 50); do
      kill -0 "$pid" 2> /dev/null || break
      sleep 0.2
    done
    kill -9 "$pid" 2> /dev/null || true
  done
  return $status
}
trap stop_all EXIT
trap 'exit 130' INT TERM

wait_for() { # wait_for SECONDS WHAT COMMAND...: until COMMAND succeeds
  local secs=$1 what=$2
  shift 2
  for _ in $(seq 1 $((secs * 5))); do
    if timeout 10 "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.2
  done
  echo "start-slurm: $what did not come up within ${secs} s (logs: $DIR/log)" >&2
  return 1
}

mkdir -p "$DIR"/{etc,log,run,munge,db,spool/ctld,spool/d}
install_missing

# --- munge ----------------------------------------------------------------------------------
if [ ! -s "$DIR/munge/munge.key" ]; then
  dd if=/dev/urandom bs=1 count=1024 of="$DIR/munge/munge.key" status=none
fi
chmod 711 "$DIR/munge" # the socket is reached by path, the key is not readable
chmod 400 "$DIR/munge/munge.key"
MUNGE_SOCKET=$DIR/munge/munge.socket
munged --force --foreground --key-file="$DIR/munge/munge.key" --socket="$MUNGE_SOCKET" \
  --pid-file="$DIR/run/munged.pid" --log-file="$DIR/log/munged.log" \
  --seed-file="$DIR/munge/munge.seed" > "$DIR/log/munged.out" 2>&1 &
PIDS+=($!)
wait_for 20 munged munge --socket="$MUNGE_SOCKET" -n

# --- MariaDB and the accounting database ------------------------------------------------------
if [ ! -d "$DIR/db/mysql" ]; then
  mariadb-install-db --user=root --datadir="$DIR/db" --auth-root-authentication-method=socket \
    --skip-test-db > "$DIR/log/mariadb-install.log" 2>&1
fi
mariadbd --user=root --datadir="$DIR/db" --socket="$DIR/run/mysql.sock" \
  --pid-file="$DIR/run/mysqld.pid" --bind-address=127.0.0.1 --port="$DB_PORT" \
  --log-error="$DIR/log/mariadb.log" --innodb-buffer-pool-size=64M > "$DIR/log/mariadb.out" 2>&1 &
PIDS+=($!)
wait_for 60 MariaDB mariadb --socket="$DIR/run/mysql.sock" -e "select 1"
mariadb --socket="$DIR/run/mysql.sock" <<SQL
create database if not exists slurm_acct_db;
create user if not exists 'slurm'@'127.0.0.1' identified by '$DB_PASS';
create user if not exists 'slurm'@'localhost' identified by '$DB_PASS';
grant all on slurm_acct_db.* to 'slurm'@'127.0.0.1';
grant all on slurm_acct_db.* to 'slurm'@'localhost';
flush privileges;
SQL

# --- configuration ---------------------------------------------------------------------------
cat > "$DIR/etc/slurmdbd.conf" <<EOF
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
DbdHost=localhost
DbdPort=$DBD_PORT
SlurmUser=root
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort=$DB_PORT
StorageUser=slurm
StoragePass=$DB_PASS
StorageLoc=slurm_acct_db
LogFile=$DIR/log/slurmdbd.log
PidFile=$DIR/run/slurmdbd.pid
EOF
chmod 600 "$DIR/etc/slurmdbd.conf"

cat > "$DIR/etc/slurm.conf" <<EOF
ClusterName=$CLUSTER
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
StateSaveLocation=$DIR/spool/ctld
SlurmdSpoolDir=$DIR/spool/d
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=5
JobAcctGatherParams=OverMemoryKill
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
AccountingStoragePort=$DBD_PORT
# for the connections to slurmdbd, the munge socket is given here (not by AuthInfo)
AccountingStoragePass=$MUNGE_SOCKET
AccountingStorageEnforce=associations
AccountingStoreFlags=job_comment
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
InactiveLimit=0
KillWait=10
MinJobAge=600
SlurmctldTimeout=60
SlurmdTimeout=120
Waittime=0
NodeName=$HOST CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=main Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$DIR/etc/slurm.conf
# Snakemake's jobstep executor runs each job through a nested srun with every SLURM_*
# variable but the job's identity removed (snakemake-executor-plugin-slurm issue 164): the
# client commands find this cluster's configuration through these wrappers on PATH instead
mkdir -p "$DIR/bin"
for cmd in srun sbatch squeue sacct scancel sinfo scontrol sacctmgr; do
  real=$(command -v "$cmd")
  printf '#!/bin/sh\nSLURM_CONF=%s exec %s "$@"\n' "$SLURM_CONF" "$real" > "$DIR/bin/$cmd"
  chmod 755 "$DIR/bin/$cmd"
done
export PATH=$DIR/bin:$PATH

# --- the daemons -------------------------------------------------------------------------------
# slurmdbd reads slurmdbd.conf beside $SLURM_CONF
slurmdbd -D > "$DIR/log/slurmdbd.out" 2>&1 &
PIDS+=($!)
wait_for 60 slurmdbd sacctmgr -n list cluster
sacctmgr -i add cluster "$CLUSTER" > /dev/null 2>&1 || true
sacctmgr -i add account "$CLUSTER" Cluster="$CLUSTER" Description=wrinkle Organization=wrinkle \
  > /dev/null 2>&1 || true
sacctmgr -i add user root Account="$CLUSTER" Cluster="$CLUSTER" > /dev/null 2>&1 || true

slurmctld -D -f "$SLURM_CONF" > "$DIR/log/slurmctld.out" 2>&1 &
PIDS+=($!)
wait_for 60 slurmctld scontrol ping
slurmd -D -f "$SLURM_CONF" -N "$HOST" > "$DIR/log/slurmd.out" 2>&1 &
PIDS+=($!)
wait_for 60 "the node ($HOST idle in sinfo)" bash -c 'sinfo -h -N -o %t | grep -qx idle'
echo "start-slurm: cluster $CLUSTER up: $HOST, $CPUS CPUs, $MEM_MB MB; SLURM_CONF=$SLURM_CONF" >&2

# --- the command ---------------------------------------------------------------------------
set +e
"$@"
status=$?
set -e
exit $status
