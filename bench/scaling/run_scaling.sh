#!/bin/bash
# Issue 5's scaling study in one command (bench/SCALING.md):
#   bench/scaling/run_scaling.sh [--quick] [extra bench_scaling arguments]
# Builds bench_scaling and bench_memory in build-scale/ if needed, runs the study
# (scaling.csv), the fresh-process memory measurements (memory.txt), then analyse.py
# (scaling.png and the summary on stdout, also saved as summary.txt). Outputs go to
# $WENN_SCALING_OUT (default build-scale/scaling/). --quick: sizes up to 1e6 only.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${WENN_SCALING_BUILD:-$root/build-scale}"
out="${WENN_SCALING_OUT:-$build/scaling}"
quick=0
args=()
for a in "$@"; do
  if [ "$a" = "--quick" ]; then quick=1; fi
  args+=("$a")
done

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3
fi
cmake --build "$build" -j2 --target bench_scaling bench_memory
mkdir -p "$out"
scal="$build/bench/scaling/bench_scaling"
mem="$build/bench/bench_memory"

t0=$(date +%s)
{
  echo "date_start $(date -u '+%Y-%m-%dT%H:%M:%SZ')"
  echo "uptime_start $(uptime)"
  echo "nproc $(nproc)"
  echo "cpu $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  echo "mem_total_kB $(grep MemTotal /proc/meminfo | awk '{print $2}')"
} > "$out/machine.txt"

"$scal" --out "$out/scaling.csv" --tmp "$out" "${args[@]}" | tee "$out/scaling.log"

# Peak memory per neuron, one fresh process each: bench_memory at its fixed 1024 x 1024
# (30% obstacles), and bench_scaling --memory at the largest 2-D size of the study (20%).
if [ "$quick" = 1 ]; then side=1000; else side=4000; fi
: > "$out/memory.txt"
for m in field event sweep bfs; do
  for t in 1 2; do
    if [ "$m" = field ] || [ "$m" = bfs ]; then [ "$t" = 1 ] || continue; fi
    echo "bench_memory $("$mem" "$m" "$t")" | tee -a "$out/memory.txt"
    echo "bench_scaling $("$scal" --memory "$m" "$side" 0.2 "$t")" | tee -a "$out/memory.txt"
  done
done

{
  echo "uptime_end $(uptime)"
  echo "date_end $(date -u '+%Y-%m-%dT%H:%M:%SZ')"
  echo "study_seconds $(( $(date +%s) - t0 ))"
} >> "$out/machine.txt"

WENN_SCALING_QUICK=$quick /usr/bin/python3 "$here/analyse.py" "$out" | tee "$out/summary.txt"
