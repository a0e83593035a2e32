#!/usr/bin/env bash
# `wenn simulate` under mpirun (tests/mpi/CMakeLists.txt), one check a call:
#   cli.sh WENN MPIEXEC same_file    the run file and the summary equal one process's
#   cli.sh WENN MPIEXEC bad_input    a bad goal, --compress lz4 and `wenn verify` over
#                                    ranks: exit 2, one line, no file
#   cli.sh WENN MPIEXEC rank_refuses one rank's memory guard refuses: that rank says so,
#                                    every rank ends with exit 2, no file
#   cli.sh WENN MPIEXEC rank_lacks_map  one rank cannot read the map: it says so, every
#                                    rank ends with exit 2, no file
#   cli.sh WENN MPIEXEC rank_dies    a rank killed mid-run (stopped at a wavefront by
#                                    WENN_STOP_AT, then SIGKILL): the run ends, no file
#   cli.sh WENN MPIEXEC plan SCENARIO [MODES [RANKS]]  `wenn plan` over 2 and 3 ranks (or RANKS) writes the
#                                    file one process writes, with its exit code and
#                                    stderr; its summary says the same but times
#   cli.sh WENN MPIEXEC plan_share SCENARIO OVER UNDER  the coordination space's memory
#                                    guard weighs a rank's share (OVER: a --max-memory that
#                                    one process refuses and 2 ranks pass, UNDER: one that
#                                    refuses a rank)
set -euo pipefail
wenn=$1 mpiexec=$2 check=$3
scenario=${4:-}
modes=${5:-event sweep} # plan: the steppers to run it with
ranks=${6:-2 3}         # plan: the numbers of ranks
share=${5:-} less=${6:-} # plan_share: a --max-memory over one rank's share, one under it
# Containers often forbid the cross-process memory reads of Open MPI's shared-memory
# transport (CMA); copying through its buffers works everywhere.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
# -q: Open MPI's own banners left out, so that stderr holds what wenn says.
mpi=("$mpiexec" -q --allow-run-as-root --oversubscribe)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
# A 300 x 200 map, a quarter of it walls, fixed seed; the start and goal kept free.
/usr/bin/python3 - <<'PY'
import random
random.seed(30)
w, h = 300, 200
px = bytearray(255 if random.random() > 0.25 else 0 for _ in range(w * h))
for x, y in ((10, 10), (250, 150)):
    px[y * w + x] = 255
wall = next(i for i, v in enumerate(px) if v == 0)
open("wall.txt", "w").write("%d %d\n" % (wall % w, wall // w))
open("map.pgm", "wb").write(b"P5\n%d %d\n255\n" % (w, h) + bytes(px))
PY
mkdir one ranks
# Run from one/ and ranks/ with the same arguments, so that the files' command_line
# attributes are the same.
args=(simulate --map ../map.pgm --goal 10 10 --start 250 150 --neighbourhood 2 --threads 1)
fail() { echo "cli.sh $check: $*"; exit 1; }
no_files() {
  local left
  left=$(find . -name '*.h5' -o -name '*.tmp')
  [ -z "$left" ] || fail "files left: $left"
}

# mpirun with the given arguments must end with exit 2, one line on stderr matching $1,
# and no file.
expect_refusal() {
  local want=$1
  shift
  set +e
  "${mpi[@]}" "$@" >out.txt 2>err.txt
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "exit $rc, expected 2: $(cat err.txt)"
  [ "$(wc -l <err.txt)" -eq 1 ] || fail "expected one line on stderr, got: $(cat err.txt)"
  grep -q -- "$want" err.txt || fail "expected '$want' in: $(cat err.txt)"
  no_files
}
# Rank 0 runs the plain command, rank 1 (MPMD) the one given.
rank1_fails() {
  local want=$1
  shift
  expect_refusal "$want" -np 1 "$wenn" "${args[@]}" --out x.h5 : -np 1 "$wenn" "$@"
}

case $check in
same_file)
  for mode in event sweep; do
    (cd one && "$wenn" "${args[@]}" --mode "$mode" --out run.h5 >../one.txt)
    h5dump one/run.h5 | tail -n +2 >one.dump
    for np in 2 3; do
      (cd ranks && "${mpi[@]}" -np "$np" "$wenn" "${args[@]}" --mode "$mode" --out run.h5 >../ranks.txt)
      h5diff one/run.h5 ranks/run.h5 || fail "$mode, $np ranks: h5diff differs"
      h5dump ranks/run.h5 | tail -n +2 >ranks.dump
      cmp -s one.dump ranks.dump || fail "$mode, $np ranks: h5dump differs"
      # The summary says what one process's says: neurons, cycles, the start.
      for key in neurons cycles start; do
        [ "$(grep "^  $key " one.txt)" = "$(grep "^  $key " ranks.txt)" ] ||
          fail "$mode, $np ranks: summary line '$key' differs"
      done
      grep -q "$np ranks" ranks.txt || fail "the summary does not name $np ranks"
      "$wenn" verify ranks/run.h5 >/dev/null || fail "verify of the $np-rank file failed"
      "$wenn" replay ranks/run.h5 --cycle 40 >/dev/null || fail "replay of the $np-rank file failed"
      rm ranks/run.h5
    done
    rm one/run.h5
  done
  ;;
bad_input)
  cd ranks
  read -r wx wy <../wall.txt
  expect_refusal "is on an obstacle" -np 2 "$wenn" simulate --map ../map.pgm --goal "$wx" "$wy" --out x.h5
  expect_refusal "is off the map" -np 2 "$wenn" simulate --map ../map.pgm --goal 400 10 --out x.h5
  expect_refusal "expected --compress none" -np 2 "$wenn" "${args[@]}" --compress lz4 --out x.h5
  "$wenn" "${args[@]}" --out ../one.h5 >/dev/null
  expect_refusal "runs as one process" -np 2 "$wenn" verify ../one.h5
  rm ../one.h5
  ;;
