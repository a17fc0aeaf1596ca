#!/usr/bin/env bash
# Runs a kneesim study as a SLURM array job on a private one-node cluster started here, and
# measures it.
#
#   scripts/local-slurm-study.sh STUDY.toml OUT N
#   e.g. KNEESIM_BATCH=target/release/examples/batch \
#        scripts/local-slurm-study.sh benches/study-1000.toml /tmp/study-1000 2
#
# What it does, in order:
#   1. starts munged, slurmctld and slurmd on localhost in a temporary directory, with the
#      slurm.conf of tests/slurm_array.rs (the same plugins and choices: munge auth on a private
#      socket, SlurmctldHost=<hostname -s>(127.0.0.1), free ports, proctrack/linuxproc,
#      task/none, cons_tres with CR_CPU, sched/builtin, no accounting), the node declaring
#      CPUs = nproc and RealMemory = 90 % of MemTotal (else the array script's --mem-per-cpu=2G
#      is refused);
#   2. submits scripts/batch-array.sbatch STUDY OUT as --array=1-N, then
#      scripts/batch-merge.sbatch OUT with --dependency=afterany (a task that has a failed run
#      exits non-zero, but its records count);
#   3. waits for both (polling squeue, not `sbatch --wait`, which returns only at the
#      scheduler's next poll, ~10 s late) and prints the wall time from the first submission to
#      the merge's end, and each task's elapsed time and maximum resident set;
#   4. on any exit (success, error, Ctrl-C) cancels its jobs, stops the daemons it started (by
#      their pids) and removes the temporary directory.
#
# Per-task time and memory: from sacct when accounting works; with the test's configuration
# (AccountingStorageType=accounting_storage/none) it does not, so the batch binary is run
# through a small wrapper under `/usr/bin/time -v` ("Maximum resident set size").
#
# Environment:
#   KNEESIM_BATCH           the batch binary (default: target/release/examples/batch of this
#                           repository); made absolute, the jobs run in another directory
#   KNEESIM_CPUS_PER_TASK   --cpus-per-task of each array task (default 1, as the test: N tasks
#                           share the node, `nproc` of them at a time, one thread each; 2 = one
#                           task at a time on both cores, the script's own default)
#   KNEESIM_SLURM_LOGS      where the job outputs and timings are kept (default OUT.slurm/)
#   KNEESIM_SLURM_TIMEOUT_S give up (cancel, exit 1) after this many seconds (default: never)
#
# Choosing N: on one node, N = nproc / KNEESIM_CPUS_PER_TASK (2 here) is fastest. Measured with
# this configuration, slurmctld starts pending tasks (and the dependent merge) only on its
# scheduling passes, about 3 s apart (2 s after start-up, then every ~3 s), so every further
# wave of tasks costs up to ~3 s of idle node, and each task pays its own process start and
# plan expansion; N = 1000 (one run a task) would add roughly 500 waves × 3–6 s. Shards are
# static (every N-th run), so unlike one process's work-stealing threads the slowest shard
# sets the end.
#
# Exit status: 0 when every task and the merge exited 0; 1 otherwise (a failed or stopped
# run, an empty shard, a missing task). N must not exceed the study's number of runs (an
# empty shard is an error). Needs root,
# slurm-wlm and munge (Debian: apt-get install slurm-wlm munge); nothing is installed, no
# system service is used, and no daemon is left running.
set -euo pipefail
usage="usage: $0 STUDY.toml OUT N"
study=${1:?$usage}
out=${2:?$usage}
n=${3:?$usage}
die() {
    echo "local-slurm-study: $*" >&2
    exit 1
}
[[ $n =~ ^[1-9][0-9]*$ ]] || die "N must be a positive integer, not '$n'"
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
[[ $(id -u) == 0 ]] || die "slurmd must run as root here"
PATH=$PATH:/usr/sbin:/sbin
for t in munged mungekey slurmctld slurmd sbatch sinfo squeue scancel ss; do
    command -v "$t" >/dev/null || die "\`$t\` is not installed (apt-get install slurm-wlm munge)"
