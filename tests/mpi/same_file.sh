#!/usr/bin/env bash
# One MPI test (tests/mpi/CMakeLists.txt): a field run as one process and under mpirun
# with each rank count given, the run files compared (h5diff, and h5dump's text of every
# dataset and attribute, which must be identical), each file written by the ranks
# verified and replayed by one process, and no temporary file left beside them.
#   same_file.sh FIELD_CASE WENN MPIEXEC "2 3" FIELD_CASE_ARGS...
set -euo pipefail
case_bin=$1 wenn=$2 mpiexec=$3 ranks=$4
# Containers often forbid the cross-process memory reads of Open MPI's shared-memory
# transport (CMA); copying through its buffers works everywhere.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
shift 4
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$case_bin" "$@" --out "$dir/one.h5"
h5dump "$dir/one.h5" | tail -n +2 >"$dir/one.txt"
for np in $ranks; do
  # Root in CI, more ranks than cores: both need saying to Open MPI.
  "$mpiexec" --allow-run-as-root --oversubscribe -np "$np" "$case_bin" "$@" --out "$dir/np$np.h5"
  h5diff "$dir/one.h5" "$dir/np$np.h5"
  h5dump "$dir/np$np.h5" | tail -n +2 >"$dir/np$np.txt"
  if ! cmp -s "$dir/one.txt" "$dir/np$np.txt"; then
    echo "same_file: h5dump of the $np-rank file differs from one process's:"
    diff "$dir/one.txt" "$dir/np$np.txt" | head -20
    exit 1
  fi
  "$wenn" verify "$dir/np$np.h5" >"$dir/verify.txt" || { cat "$dir/verify.txt"; exit 1; }
  "$wenn" replay "$dir/np$np.h5" >/dev/null
done
stray=$(find "$dir" -name '*.tmp')
if [ -n "$stray" ]; then
  echo "same_file: temporary files left: $stray"
  exit 1
fi
echo "same_file: one process and $ranks ranks wrote the same file ($(wc -l <"$dir/one.txt") lines of h5dump)"