rank_refuses)
  cd ranks
  # MPMD: rank 1 alone gets a limit its slab exceeds.
  rank1_fails "^wenn: rank 1 of 2: ../map.pgm: expected a field that fits in memory" \
    "${args[@]}" --max-memory 1K --out x.h5
  ;;
rank_lacks_map)
  cd ranks
  # MPMD: rank 1 alone is given a map that is not there (a machine without the file).
  rank1_fails "^wenn: rank 1 of 2: ../none.pgm: cannot open" \
    simulate --map ../none.pgm --goal 10 10 --out x.h5
  ;;
rank_dies)
  cd ranks
  # Rank 1 stops itself at wavefront 20 (stop_point, SIGSTOP) after writing its process
  # id; the test waits for that state, kills it, and waits for mpirun.
  "${mpi[@]}" -np 2 bash -c '
    if [ "$OMPI_COMM_WORLD_RANK" = 1 ]; then echo $$ >rank1.pid; export WENN_STOP_AT=wavefront=20; fi
    exec "$0" "$@"' "$wenn" "${args[@]}" --mode event --out x.h5 >out.txt 2>err.txt &
  launcher=$!
  # Observable states only: the pid file, then the process's state T (stopped).
  while [ ! -s rank1.pid ]; do
    kill -0 "$launcher" 2>/dev/null || fail "mpirun ended before rank 1 started: $(cat err.txt)"
    sleep 0.05
  done
  pid=$(cat rank1.pid)
  while [ "$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null)" != T ]; do
    kill -0 "$pid" 2>/dev/null || fail "rank 1 ended before its stop point: $(cat err.txt)"
    sleep 0.05
  done
  # The temporary file exists now (created before the first cycle).
  [ -n "$(find . -name '.x.h5.*.tmp')" ] || fail "no temporary file while the run was under way"
  kill -KILL "$pid"
  set +e
  wait "$launcher"
  rc=$?
  set -e
  [ "$rc" -ne 0 ] || fail "mpirun exited 0 after a rank was killed"
  no_files
  ;;
plan)
  # The scenario's own exit code (0, or 3 when no schedule exists) and stderr over ranks
  # as in one process.
  run_plan() { # DIR OUT ERR [MPI PREFIX...] : wenn plan in DIR, its exit code in DIR/rc
    local in=$1 out=$2 err=$3
    shift 3
    set +e
    (cd "$in" && "$@" "$wenn" plan "$scenario" --mode "$mode" --threads 1 --out run.h5 \
      >"../$out" 2>"../$err")
    echo $? >"$in/rc"
    set -e
  }
  for mode in $modes; do
    run_plan one one.txt one.err
    [ "$(cat one/rc)" = 0 ] || [ "$(cat one/rc)" = 3 ] || fail "plan, $mode: exit $(cat one/rc)"
    h5dump one/run.h5 | tail -n +2 >one.dump
    for np in $ranks; do
      run_plan ranks ranks.txt ranks.err "${mpi[@]}" -np "$np"
      [ "$(cat one/rc)" = "$(cat ranks/rc)" ] ||
        fail "plan, $mode, $np ranks: exit $(cat ranks/rc), one process $(cat one/rc)"
      cmp -s one.err ranks.err || fail "plan, $mode, $np ranks: stderr differs: $(cat ranks.err)"
      h5dump ranks/run.h5 | tail -n +2 >ranks.dump
      cmp -s one.dump ranks.dump || fail "plan, $mode, $np ranks: h5dump differs"
      # Seconds aside, the same summary.
      strip() { sed -E 's/[0-9.]+ s\b/T s/g' "$1"; }
      [ "$(strip one.txt)" = "$(strip ranks.txt)" ] || {
        diff <(strip one.txt) <(strip ranks.txt) | head
        fail "plan, $mode, $np ranks: the summary differs"
      }
      rm ranks/run.h5
    done
    rm one/run.h5
  done
  ;;
plan_share)
  # The coordination space's memory guard over ranks weighs a rank's share: SCENARIO at
  # one cell a sample, under a --max-memory that one process refuses (the whole space),
  # runs over 2 ranks to the same field and schedule as one process without the limit;
  # given to rank 1 alone (MPMD), a limit under its share makes it say so, and every
  # rank ends with exit 2, no file.
  { cat "$scenario"; echo "coordination_axes fine"; } >fine.ws
  plan_args=(plan ../fine.ws --mode event --threads 1 --out x.h5)
  cd one
  "$wenn" "${plan_args[@]}" >/dev/null
  cd ../ranks
  set +e
  "$wenn" "${plan_args[@]}" --max-memory "$share" >out.txt 2>err.txt
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "one process under --max-memory $share: exit $rc"
  grep -q "the coordination space of" err.txt || fail "one process refused otherwise: $(cat err.txt)"
  no_files
  "${mpi[@]}" -np 2 "$wenn" "${plan_args[@]}" --max-memory "$share" >out.txt
  for object in /fields/coordination /schedule /schedule_samples; do
    h5diff ../one/x.h5 x.h5 "$object" || fail "$object differs from one process's"
  done
  rm x.h5
  expect_refusal "^wenn: rank 1 of 2: ../fine.ws: the coordination space of" \
    -np 1 "$wenn" "${plan_args[@]}" : -np 1 "$wenn" "${plan_args[@]}" --max-memory "$less"
  ;;
*)
  fail "unknown check"
  ;;
esac
echo "cli.sh $check: passed"