done
[[ -f $study ]] || die "no study file $study"
study=$(realpath -e "$study")
out=$(realpath -m "$out")
bin=${KNEESIM_BATCH:-$root/target/release/examples/batch}
[[ -x $bin ]] || die "the batch binary $bin is not there (cargo build --release --example batch, or set KNEESIM_BATCH)"
bin=$(realpath -e "$bin")
cpus=${KNEESIM_CPUS_PER_TASK:-1}
[[ $cpus =~ ^[1-9][0-9]*$ ]] || die "KNEESIM_CPUS_PER_TASK must be a positive integer"
node_cpus=$(nproc)
((cpus <= node_cpus)) || die "KNEESIM_CPUS_PER_TASK=$cpus but the node has $node_cpus CPUs"
timeout_s=${KNEESIM_SLURM_TIMEOUT_S:-0}
logs=$(realpath -m "${KNEESIM_SLURM_LOGS:-$out.slurm}")
mkdir -p "$logs" "$(dirname "$out")"

tmp=$(mktemp -d /tmp/kneesim-slurm.XXXXXX)
mkdir -p "$tmp"/{munge,state,spool,log}
daemon_pids=()
job_ids=()
export SLURM_CONF=$tmp/slurm.conf

own_job_pids() {
    local p env
    for p in /proc/[0-9]*; do
        env=$( { tr '\0' '\n' <"$p/environ"; } 2>/dev/null) || continue
        grep -qxF "SLURM_CONF=$SLURM_CONF" <<<"$env" || continue
        if grep -q '^SLURM_JOB_ID=' <<<"$env" || [[ $(cat "$p/comm" 2>/dev/null) == slurmstepd ]]; then
            echo "${p#/proc/}"
        fi
    done
}

