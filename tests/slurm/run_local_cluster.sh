#!/usr/bin/env bash
# Run the gearstudy workflow through snakemake-executor-plugin-slurm on a
# throw-away one-node SLURM cluster on this machine.
#
#   sudo tests/slurm/run_local_cluster.sh WORKDIR CONFIGFILE [extra snakemake args...]
#
# WORKDIR    directory holding Snakefile, workflow/ (with workflow/profiles/slurm)
#            and config/; snakemake runs there.
# CONFIGFILE passed to --configfile (relative to WORKDIR or absolute).
#
# What it does (Debian/Ubuntu, as root):
#   1. apt-get install slurm-wlm munge (skipped when already installed);
#   2. writes /etc/slurm/slurm.conf for one node (this host, CPUs=$(nproc),
#      RealMemory = total memory minus a margin, no accounting database);
#   3. creates /etc/munge/munge.key if missing, starts munged, slurmctld and
#      slurmd in the foreground of background jobs, records their pids and
#      stops exactly those pids when the script exits;
#   4. waits until sinfo reports the node idle, then runs
#      snakemake --workflow-profile workflow/profiles/slurm --configfile CONFIGFILE \
#                --slurm-no-account --slurm-status-command squeue \
#                --slurm-init-seconds-before-status-checks 2 --max-threads $(nproc)
#      (--max-threads: a job asking for more CPUs than the node has would
#      never start; a local --cores N run caps threads the same way).
# The exit status is snakemake's. Safe to run repeatedly.
#
# Environment:
#   SNAKEMAKE                      snakemake executable (default: the one on PATH)
#   GEARSTUDY_SLURM_LOGDIR         daemon logs (default /var/log/gearstudy-slurm)
#   GEARSTUDY_SLURM_MEM_MARGIN_MB  memory kept back from SLURM (default: max(1024, 10%))
#   GEARSTUDY_SLURM_FORCE=1        overwrite an /etc/slurm/slurm.conf this script did not write
#
# The config must live at /etc/slurm/slurm.conf: SLURM_CONF set here does not
# reach the srun that the plugin runs inside each job.
set -euo pipefail

readonly MARKER="# written by gearstudy tests/slurm/run_local_cluster.sh"
readonly CONF=/etc/slurm/slurm.conf
readonly PARTITION=main   # must match slurm_partition in workflow/profiles/slurm/config.yaml

log() { printf '[run_local_cluster %(%H:%M:%S)T] %s\n' -1 "$*" >&2; }
die() { printf '[run_local_cluster] ERROR: %s\n' "$*" >&2; exit 2; }

