#!/usr/bin/env bash
# `wenn plan` over MPI ranks against one process: each process's peak memory (max RSS),
# its wall time and the coordination field's time, on case 8 with one cell a sample
# (coordination_axes fine) at a given coordination_spacing, and whether the ranks' run
# file equals one process's (h5diff, the command_line attribute aside). bench/README.md,
# "Over MPI ranks".
#
#   bench/mpi/plan_memory.sh WENN [SPACING] ["RANKS"]
#
# WENN is the MPI build's binary (build-mpi/wenn); SPACING defaults to 0.15 world units
# (case 8's default is 0.5: 8.2e6 cells; 0.15: 3.0e8; 0.1: 1.0e9), RANKS to "2 3".
set -euo pipefail
wenn=$(realpath "$1")
spacing=${2:-0.15}
ranks=${3:-2 3}
here=$(cd "$(dirname "$0")" && pwd)
export OMPI_MCA_btl_vader_single_copy_mechanism=none
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
{
  cat "$here/../../scenarios/case8.ws"
  echo "coordination_axes fine"
  echo "coordination_spacing $spacing"
} >case8.ws
echo "# $(date -u +%FT%TZ), $(git -C "$here" rev-parse --short HEAD), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| processes | wall s | coordination field s | max RSS a process, MiB | run file |"
echo "|---|---|---|---|---|"
one() { # NP: runs and prints a row
  local np=$1 prefix=()
  [ "$np" -eq 1 ] || prefix=(mpirun -q --allow-run-as-root --oversubscribe --bind-to none -np "$np")
  local t0 t1
  t0=$(date +%s.%N)
  # Each process its own file of its peak: rss.PID.
  "${prefix[@]}" bash -c 'exec /usr/bin/time -f "maxrss_kb %M" -o "rss.$$" "$@"' _ "$wenn" plan \
    case8.ws --mode event --threads 1 --out "run$np.h5" >"out$np.txt"
  t1=$(date +%s.%N)
  local rss field same=
  rss=$(cat rss.* | awk '/maxrss_kb/ {printf "%s%.0f", sep, $2 / 1024; sep=", "}')
  rm -f rss.*
  field=$(grep -A8 "coordination of" "out$np.txt" | sed -nE 's/.*field ([0-9.]+) s$/\1/p')
  if [ "$np" -ne 1 ]; then
    # Only the command line may differ (the file names).
    local report
    report=$(h5diff run1.h5 "run$np.h5" || true)
    same="differs"
    [ "$report" != "$(printf 'attribute: <command_line of </>> and <command_line of </>>\n1 differences found')" ] ||
      same="= one process's"
    rm "run$np.h5"
  fi
  printf '| %s | %.1f | %s | %s | %s |\n' "$np" "$(echo "$t1 - $t0" | bc)" "$field" "$rss" "$same"
}
one 1
for np in $ranks; do one "$np"; done
grep -m1 "axes " out1.txt
