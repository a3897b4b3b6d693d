#!/usr/bin/env bash
# The job array of docs/cluster.md (scripts/slurm/paper-array.sbatch) under a real SLURM:
# a single-node cluster on this machine, started and stopped by this script, so that the
# array is tested as it runs on a cluster (tasks started at once, one output directory).
#
#   scripts/slurm/ci-test.sh          # as root, on Debian 12 (run by .ci/run)
#
# 1. Installs SLURM and MUNGE from the distribution's packages (skipped when installed),
#    writes a minimal slurm.conf for this host (its name, CPUs and memory as `slurmd -C`
#    prints them) in a temporary folder, creates a MUNGE key there, and starts munged,
#    slurmctld and slurmd on it (nothing under /etc is changed; no cgroups, no systemd).
#    A trap stops all of them, and any process of the cluster's jobs, on every exit.
# 2. Runs scripts/slurm/tiny_sweep.ron (2 meshes x 2 seeds) as a 4-task job array
#    (`sbatch --wait`), `crumble analyse`s it, does the same with a local `crumble sweep`,
#    and compares the two directories file by file, timing fields aside
#    (scripts/slurm/compare_dirs.py, the rules of tests/cli/layout_outputs_unchanged.rs).
# 3. Runs the array again into a new directory, cancels one task (`scancel`) while its run
#    is going (its checkpoint written, generations left to run), resubmits the array, and
#    checks that the cancelled run resumed from its checkpoint and that the analysed sweep
#    is again identical to the local one.
# Exits non-zero on any mismatch or failure.
#
# Environment: CRUMBLE_BIN (a crumble binary; default: `cargo build --release`),
# CRUMBLE_SLURM_PORT (slurmctld's port, slurmd's is the next; default 6817),
# CRUMBLE_SLURM_KEEP=1 (keep the temporary folder, logs included).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
cd "$ROOT"
T0=$(date +%s)
exec 3>&1 4>&2
say() { printf '[slurm-test %4ds] %s\n' "$(( $(date +%s) - T0 ))" "$*"; }
fail() { say "FAIL: $*"; exit 1; }

# --- 1. SLURM from the distribution's packages -------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
    || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    say "installing slurm-wlm and munge (apt-get)"
    # The packages' scripts must not start their services: this test starts its own.
    made_policy=
    if [[ ! -e /usr/sbin/policy-rc.d ]]; then
        printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        made_policy=1
    fi
    installed=0
    apt-get update -qq \
        && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null \
        || installed=$?
    if [[ -n $made_policy ]]; then rm -f /usr/sbin/policy-rc.d; fi
    [[ $installed == 0 ]] || fail "apt-get install slurm-wlm munge failed (exit $installed)"
fi
command -v python3 >/dev/null || fail "python3 is needed by scripts/slurm/compare_dirs.py"
say "$(slurmd -V), $(munged -V 2>&1 | head -1)"