cleanup() {
    local rc=$?
    set +e
    trap - EXIT INT TERM HUP
    if ((${#job_ids[@]})) && [[ -f $SLURM_CONF ]]; then
        local left
        left=$(squeue -h -j "$(IFS=,; echo "${job_ids[*]}")" -o %i 2>/dev/null)
        if [[ -n $left ]]; then
            echo "local-slurm-study: cancelling unfinished jobs ${job_ids[*]}" >&2
            scancel "${job_ids[@]}" 2>/dev/null
            for _ in $(seq 60); do
                [[ -z $(squeue -h -j "$(IFS=,; echo "${job_ids[*]}")" -o %i 2>/dev/null) ]] && break
                sleep 0.5
            done
        fi
        # A job step (slurmstepd and the batch under it) outlives a killed slurmd: end what
        # is left of our own jobs, by pid (processes whose environment names this cluster's
        # slurm.conf and a job, or a slurmstepd of this slurmd).
        local stray
        stray=$(own_job_pids)
        if [[ -n $stray ]]; then
            echo "local-slurm-study: ending leftover job processes" $stray >&2
            kill $stray 2>/dev/null
            sleep 1
            stray=$(own_job_pids)
            [[ -n $stray ]] && kill -9 $stray 2>/dev/null
        fi
    fi
    local i pid
    for ((i = ${#daemon_pids[@]} - 1; i >= 0; i--)); do
        pid=${daemon_pids[i]}
        kill "$pid" 2>/dev/null
        for _ in $(seq 50); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.2
        done
        kill -9 "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
    done
    # A finished slurmstepd is reparented to init, which reaps it when it gets to it: wait
    # (at most 10 s) for those started since our munged, so none is left behind us.
    local t
    for _ in $(seq 50); do
        t=0
        for pid in $(pgrep -x slurmstepd); do
            t=$(awk '{print $22}' "/proc/$pid/stat" 2>/dev/null) || continue
            ((${t:-0} >= ${t_cluster:-0})) && break
            t=0
        done
        ((t == 0)) && break
        sleep 0.2
    done
    if ((rc != 0)); then
        mkdir -p "$logs/daemons" && cp -r "$tmp/log/." "$tmp/slurm.conf" "$logs/daemons/" 2>/dev/null
        echo "local-slurm-study: failed (exit $rc); daemon logs in $logs/daemons, job logs in $logs" >&2
    fi
    rm -rf "$tmp"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

wait_for() { # what timeout_s log command...
    local what=$1 limit=$2 log=$3
    shift 3
    local t0=$SECONDS
    until "$@"; do
        if ((SECONDS - t0 > limit)); then
            cat "$log" >&2 2>/dev/null
            die "$what not ready after ${limit} s (log above: $log)"
        fi
        sleep 0.2
    done
}

free_port() { # an unused TCP port, not one of those already picked
    local p
    while :; do
        p=$((20000 + RANDOM % 40000))
        [[ " ${picked_ports:-} " == *" $p "* ]] && continue
        ss -Htan 2>/dev/null | awk '{print $4}' | grep -q ":$p\$" && continue
        picked_ports="${picked_ports:-} $p"
        echo "$p"
        return
    done
}

# --- munge ---------------------------------------------------------------------------------
mungekey -c -k "$tmp/munge/munge.key" >/dev/null
munged -F -f --socket="$tmp/munge/munge.sock" --key-file="$tmp/munge/munge.key" \
    --log-file="$tmp/log/munged.log" --pid-file="$tmp/munge/munged.pid" \
    --seed-file="$tmp/munge/seed" </dev/null >"$tmp/log/munged.out" 2>&1 &
daemon_pids+=($!)
t_cluster=$(awk '{print $22}' "/proc/$!/stat")
wait_for munged 20 "$tmp/log/munged.out" test -S "$tmp/munge/munge.sock"

# --- slurm.conf (as tests/slurm_array.rs, CPUs = nproc) --------------------------------------
host=$(hostname -s 2>/dev/null || true)
host=${host:-localhost}
mem_kb=$(awk '/^MemTotal:/ {print $2}' /proc/meminfo)
real_memory=$((${mem_kb:-4194304} / 1024 * 9 / 10))
ctld_port=$(free_port)
slurmd_port=$(free_port)
cat >"$SLURM_CONF" <<EOF
ClusterName=kneesim-study
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$node_cpus RealMemory=$real_memory State=UNKNOWN
PartitionName=study Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -f "$SLURM_CONF" </dev/null >"$tmp/log/slurmctld.out" 2>&1 &
daemon_pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" </dev/null >"$tmp/log/slurmd.out" 2>&1 &
daemon_pids+=($!)
node_idle() { [[ $(sinfo -h -o %t 2>/dev/null) == idle ]]; }
wait_for "the SLURM node" 60 "$tmp/log/slurmctld.log" node_idle
echo "cluster up: node $host, $node_cpus CPUs, RealMemory=$real_memory MB, slurmctld :$ctld_port, slurmd :$slurmd_port ($tmp)"

# --- time and memory per task: sacct if accounting works, else /usr/bin/time -v -------------
use_sacct=0
if sacct -n -X -o JobID >/dev/null 2>&1; then
    use_sacct=1
    job_bin=$bin
else
    [[ -x /usr/bin/time ]] || die "accounting is off and /usr/bin/time is missing (apt-get install time)"
    job_bin=$tmp/timed-batch
    cat >"$job_bin" <<EOF
#!/usr/bin/env bash
# The batch binary under /usr/bin/time -v; writes $logs/time-<job>.txt and its start/end/rc.
set -uo pipefail
tag=\${SLURM_ARRAY_JOB_ID:+\${SLURM_ARRAY_JOB_ID}_\${SLURM_ARRAY_TASK_ID}}
tag=\${tag:-\${SLURM_JOB_ID:-\$\$}}
start=\$(date +%s.%N)
/usr/bin/time -v -o $(printf %q "$logs")/time-\$tag.txt $(printf %q "$bin") "\$@"
rc=\$?
echo "\$start \$(date +%s.%N) \$rc" >$(printf %q "$logs")/span-\$tag.txt
exit \$rc
EOF
    chmod +x "$job_bin"
fi
rm -f "$logs"/time-*.txt "$logs"/span-*.txt

# --- submit ----------------------------------------------------------------------------------
t0=$(date +%s.%N)
array=$(KNEESIM_BATCH=$job_bin sbatch --parsable --array=1-"$n" --cpus-per-task="$cpus" \
    --chdir="$tmp" --output="$logs/task-%A_%a.out" \
    "$root/scripts/batch-array.sbatch" "$study" "$out")
array=${array%%;*}
job_ids+=("$array")
merge=$(KNEESIM_BATCH=$job_bin sbatch --parsable --dependency=afterany:"$array" \
    --chdir="$tmp" --output="$logs/merge-%j.out" \
    "$root/scripts/batch-merge.sbatch" "$out")
merge=${merge%%;*}
job_ids+=("$merge")
echo "submitted: array job $array (1-$n, $cpus CPU(s) a task), merge job $merge; results in $out, logs in $logs"

while :; do
    left=$(squeue -h -j "$array,$merge" -o %i) || die "squeue failed (is slurmctld still running?)"
    [[ -n $left ]] || break
    if ((timeout_s > 0)) && (($(date +%s) - ${t0%.*} > timeout_s)); then
        die "not finished after $timeout_s s"
    fi
    sleep 2
done
t_seen=$(date +%s.%N)

# --- report ------------------------------------------------------------------------------------
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
hms() { awk -v s="$1" 'BEGIN { printf "%d min %04.1f s", int(s / 60), s - 60 * int(s / 60) }'; }
status=0
echo
if ((use_sacct)); then
    sacct -j "$array,$merge" -o JobID%-16,State,ExitCode,Start,End,Elapsed,MaxRSS
    t_end=$(date -d "$(sacct -n -X -j "$merge" -o End | head -1 | tr -d ' ')" +%s)
    wall=$(secs "$t0" "$t_end")
    merge_rc=$(sacct -n -X -j "$merge" -o ExitCode | head -1 | tr -d ' ')
    merge_rc=${merge_rc%%:*}
else
    printf '%-14s %8s %9s %11s %12s %4s\n' task shard "start(s)" "elapsed(s)" "MaxRSS(MB)" rc
    max_rss=0
    for i in $(seq 1 "$n"); do
        tag=${array}_$i
        if [[ ! -f $logs/span-$tag.txt ]]; then
            printf '%-14s %8s %s\n' "$tag" "$i/$n" "did not run (see $logs/task-$tag.out)"
            status=1
            continue
        fi
        read -r s e rc <"$logs/span-$tag.txt"
        rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$logs/time-$tag.txt")
        ((rss > max_rss)) && max_rss=$rss
        [[ $rc == 0 ]] || status=1
        printf '%-14s %8s %9s %11s %12.1f %4s\n' "$tag" "$i/$n" "$(secs "$t0" "$s")" "$(secs "$s" "$e")" \
            "$(awk -v k="$rss" 'BEGIN { print k / 1024 }')" "$rc"
    done
    if [[ -f $logs/span-$merge.txt ]]; then
        read -r s t_end merge_rc <"$logs/span-$merge.txt"
        rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$logs/time-$merge.txt")
        printf '%-14s %8s %9s %11s %12.1f %4s\n' "merge $merge" - "$(secs "$t0" "$s")" "$(secs "$s" "$t_end")" \
            "$(awk -v k="$rss" 'BEGIN { print k / 1024 }')" "$merge_rc"
        wall=$(secs "$t0" "$t_end")
    else
        merge_rc=missing
        wall=$(secs "$t0" "$t_seen")
        echo "merge job $merge did not run (see $logs/merge-$merge.out)"
    fi
    echo "largest task MaxRSS: $(awk -v k="$max_rss" 'BEGIN { printf "%.1f", k / 1024 }') MB"
fi
echo "wall time, first submission to the merge's end: $wall s ($(hms "$wall")); seen finished by squeue after $(secs "$t0" "$t_seen") s"
if [[ $merge_rc != 0 ]]; then
    echo "merge exit code $merge_rc (non-zero: a run failed or was stopped; see $logs/merge-$merge.out)"
    status=1
fi
[[ -f $out/summary.csv ]] && echo "summary: $out/summary.csv ($(($(wc -l <"$out/summary.csv") - 1)) rows)"
exit "$status"
