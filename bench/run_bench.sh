#!/usr/bin/env bash
# Build rockdem_bench (Release, in build-bench/) and time World::step on the three benchmark specimens,
# single-threaded and with 2 OpenMP threads. Results: build-bench/bench_results/*.json (and the console).
#   bench/run_bench.sh                  # build + specimens + both thread counts
#   bench/run_bench.sh --benchmark_filter=a2d_2k    # extra flags go to the benchmark program
# Environment: ROCKDEM_BENCH_STEPS_SCALE=k multiplies the timed steps (default 1: 2000 / 50 / 50 steps).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build-bench
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DROCKDEM_BUILD_BENCH=ON -DROCKDEM_BUILD_TESTS=OFF >/dev/null
cmake --build "$BUILD" --target rockdem_bench
BIN="$BUILD/bench/rockdem_bench"
OUT="$BUILD/bench_results"
mkdir -p "$OUT"

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%Y-%m-%dT%H:%MZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== specimens"
"$BIN" --rockdem_specimens

for threads in 1 2; do
  echo "== OMP_NUM_THREADS=$threads"
  OMP_NUM_THREADS=$threads OMP_PROC_BIND=false "$BIN" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out="$OUT/threads_$threads.json" --benchmark_out_format=json "$@"
done
