# A throw-away single-node Slurm on this machine, for tests (sourced).
#   slurm_up DIR   munged with a fresh key, slurmctld and slurmd from a
#                  generated slurm.conf (localhost, non-default ports, state
#                  under DIR, no cgroups: proctrack/linuxproc, task/none, no
#                  accounting); exports SLURM_CONF; waits for the node idle.
#   slurm_down     cancels every job, stops the daemons (by their pid files)
#                  and munged.
# Needs root (slurmd runs jobs as their users) and Debian's slurmctld, slurmd,
# munge. Returns 77 (ctest's skip) when they are missing.

slurm_up() {
  SLURM_DIR=$1
  for t in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
    command -v "$t" >/dev/null || { echo "slurm-local: $t not installed (make deps)"; return 77; }
  done
  [ "$(id -u)" = 0 ] || { echo "slurm-local: needs root (slurmd)"; return 77; }
  mkdir -p "$SLURM_DIR"/{munge,state,spool,log}
  chmod 700 "$SLURM_DIR/munge"
  mungekey -c -k "$SLURM_DIR/munge/munge.key" -b 1024 || return 1
  chmod 400 "$SLURM_DIR/munge/munge.key"
  munged -f -S "$SLURM_DIR/munge/sock" --key-file="$SLURM_DIR/munge/munge.key" \
    --log-file="$SLURM_DIR/log/munged.log" --pid-file="$SLURM_DIR/munge/munged.pid" \
    --seed-file="$SLURM_DIR/munge/seed" || return 1
  local host port
  host=$(hostname -s)
  port=$((20000 + $$ % 20000))
  cat >"$SLURM_DIR/slurm.conf" <<EOF
ClusterName=tqtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SLURM_DIR/munge/sock
CredType=cred/munge
StateSaveLocation=$SLURM_DIR/state
SlurmdSpoolDir=$SLURM_DIR/spool
SlurmctldPidFile=$SLURM_DIR/slurmctld.pid
SlurmdPidFile=$SLURM_DIR/slurmd.pid
SlurmctldLogFile=$SLURM_DIR/log/slurmctld.log
SlurmdLogFile=$SLURM_DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=600
InactiveLimit=0
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=tq Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$SLURM_DIR/slurm.conf
  slurmctld -i || return 1
  slurmd || return 1
  local i
  for i in $(seq 1 60); do
    [ "$(sinfo -h -o %t 2>/dev/null)" = idle ] && return 0
    sleep 0.5
  done
  echo "slurm-local: the node did not come up idle:"; sinfo; tail -5 "$SLURM_DIR"/log/*.log
  return 1
}

# Waits until no job is queued or running (at most $1 seconds).
slurm_wait_idle() {
  local i
  for i in $(seq 1 $(($1 * 2))); do
    [ -z "$(squeue -h -o %i)" ] && return 0
    sleep 0.5
  done
  echo "slurm-local: jobs still queued after $1 s:"; squeue
  return 1
}

slurm_down() {
  [ -n "${SLURM_DIR:-}" ] || return 0
  scancel --user=root 2>/dev/null
  local f pid
  for f in slurmd.pid slurmctld.pid munge/munged.pid; do
    pid=$(cat "$SLURM_DIR/$f" 2>/dev/null) || continue
    kill "$pid" 2>/dev/null
    for _ in $(seq 1 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -9 "$pid" 2>/dev/null
  done
  return 0
}
