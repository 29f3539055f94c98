#!/usr/bin/env bash
# Times one fixed run under OpenMP wait policies, on 1 and 2 threads, with the machine as it is ("idle") and
# with a loader: a busy loop pinned to core 0 ("loaded"). Prints a table of the run loop's wall time
# (summary.json wall_seconds: the stepping, without reading the scenario and generating the specimen).
#
#   bench/threads/wait_policy.sh [options]
#     --rockdem PATH     the program (default build/rockdem)
#     --scenario NAME    scenario file or built-in (default paper-compression)
#     --steps N          stop after N steps (default 3000; 0: the full run)
#     --repeat N         runs of each cell, the median is shown (default 1)
#     --modes "M ..."    idle and/or loaded (default "idle loaded")
#     --spincounts "N ..."  GOMP_SPINCOUNT values to time besides the policies (default "10000 300000";
#                        300000 is what libgomp spins when nothing is set)
#     --policies "P ..."  instead of the list below: default, OMP_WAIT_POLICY=..., GOMP_SPINCOUNT=...
#     --out DIR          scratch folder (default /tmp/rockdem_wait_policy)
# Policies timed: rockdem's choice by the load at start (nothing set), OMP_WAIT_POLICY=active, OMP_WAIT_POLICY=passive and each
# GOMP_SPINCOUNT. Results go to stdout as a Markdown table; the load average is printed before and after.
set -euo pipefail

rockdem=build/rockdem scenario=paper-compression steps=3000 repeat=1 modes="idle loaded"
spincounts="10000 300000" out=/tmp/rockdem_wait_policy only_policies=
while [[ $# -gt 0 ]]; do
    case "$1" in
        --rockdem) rockdem=$2; shift 2 ;;
        --scenario) scenario=$2; shift 2 ;;
        --steps) steps=$2; shift 2 ;;
        --repeat) repeat=$2; shift 2 ;;
        --modes) modes=$2; shift 2 ;;
        --spincounts) spincounts=$2; shift 2 ;;
        --policies) only_policies=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
        *) echo "unknown option $1" >&2; exit 2 ;;
    esac
done
[[ -x $rockdem ]] || { echo "no program at $rockdem (build first, or --rockdem PATH)" >&2; exit 2; }
mkdir -p "$out"

policies=("default" "OMP_WAIT_POLICY=active" "OMP_WAIT_POLICY=passive")
for n in $spincounts; do policies+=("GOMP_SPINCOUNT=$n"); done
# shellcheck disable=SC2206
[[ -n $only_policies ]] && policies=($only_policies)
set_args=()
[[ $steps -gt 0 ]] && set_args=(--set "simulation.steps=$steps")

loader_pid=
stop_loader() { [[ -n $loader_pid ]] && kill "$loader_pid" 2>/dev/null; loader_pid=; }
trap stop_loader EXIT

# One run: prints the run loop's wall time [s] and the policy summary.json reports.
time_run() {  # policy threads
    local policy=$1 threads=$2 dir="$out/run"
    local env_args=(-u OMP_WAIT_POLICY -u GOMP_SPINCOUNT -u ROCKDEM_DEFAULT_WAIT_POLICY)
    [[ $policy != default ]] && env_args+=("$policy")
    rm -rf "$dir"
    env "${env_args[@]}" "$rockdem" run "$scenario" "${set_args[@]}" --threads "$threads" --out "$dir" --quiet >/dev/null
    /usr/bin/python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); print("%.2f" % s["wall_seconds"])' "$dir/summary.json"
}
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "case: rockdem run $scenario ${set_args[*]}; $repeat run(s) per cell, median; run loop wall time [s]"
declare -A result
for mode in $modes; do
    if [[ $mode == loaded ]]; then
        taskset -c 0 bash -c 'while :; do :; done' & loader_pid=$!
    fi
    for ((r = 0; r < repeat; ++r)); do
        for policy in "${policies[@]}"; do
            for threads in 1 2; do
                result["$mode|$policy|$threads"]+="$(time_run "$policy" "$threads") "
            done
        done
    done
    stop_loader
done
header="| policy | threads"
rule="|---|---"
for mode in $modes; do header+=" | $mode [s]"; rule+="|---"; done
echo; echo "$header |"; echo "$rule|"
for policy in "${policies[@]}"; do
    for threads in 1 2; do
        row="| $policy | $threads"
        for mode in $modes; do
            # shellcheck disable=SC2086
            row+=" | $(median ${result["$mode|$policy|$threads"]})"
        done
        echo "$row |"
    done
done
echo; echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
