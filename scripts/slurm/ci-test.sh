#!/usr/bin/env bash
# The real-Slurm test: a private single-node Slurm on localhost runs a sharded sweep with the
# scripts in this folder, and its merged tables must equal a local unsharded sweep byte for byte.
#
#   scripts/slurm/ci-test.sh [EXPERIMENT.toml]     (default experiments/ci.toml)
#   scripts/slurm/ci-test.sh --shell [COMMAND...]  bring the private Slurm up, run COMMAND (default:
#                                                  an interactive shell) with SLURM_CONF set, tear down
#
# Needs root on Debian/Ubuntu: installs slurmctld, slurmd, slurm-client and munge if missing (no
# services are enabled). munged, slurmctld and slurmd run in the foreground as children of this
# script, with every key, socket, port, state, spool, pid and log file in a temp folder; they are
# stopped by pid (and waited for) from an EXIT trap, also when the test fails.
#
# Steps: submit.sh EXPERIMENT 4 (a 4-task array + a merge job with afterok), poll squeue until both
# are gone (timeout ACS3D_SLURM_TIMEOUT, default 90 s), check every task and the merge COMPLETED
# with exit code 0, then cmp runs.csv convergence.csv convergence_summary.csv paths.csv of the
# merged results against `acs3d sweep EXPERIMENT --out LOCAL` (timings.csv may differ).
# Prints `slurm: 1 passed, 0 failed` or `slurm: 0 passed, 1 failed` last; exits non-zero on failure.
#
# Environment:
#   ACS3D_BIN            acs3d binary (default target/release/acs3d, built with cargo if absent)
#   ACS3D_SLURM_TIMEOUT  seconds to wait for the jobs (default 90)
#   ACS3D_SLURM_KEEP=1   keep the temp folder (logs, shards, results) after the test
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
here=$repo/scripts/slurm
# Paths given relative to the caller's folder stay valid; the default ones are in the repository.
if [[ ${1:-} != --shell && -n ${1:-} && $1 != /* && -f $1 ]]; then set -- "$PWD/$1" "${@:2}"; fi
if [[ -n ${ACS3D_BIN:-} && $ACS3D_BIN != /* && -e $ACS3D_BIN ]]; then ACS3D_BIN=$PWD/$ACS3D_BIN; fi
cd "$repo"

mode="test"
if [[ ${1:-} == --shell ]]; then
    mode=shell
    shift
else
    experiment=${1:-experiments/ci.toml}
fi
shards=4
timeout=${ACS3D_SLURM_TIMEOUT:-90}
outputs=(runs.csv convergence.csv convergence_summary.csv paths.csv)

t_start=${EPOCHREALTIME//[.,]/}
log() {
    local now=${EPOCHREALTIME//[.,]/}
    local ms=$(((now - t_start) / 1000))
    printf 'ci-test [%3d.%01ds] %s\n' $((ms / 1000)) $((ms % 1000 / 100)) "$*"
}
fail() { log "FAIL: $*"; exit 1; }

result=fail
tmp=
munged_pid=
slurmctld_pid=
slurmd_pid=

stop_pid() { # name pid: SIGTERM, wait up to 15 s, then SIGKILL
    local name=$1 pid=$2 i
    [[ -n $pid ]] || return 0
    if kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null
        for ((i = 0; i < 150; i++)); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        if kill -0 "$pid" 2>/dev/null; then
            log "$name (pid $pid) ignored SIGTERM for 15 s; sending SIGKILL"
            kill -KILL "$pid" 2>/dev/null
        fi
    fi
    wait "$pid" 2>/dev/null
    if kill -0 "$pid" 2>/dev/null; then
        log "$name (pid $pid) is still running"
        return 1
    fi
    log "stopped $name (pid $pid)"
}

# Processes started by our slurmd (slurmstepd, job steps) carry our SLURM_CONF in their environment.
leftovers() {
    local p
    for p in /proc/[0-9]*; do
        p=${p#/proc/}
        [[ $p != "$$" ]] || continue
        if { tr '\0' '\n' <"/proc/$p/environ"; } 2>/dev/null | grep -qxF "SLURM_CONF=$tmp/etc/slurm.conf"; then
            echo "$p"
        fi
    done
}

cleanup() {
    local rc=$? p i
    set +e
    trap - INT TERM
    # The controller is private: every job in it is ours. Cancel what is left before the daemons go.
    if [[ -n $slurmctld_pid ]] && kill -0 "$slurmctld_pid" 2>/dev/null &&
        [[ -n $(squeue -h -o %i 2>/dev/null) ]]; then
        log "cancelling the jobs still queued: $(squeue -h -o %i 2>/dev/null | tr '\n' ' ')"
        scancel --user="$(id -u)"
        for ((i = 0; i < 50; i++)); do
            [[ -n $(squeue -h -o %i 2>/dev/null) ]] || break
            sleep 0.2
        done
    fi
    stop_pid slurmd "$slurmd_pid" || rc=1
    stop_pid slurmctld "$slurmctld_pid" || rc=1
    stop_pid munged "$munged_pid" || rc=1
    if [[ -n $tmp ]]; then
        for p in $(leftovers); do
            log "killing leftover process $p ($({ tr '\0' ' ' <"/proc/$p/cmdline"; } 2>/dev/null))"
            kill -KILL "$p" 2>/dev/null
        done
    fi
    if [[ $mode == test ]]; then
        if [[ $result != pass && -n $tmp && -d $tmp ]]; then
            for p in "$tmp"/log/*.log "$tmp"/shards/logs/*.out; do
                [[ -f $p ]] || continue
                echo "----- ${p#"$tmp"/} (last 15 lines)"
                tail -n 15 "$p"
            done
            echo "-----"
        fi
    fi
    if [[ -n $tmp && -d $tmp ]]; then
        if [[ ${ACS3D_SLURM_KEEP:-0} == 1 ]]; then
            log "kept $tmp"
        else
            rm -rf "$tmp"
        fi
    fi
    if [[ $mode == test ]]; then
        if [[ $result == pass && $rc == 0 ]]; then
            echo "slurm: 1 passed, 0 failed"
        else
            echo "slurm: 0 passed, 1 failed"
            ((rc != 0)) || rc=1
        fi
    fi
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# --- the binary and the experiment -----------------------------------------------------------------
if [[ -z ${ACS3D_BIN:-} ]]; then
    ACS3D_BIN=$repo/target/release/acs3d
    if [[ ! -x $ACS3D_BIN ]]; then
        log "building $ACS3D_BIN"
        cargo build --release -p acs3d
    fi
fi
[[ -x $ACS3D_BIN ]] || fail "acs3d binary not executable: $ACS3D_BIN"
[[ $ACS3D_BIN = /* ]] || ACS3D_BIN=$PWD/$ACS3D_BIN
export ACS3D_BIN
if [[ $mode == test ]]; then
    [[ -f $experiment ]] || fail "experiment not found: $experiment"
fi

# --- packages ---------------------------------------------------------------------------------------
missing=0
for c in slurmctld slurmd sbatch squeue sinfo scontrol scancel munged munge unmunge; do
    command -v "$c" >/dev/null || PATH=$PATH:/usr/sbin:/sbin command -v "$c" >/dev/null || missing=1
done
export PATH=$PATH:/usr/sbin:/sbin
if ((missing)); then
    [[ $(id -u) == 0 ]] || fail "Slurm/munge are not installed and this is not root"
    log "installing slurmctld slurmd slurm-client munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        slurmctld slurmd slurm-client munge >/dev/null
fi
[[ $(id -u) == 0 ]] || fail "must run as root (SlurmUser=root, munged runs as user munge)"
id munge >/dev/null 2>&1 || fail "no user munge (is the munge package installed?)"
log "$(slurmd -V), $(munged -V 2>&1 | head -n 1)"

# --- private munge ----------------------------------------------------------------------------------
tmp=$(mktemp -d "${TMPDIR:-/tmp}/acs3d-slurm.XXXXXX")
chmod 0711 "$tmp" # munged (user munge) must reach its socket folder
mkdir -p "$tmp"/{etc,state,spool,run,log,shards}
install -d -o munge -g munge -m 0711 "$tmp/munge"
if command -v mungekey >/dev/null; then
    mungekey --create --keyfile="$tmp/munge/munge.key"
else
    dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
fi
chown munge:munge "$tmp/munge/munge.key"
chmod 0400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
setpriv --reuid=munge --regid=munge --init-groups /usr/sbin/munged --foreground \
    --key-file="$tmp/munge/munge.key" --socket="$socket" --pid-file="$tmp/munge/munged.pid" \
    --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/munged.seed" \
    >"$tmp/log/munged.log" 2>&1 &
munged_pid=$!
for ((i = 0; ; i++)); do
    if munge -S "$socket" -n 2>/dev/null | unmunge -S "$socket" >/dev/null 2>&1; then break; fi
    kill -0 "$munged_pid" 2>/dev/null || fail "munged exited: $(tail -n 3 "$tmp/log/munged.log")"
    ((i < 100)) || fail "munged did not answer within 10 s"
    sleep 0.1
done
log "munged running (pid $munged_pid)"

# --- slurm.conf -------------------------------------------------------------------------------------
port_free() { ! (: <"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
pick_port() {
    local p
    while :; do
        p=$((20000 + (RANDOM * 32768 + RANDOM) % 40000))
        [[ $p != "${1:-}" ]] && port_free "$p" && port_free $((p + 1)) && break
    done
    echo "$p"
}
ctld_port=$(pick_port)
slurmd_port=$(pick_port "$ctld_port")

layout=$(SLURM_CONF=/nonexistent slurmd -C 2>/dev/null | head -n 1)
node=""
for key in CPUs Boards SocketsPerBoard CoresPerSocket ThreadsPerCore; do
    value=$(grep -o "\b$key=[0-9]*" <<<"$layout" | head -n 1 || true)
    [[ -n $value ]] && node+=" $value"
done
[[ $node == *CPUs=* ]] || fail "cannot read the CPU layout from slurmd -C: $layout"
memory=$(grep -o 'RealMemory=[0-9]*' <<<"$layout" | cut -d= -f2 || true)
memory=${memory:-1024}
((memory <= 1024)) || memory=1024 # small; the test's jobs ask for --mem=100M

export SLURM_CONF=$tmp/etc/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=acs3dci
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
# Schedule as soon as a job is submitted or ends (defaults wait up to 3 s), cancel a merge whose
# afterok can no longer be met, keep finished jobs visible to scontrol for 10 minutes.
SchedulerParameters=batch_sched_delay=0,sched_min_interval=100000
DependencyParameters=kill_invalid_depend
MinJobAge=600
KillWait=2
InactiveLimit=0
NodeName=localhost NodeAddr=127.0.0.1$node RealMemory=$memory State=UNKNOWN
PartitionName=ci Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

# --- slurmctld, slurmd ------------------------------------------------------------------------------
slurmctld -D >"$tmp/log/slurmctld.out" 2>&1 &
slurmctld_pid=$!
for ((i = 0; ; i++)); do
    if scontrol ping 2>/dev/null | grep -q UP; then break; fi
    kill -0 "$slurmctld_pid" 2>/dev/null || fail "slurmctld exited: $(tail -n 5 "$tmp/log/slurmctld.out")"
    ((i < 100)) || fail "slurmctld did not answer within 20 s"
    sleep 0.2
done
log "slurmctld running (pid $slurmctld_pid, port $ctld_port)"
slurmd -D -N localhost >"$tmp/log/slurmd.out" 2>&1 &
slurmd_pid=$!
for ((i = 0; ; i++)); do
    state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
    [[ $state != idle ]] || break
    kill -0 "$slurmd_pid" 2>/dev/null || fail "slurmd exited: $(tail -n 5 "$tmp/log/slurmd.out")"
    ((i < 100)) || fail "node not idle within 20 s (state: ${state:-?})"
    sleep 0.2
done
log "slurmd running (pid $slurmd_pid, port $slurmd_port); node localhost idle:$node RealMemory=$memory"

if [[ $mode == shell ]]; then
    log "SLURM_CONF=$SLURM_CONF; exit the shell to tear down"
    set +e
    if (($#)); then "$@"; else "${SHELL:-bash}" -i; fi
    rc=$?
    set -e
    exit "$rc"
fi

# --- the sweep on Slurm -----------------------------------------------------------------------------
export ACS3D_SHARD_ROOT=$tmp/shards ACS3D_RESULTS=$tmp/results
export SBATCH_EXTRA="--mem=100M --time=10" SBATCH_SWEEP_EXTRA="" SBATCH_MERGE_EXTRA=""
t_submit=${EPOCHREALTIME//[.,]/}
submitted=$("$here/submit.sh" "$experiment" "$shards") || fail "submit.sh failed"
printf '%s\n' "$submitted" | sed 's/^/  /'
array_id=$(sed -n 's/^array job: *\([0-9]*\).*/\1/p' <<<"$submitted")
merge_id=$(sed -n 's/^merge job: *\([0-9]*\).*/\1/p' <<<"$submitted")
[[ -n $array_id && -n $merge_id ]] || fail "no job ids in the output of submit.sh"

deadline=$((SECONDS + timeout))
while :; do
    queued=$(squeue -h -j "$array_id,$merge_id" -o '%i %T' 2>/dev/null) || fail "squeue failed"
    [[ -n $queued ]] || break
    ((SECONDS < deadline)) || fail "jobs not finished after ${timeout}s: $(tr '\n' ' ' <<<"$queued")"
    sleep 0.5
done
t_done=${EPOCHREALTIME//[.,]/}
log "array and merge jobs left the queue after $(((t_done - t_submit) / 1000)) ms"

# Every array task and the merge must have COMPLETED with exit code 0:0 (kept for MinJobAge).
bad=0
tasks=0
while read -r line; do
    [[ -n $line ]] || continue
    id=$(grep -o 'JobId=[0-9]*' <<<"$line" | head -n 1 | cut -d= -f2)
    task=$(grep -o 'ArrayTaskId=[0-9]*' <<<"$line" | cut -d= -f2 || true)
    st=$(grep -o 'JobState=[A-Z_]*' <<<"$line" | cut -d= -f2)
    ec=$(grep -o ' ExitCode=[0-9:]*' <<<"$line" | cut -d= -f2)
    reason=$(grep -o 'Reason=[^ ]*' <<<"$line" | cut -d= -f2)
    if [[ -n $task ]]; then what="task $task (job $id)"; tasks=$((tasks + 1)); else what="merge (job $id)"; fi
    if [[ $st == COMPLETED && $ec == 0:0 ]]; then
        log "  $what: $st, exit $ec"
    else
        log "  $what: $st, exit $ec, reason $reason"
        bad=$((bad + 1))
    fi
done < <(scontrol -o show job "$array_id"; scontrol -o show job "$merge_id")
((tasks == shards)) || fail "expected $shards array tasks, scontrol shows $tasks"
((bad == 0)) || fail "$bad job(s) did not complete successfully"
for ((k = 1; k <= shards; k++)); do
    [[ -f $ACS3D_SHARD_ROOT/$k-of-$shards/runs.csv ]] || fail "shard $k-of-$shards has no runs.csv"
done

# --- the same sweep, locally and unsharded ----------------------------------------------------------
log "local sweep: $ACS3D_BIN sweep $experiment --out $tmp/local --quiet"
"$ACS3D_BIN" sweep "$experiment" --out "$tmp/local" --quiet || fail "local sweep failed"
log "local sweep done"
differ=0
for f in "${outputs[@]}"; do
    if cmp "$tmp/local/$f" "$ACS3D_RESULTS/$f"; then
        log "  $f: identical ($(wc -l <"$tmp/local/$f") lines)"
    else
        differ=$((differ + 1))
    fi
done
((differ == 0)) || fail "$differ merged table(s) differ from the local sweep"
result=pass
log "pass: $shards shards on Slurm, merged tables identical to the local sweep"