WORK=$(mktemp -d /tmp/crumble-slurm.XXXXXX)
chmod 700 "$WORK"
mkdir -p "$WORK"/{munge,state,spool,run,log}
PIDS=()          # daemons started here, in start order
BG=              # the long command under way (run_bg), stopped first by the cleanup
# In the environment of the daemons and of the jobs only: how the cleanup finds them.
MARK="CRUMBLE_SLURM_TEST=$WORK"
cleanup() {
    local rc=$?
    set +e
    exec 1>&3 2>&4   # the script's own output, whatever redirection the trap ran under
    trap - EXIT INT TERM
    if [[ -n $BG ]] && kill -0 "$BG" 2>/dev/null; then
        kill "$BG" 2>/dev/null; wait "$BG" 2>/dev/null
    fi
    if [[ ${#PIDS[@]} -gt 0 ]] && kill -0 "${PIDS[1]:-0}" 2>/dev/null; then
        local jobs
        jobs=$(squeue -h -o %A 2>/dev/null | sort -u)
        if [[ -n $jobs ]]; then
            say "cleanup: cancelling jobs $(echo $jobs)"
            scancel $jobs
            for _ in $(seq 60); do
                [[ -z $(squeue -h -o %A 2>/dev/null) ]] && break
                sleep 1
            done
        fi
    fi
    # Daemons in reverse order: slurmd, slurmctld, munged.
    for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
        kill "${PIDS[i]}" 2>/dev/null
        for _ in $(seq 30); do kill -0 "${PIDS[i]}" 2>/dev/null || break; sleep 0.5; done
        kill -0 "${PIDS[i]}" 2>/dev/null && { say "cleanup: pid ${PIDS[i]} ignored SIGTERM, killing"; kill -KILL "${PIDS[i]}"; }
        wait "${PIDS[i]}" 2>/dev/null
    done
    # Any process of this cluster left (a job step outliving slurmd, a job's crumble):
    # the daemons and the jobs carry MARK in their environment, this shell does not.
    local stray=()
    for e in /proc/[0-9]*/environ; do
        local p=${e#/proc/}; p=${p%/environ}
        if { tr '\0' '\n' < "$e"; } 2>/dev/null | grep -qxF "$MARK"; then
            stray+=("$p")
        fi
    done
    if [[ ${#stray[@]} -gt 0 ]]; then
        say "cleanup: stray processes of the cluster's jobs: ${stray[*]}; killing them"
        kill -KILL "${stray[@]}" 2>/dev/null
        [[ $rc == 0 ]] && rc=1
    fi
    if [[ $rc != 0 ]]; then
        for f in "$WORK"/log/*; do
            [[ -f $f ]] || continue
            echo "--- tail of $f"; tail -n 30 "$f"
        done
    fi
    if [[ ${CRUMBLE_SLURM_KEEP:-} == 1 ]]; then
        say "kept $WORK"
    else
        rm -rf "$WORK"
    fi
    say "stopped everything it started; exit $rc"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
# A long command in the background, waited for: bash runs a trap only once the foreground
# command ends, but interrupts `wait` at once.
run_bg() {
    "$@" &
    BG=$!
    local rc=0
    wait "$BG" || rc=$?
    BG=
    return "$rc"
}

# --- the cluster ------------------------------------------------------------------------
HOST=$(hostname -s)
PORT=${CRUMBLE_SLURM_PORT:-6817}
# `slurmd -C`'s first line: NodeName=HOST CPUs=.. Boards=.. ... RealMemory=..
NODE=$(slurmd -C | head -1)
[[ $NODE == NodeName=$HOST\ * ]] || fail "slurmd -C printed '$NODE', not a line for $HOST"
CPUS=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$NODE")
export SLURM_CONF=$WORK/slurm.conf
cat > "$SLURM_CONF" <<EOF
# Written by scripts/slurm/ci-test.sh: one node, this host.
ClusterName=crumble-ci
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$WORK/munge/munge.socket
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/run/slurmctld.pid
SlurmdPidFile=$WORK/run/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
KillWait=30
MinJobAge=600
$NODE State=UNKNOWN
PartitionName=ci Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
say "slurm.conf: $NODE, select/cons_tres, proctrack/linuxproc, ports $PORT/$((PORT + 1))"

dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$WORK/munge/munge.key"
env "$MARK" munged -F --force --key-file="$WORK/munge/munge.key" --socket="$WORK/munge/munge.socket" \
    --pid-file="$WORK/run/munged.pid" --log-file="$WORK/log/munged.log" \
    --seed-file="$WORK/munge/munge.seed" >>"$WORK/log/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [[ -S $WORK/munge/munge.socket ]] && break; sleep 0.2; done
munge -n -S "$WORK/munge/munge.socket" | unmunge -S "$WORK/munge/munge.socket" >/dev/null \
    || fail "munged does not answer"
env "$MARK" slurmctld -D -f "$SLURM_CONF" >>"$WORK/log/slurmctld.out" 2>&1 &
PIDS+=($!)
env "$MARK" slurmd -D -f "$SLURM_CONF" >>"$WORK/log/slurmd.out" 2>&1 &
PIDS+=($!)
say "started munged, slurmctld, slurmd (pids ${PIDS[*]})"
state=
for _ in $(seq 120); do
    state=$(sinfo -h -n "$HOST" -o %T 2>/dev/null || true)
    [[ $state == idle ]] && break
    sleep 1
done
[[ $state == idle ]] || fail "node $HOST is '$state' after 120 s, not idle"
say "node $HOST idle ($CPUS CPUs)"

# --- the binary -------------------------------------------------------------------------
if [[ -n ${CRUMBLE_BIN:-} ]]; then
    BIN=$(readlink -f "$CRUMBLE_BIN")
else
    run_bg cargo build --release --quiet || fail "cargo build --release"
    BIN=${CARGO_TARGET_DIR:-$ROOT/target}/release/crumble
    BIN=$(readlink -f "$BIN")
fi
[[ -x $BIN ]] || fail "no crumble binary at $BIN"
say "crumble: $BIN ($("$BIN" --version))"

SWEEP=$ROOT/scripts/slurm/tiny_sweep.ron
ARRAY=$ROOT/scripts/slurm/paper-array.sbatch
M=4            # 2 meshes x 2 seeds: one run per task
# Task K runs run K (sweep order: meshes, then seeds): task 0 is mesh 5, seed 1, the long one.
LONG_RUN=offlattice/mesh_5/seed_1
LONG_PARTIAL=offlattice/mesh_5/.seed_1.partial

# sbatch the array into DIR; extra sbatch options after DIR.
submit() {
    local dir=$1; shift
    exec env "$MARK" CRUMBLE=$BIN CRUMBLE_SWEEPS=$SWEEP CRUMBLE_OUT=$dir CRUMBLE_TASKS=$M CRUMBLE_JOBS=1 \
        timeout 900 sbatch --parsable --job-name=crumble-ci --cpus-per-task=1 --mem=1G --time=00:15:00 \
        --output="$WORK/log/array-%A_%a.out" "$@" "$ARRAY"
}
compare() {
    say "compare $1 with $2 (scripts/slurm/compare_dirs.py)"
    python3 "$ROOT/scripts/slurm/compare_dirs.py" "$1" "$2" || fail "$1 and $2 differ"
}

# --- 2. the array, and the local sweep of the same file -------------------------------
A=$WORK/slurm-array
L=$WORK/local-sweep
say "step 1: sbatch --wait --array=0-$((M - 1)) $ARRAY on $SWEEP into $A"
run_bg submit "$A" --array=0-$((M - 1)) --wait >"$WORK/jid" \
    || fail "the job array did not finish with every task exit 0 (sbatch --wait)"
jid=$(cut -d';' -f1 "$WORK/jid")
say "array job $jid: every task exited 0"
for k in $(seq 0 $((M - 1))); do
    log=$WORK/log/array-${jid}_$k.out
    grep -q "shard $k/$M" "$log" || fail "task $k's log $log does not name shard $k/$M"
done
"$BIN" analyse "$A" >/dev/null 2>"$WORK/log/analyse-array.err" || fail "crumble analyse $A"
say "step 2: local crumble sweep of the same file into $L"
run_bg "$BIN" sweep "$SWEEP" --out "$L" --jobs "$CPUS" --quiet || fail "local sweep"
"$BIN" analyse "$L" >/dev/null 2>"$WORK/log/analyse-local.err" || fail "crumble analyse $L"
compare "$A" "$L"
# The comparison can fail: a copy of the local sweep with one digit of one packing changed.
P=$WORK/perturbed
cp -a "$L" "$P"
sed -i '2s/[0-9]/x/' "$P/$LONG_RUN/packing_0000.csv"
if python3 "$ROOT/scripts/slurm/compare_dirs.py" "$L" "$P" >/dev/null; then
    fail "compare_dirs.py found no difference in a perturbed copy"
fi
rm -rf "$P"
say "control: compare_dirs.py reports a perturbed copy as different"

# --- 3. a task cancelled mid-run, the array resubmitted -------------------------------
C=$WORK/slurm-cancelled
say "step 3: the array into $C; task 0 ($LONG_RUN) cancelled mid-run"
jid=$(submit "$C" --array=0-$((M - 1)))
jid=${jid%%;*}
rows=0
for _ in $(seq 600); do
    if [[ -f $C/$LONG_PARTIAL/checkpoint.bin && -f $C/$LONG_PARTIAL/generations.csv ]]; then
        rows=$(( $(wc -l < "$C/$LONG_PARTIAL/generations.csv") - 1 ))
        (( rows >= 5 )) && break
    fi
    sleep 0.2
done
(( rows >= 5 )) || fail "task 0's run never reached generation 5 with a checkpoint"
st=$(squeue -h -j "${jid}_0" -o %T)
[[ $st == RUNNING ]] || fail "task ${jid}_0 is '$st', not RUNNING, at generation $rows"
scancel "${jid}_0"
say "scancel ${jid}_0 at generation $rows of 150 (its checkpoint written)"
for _ in $(seq 180); do
    [[ -z $(squeue -h -j "$jid" -o %A 2>/dev/null) ]] && break
    sleep 1
done
[[ -z $(squeue -h -j "$jid" -o %A) ]] || fail "array $jid still queued 180 s after the scancel"
st=$(scontrol show job "${jid}_0" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1)
[[ $st == CANCELLED ]] || fail "task ${jid}_0 ended '$st', not CANCELLED"
[[ ! -e $C/$LONG_RUN ]] || fail "the cancelled run $LONG_RUN was put in place as finished"
[[ -f $C/$LONG_PARTIAL/checkpoint.bin ]] || fail "the cancelled run left no checkpoint"
status=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["status"])' \
    "$C/$LONG_PARTIAL/summary.json" 2>/dev/null || echo "no summary.json")
say "task 0 ended $st; its run in $LONG_PARTIAL: checkpoint.bin, summary status: $status"
for k in $(seq 1 $((M - 1))); do
    grep -q "1 to run" "$WORK/log/array-${jid}_$k.out" || fail "task $k did not run its run"
done
say "resubmit: sbatch --wait --array=0-$((M - 1)) into $C"
run_bg submit "$C" --array=0-$((M - 1)) --wait >"$WORK/jid" \
    || fail "the resubmitted array did not finish with every task exit 0"
jid2=$(cut -d';' -f1 "$WORK/jid")
resumed=$(grep -o "resumed from its checkpoint after generation [0-9]*" "$WORK/log/array-${jid2}_0.out" || true)
[[ -n $resumed ]] || fail "task 0 of the resubmitted array did not resume its run from the checkpoint"
for k in $(seq 1 $((M - 1))); do
    grep -q "1 finished already, 0 to run" "$WORK/log/array-${jid2}_$k.out" \
        || fail "task $k of the resubmitted array did not skip its finished run"
done
say "resubmitted array $jid2: task 0 $resumed; tasks 1..$((M - 1)) skipped their finished runs"
"$BIN" analyse "$C" >/dev/null 2>"$WORK/log/analyse-cancelled.err" || fail "crumble analyse $C"
compare "$C" "$L"
say "PASS: the job array's sweep, and the one cancelled and resubmitted, equal the local sweep"