[[ $# -ge 2 ]] || die "usage: $0 WORKDIR CONFIGFILE [extra snakemake args...]"
WORKDIR=$1
CONFIGFILE=$2
shift 2
[[ -d $WORKDIR ]] || die "WORKDIR '$WORKDIR' is not a directory"
WORKDIR=$(cd "$WORKDIR" && pwd)
[[ -f $WORKDIR/Snakefile || -f $WORKDIR/workflow/Snakefile ]] || die "no Snakefile in '$WORKDIR'"
[[ -f $WORKDIR/workflow/profiles/slurm/config.yaml ]] \
    || die "no workflow/profiles/slurm/config.yaml in '$WORKDIR'"
( cd "$WORKDIR" && [[ -f $CONFIGFILE ]] ) || die "config file '$CONFIGFILE' not found (relative to $WORKDIR)"

[[ $(id -u) -eq 0 ]] || die "must run as root (it installs slurm-wlm/munge with apt-get and starts munged, slurmctld, slurmd); current uid is $(id -u)"

# One run at a time: a second run would share, and then stop, the first's daemons.
exec 9> /run/gearstudy-slurm.lock
if ! flock -n 9; then
    echo "[run_local_cluster] another run_local_cluster.sh is running; waiting for it" >&2
    flock 9
fi

SNAKEMAKE=${SNAKEMAKE:-$(command -v snakemake || true)}
[[ -n $SNAKEMAKE && -x $SNAKEMAKE ]] \
    || die "snakemake not found: put it on PATH or set SNAKEMAKE=/path/to/venv/bin/snakemake"
# Jobs inherit this environment (sbatch --export=ALL): make the venv's
# python/gearstudy the first ones on PATH inside jobs too.
export PATH="$(dirname "$SNAKEMAKE"):$PATH"

LOGDIR=${GEARSTUDY_SLURM_LOGDIR:-/var/log/gearstudy-slurm}
mkdir -p "$LOGDIR"

# --------------------------------------------------------------------------
# 1. packages
# --------------------------------------------------------------------------
have_slurm() {
    local b
    for b in slurmctld slurmd slurmstepd sbatch srun squeue sinfo scontrol munged munge unmunge mungekey; do
        command -v "$b" >/dev/null 2>&1 || return 1
    done
}

if have_slurm; then
    log "slurm-wlm and munge already installed"
else
    command -v apt-get >/dev/null 2>&1 \
        || die "apt-get not available: install slurm-wlm and munge (slurmctld, slurmd, munged) by hand"
    log "installing slurm-wlm and munge with apt-get (log: $LOGDIR/apt.log)"
    # Keep the package scripts from starting daemons with a default config.
    added_policy=0
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        added_policy=1
    fi
    apt_rc=0
    {
        apt-get update &&
        DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge
    } > "$LOGDIR/apt.log" 2>&1 || apt_rc=$?
    [[ $added_policy -eq 1 ]] && rm -f /usr/sbin/policy-rc.d
    if [[ $apt_rc -ne 0 ]]; then
        tail -n 20 "$LOGDIR/apt.log" >&2 || true
        die "apt-get install slurm-wlm munge failed (exit $apt_rc); full log in $LOGDIR/apt.log"
    fi
    have_slurm || die "slurm-wlm/munge installed but some binaries are still missing"
fi

# --------------------------------------------------------------------------
# 2. slurm.conf
# --------------------------------------------------------------------------
NODE=$(hostname -s)
CPUS=$(nproc)
MEM_TOTAL_MB=$(free -m | awk '/^Mem:/ {print $2}')
MARGIN_MB=${GEARSTUDY_SLURM_MEM_MARGIN_MB:-$(( MEM_TOTAL_MB / 10 > 1024 ? MEM_TOTAL_MB / 10 : 1024 ))}
REAL_MEM_MB=$(( MEM_TOTAL_MB - MARGIN_MB ))
(( REAL_MEM_MB > 0 )) || die "total memory ${MEM_TOTAL_MB} MB is below the margin ${MARGIN_MB} MB"

if [[ -f $CONF ]] && ! grep -qxF "$MARKER" "$CONF" && [[ ${GEARSTUDY_SLURM_FORCE:-0} != 1 ]]; then
    die "$CONF exists and was not written by this script; refusing to overwrite (set GEARSTUDY_SLURM_FORCE=1)"
fi

mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
new_conf=$(mktemp)
cat > "$new_conf" <<EOF
$MARKER
# One-node test cluster: node $NODE, $CPUS CPUs, ${REAL_MEM_MB} MB (of ${MEM_TOTAL_MB} MB).
ClusterName=gearstudy
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# No accounting database: sacct does not work, job states come from squeue,
# which keeps finished jobs for MinJobAge seconds.
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=300
ReturnToService=2
SlurmdParameters=config_overrides
InactiveLimit=0
KillWait=10
Waittime=0
SlurmctldTimeout=60
SlurmdTimeout=60
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$REAL_MEM_MB State=UNKNOWN
PartitionName=$PARTITION Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
if [[ -f $CONF ]] && cmp -s "$new_conf" "$CONF"; then
    rm -f "$new_conf"
else
    install -m 0644 "$new_conf" "$CONF"
    rm -f "$new_conf"
    log "wrote $CONF (node $NODE, CPUs=$CPUS, RealMemory=$REAL_MEM_MB)"
fi

# --------------------------------------------------------------------------
# 3. daemons
# --------------------------------------------------------------------------
STARTED_PIDS=()   # pids of the daemons this run started, in start order
STARTED_NAMES=()

stop_daemons() {
    local i pid name n
    for (( i=${#STARTED_PIDS[@]}-1; i>=0; i-- )); do
        pid=${STARTED_PIDS[$i]}
        name=${STARTED_NAMES[$i]}
        kill -0 "$pid" 2>/dev/null || continue
        log "stopping $name (pid $pid)"
        kill -TERM "$pid" 2>/dev/null || true
        for (( n=0; n<100; n++ )); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        if kill -0 "$pid" 2>/dev/null; then
            log "$name (pid $pid) ignored SIGTERM; sending SIGKILL"
            kill -KILL "$pid" 2>/dev/null || true
        fi
        wait "$pid" 2>/dev/null || true
    done
}
# cancel_jobs: on a cluster this script started, scancel every job left
# (after an interrupt), so that no slurmstepd outlives slurmd.
OWN_CTLD=0
cancel_jobs() {
    local ids n
    [[ $OWN_CTLD -eq 1 ]] || return 0
    ids=$(squeue -h -o '%A' 2>/dev/null || true)
    [[ -n $ids ]] || return 0
    log "cancelling leftover SLURM jobs: $(echo $ids)"
    scancel $ids 2>/dev/null || true
    for (( n=0; n<150; n++ )); do
        [[ -z $(squeue -h -t PD,R,CG,S -o '%A' 2>/dev/null) ]] && return 0
        sleep 0.2
    done
    log "jobs still listed by squeue after 30 s: $(squeue -h -o '%A %T' | tr '\n' ' ')"
}
on_exit() {
    local rc=$?
    trap - EXIT INT TERM
    if [[ -n ${SMK_PID:-} ]] && kill -0 "$SMK_PID" 2>/dev/null; then
        kill -INT "$SMK_PID" 2>/dev/null || true
        wait "$SMK_PID" 2>/dev/null || true
    fi
    cancel_jobs
    stop_daemons
    exit "$rc"
}
trap on_exit EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# start NAME CMD...: run CMD (a daemon in foreground mode) in the background.
start() {
    local name=$1
    shift
    "$@" >> "$LOGDIR/$name.out" 2>&1 9>&- &
    STARTED_PIDS+=("$!")
    STARTED_NAMES+=("$name")
    log "started $name (pid $!; output $LOGDIR/$name.out)"
}
# wait_for WHAT SECONDS CMD...: poll CMD every 0.2 s until it succeeds.
wait_for() {
    local what=$1 secs=$2 n
    shift 2
    for (( n=0; n<secs*5; n++ )); do
        "$@" >/dev/null 2>&1 && return 0
        sleep 0.2
    done
    die "timed out after ${secs}s waiting for $what (logs: $LOGDIR, /var/log/slurm)"
}
munge_ok() { munge -n | unmunge; }
ctld_ok() { scontrol ping | grep -q 'is UP'; }
running() { pgrep -x "$1" >/dev/null 2>&1; }   # detection only, never used to kill

# munge
if [[ ! -s /etc/munge/munge.key ]]; then
    log "creating /etc/munge/munge.key"
    mkdir -p /etc/munge
    mungekey --create --keyfile=/etc/munge/munge.key --force
fi
chown munge:munge /etc/munge/munge.key 2>/dev/null || true
chmod 0400 /etc/munge/munge.key
install -d -o munge -g munge -m 0755 /run/munge
install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
if munge_ok >/dev/null 2>&1; then
    log "munged already running; using it"
else
    # --force: start even if a stale socket from a killed munged is left behind.
    start munged setpriv --reuid=munge --regid=munge --init-groups munged --foreground --force
    wait_for munged 20 munge_ok
fi

# slurmctld
if running slurmctld; then
    log "slurmctld already running; using it"
else
    start slurmctld slurmctld -D -f "$CONF"
    OWN_CTLD=1
fi
wait_for slurmctld 30 ctld_ok

# slurmd
if running slurmd; then
    log "slurmd already running; using it"
else
    start slurmd slurmd -D -N "$NODE" -f "$CONF"
fi

node_state() { sinfo -h -N -n "$NODE" -o '%T' 2>/dev/null | head -n1; }
log "waiting for node $NODE to become idle"
for (( n=0; ; n++ )); do
    state=$(node_state || true)
    case $state in
        idle|mixed|allocated) break ;;
        down*|drain*|fail*)
            # left over from an earlier, unclean stop
            scontrol update NodeName="$NODE" State=RESUME >/dev/null 2>&1 || true ;;
    esac
    (( n < 300 )) || die "node $NODE not idle after 60 s (state '${state}'); see /var/log/slurm/slurmd.log"
    sleep 0.2
done
log "node $NODE is $state"
sinfo >&2

# --------------------------------------------------------------------------
# 4. the workflow
# --------------------------------------------------------------------------
cd "$WORKDIR"
cmd=("$SNAKEMAKE"
     --workflow-profile workflow/profiles/slurm
     --configfile "$CONFIGFILE"
     --slurm-no-account
     --slurm-status-command squeue
     --slurm-init-seconds-before-status-checks 2
     --max-threads "$CPUS"
     "$@")
log "running in $WORKDIR: ${cmd[*]}"
t0=$SECONDS
# snakemake runs in the background so that a SIGINT/SIGTERM sent to this
# script reaches it at once instead of after it finished. It is sent SIGINT
# either way: on SIGINT snakemake scancels its jobs, on SIGTERM it would wait
# for them. (A background job of a script starts with SIGINT ignored; the
# subshell resets that.) The EXIT trap then cancels whatever is still queued
# and stops the daemons.
( trap - INT TERM; exec "${cmd[@]}" 9>&- ) &
SMK_PID=$!
forward() {
    log "received SIG$1; interrupting snakemake (pid $SMK_PID)"
    kill -INT "$SMK_PID" 2>/dev/null || true
}
trap 'forward INT' INT
trap 'forward TERM' TERM
rc=0
# wait returns >128 when a trapped signal interrupts it: wait again until
# snakemake has really exited, then collect its exit status.
while kill -0 "$SMK_PID" 2>/dev/null; do
    wait "$SMK_PID" || true
done
wait "$SMK_PID" || rc=$?
log "snakemake exited with $rc after $(( SECONDS - t0 )) s"
exit "$rc"
