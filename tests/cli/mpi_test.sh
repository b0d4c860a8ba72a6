#!/usr/bin/env bash
# `undulate sweep`, `batch` and `field` under mpirun (docs/parallel.md): the files of 2 and 3 ranks
# equal a serial run's byte for byte; a failed point is a failed row; a rank-0 error ends the
# job with one line; a killed MPI sweep resumes from its journal to the serial bytes.
# Usage: mpi_test.sh PATH/TO/undulate WORKDIR DATA_DIR PATH/TO/parallel_job_test
set -u
undulate=$(realpath "$1")
work=$2
data=$(realpath "$3")
job_test=$(realpath "$4")
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
passed=0
failed=0

# OpenMPI in a container, as root and without a network (CI runs fresh Debian bookworm as root):
# shared memory between the ranks on this host only, no ptrace-based single copy (often denied
# in containers), local launch only.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm=isolated
mpi() {  # mpi RANKS THREADS command... (a hang fails the test instead of the CI job)
  local ranks=$1 threads=$2
  shift 2
  timeout 300 mpirun --oversubscribe -np "$ranks" -x OMP_NUM_THREADS="$threads" "$@"
}

ok() { passed=$((passed + 1)); }
fail() { echo "FAIL $*"; failed=$((failed + 1)); }

# same NAME DIR_A DIR_B FILE...: the files are equal byte for byte
same() {
  local name=$1 a=$2 b=$3
  shift 3
  for f in "$@"; do
    if cmp -s "$a/$f" "$b/$f"; then ok; else
      fail "$name: $a/$f and $b/$f differ"; diff "$a/$f" "$b/$f" | head -5; fi
  done
}

# run NAME EXPECTED_STATUS DIR command...: runs in DIR (so --out is the same relative path in
# every run, as the command line recorded in the files), stdout to DIR/out.txt
run() {
  local name=$1 status=$2 dir=$3
  shift 3
  mkdir -p "$dir"
  (cd "$dir" && "$@" >out.txt 2>err.txt)
  local got=$?
  if [ "$got" -eq "$status" ]; then ok; else fail "$name: exit $got, expected $status"; cat "$dir/err.txt"; fi
}

# A sweep whose points differ in cost (limbs and their contact; the solve per shape).
sweep=(-q sweep lizard-kadwa --set body.elements=16 --gait circle:r=5,direction=cw
       --vary limbs.gamma=0:1:6 --vary limbs.length=0.05,0.3 --steps 60 --out s)
run sweep-serial 0 serial "$undulate" "${sweep[@]}"
run sweep-np2 0 np2 mpi 2 1 "$undulate" "${sweep[@]}"
same sweep-np2 serial/s np2/s sweep.csv sweep.json
same sweep-np2-stdout serial np2 out.txt
# Three ranks of two threads each: OpenMP inside the ranks, rank 0 evaluating beside serving.
run sweep-np3 0 np3 mpi 3 2 "$undulate" "${sweep[@]}"
same sweep-np3 serial/s np3/s sweep.csv sweep.json
[ ! -e np2/.s.sweep-journal ] && ok || fail "sweep-np2: journal left behind"
[ "$(ls -A np2/s)" = "$(ls -A serial/s)" ] && ok || fail "sweep-np2: other files than serial: $(ls -A np2/s)"

# One bad point (one solver iteration cannot converge): its row fails with its status, the job
# finishes with exit 1 and one error line, and the files equal the serial run's.
bad=(-q sweep lizard-kadwa --set body.elements=16 --gait circle:r=5,direction=cw
     --vary solver.max_iterations=1,100 --vary limbs.gamma=0,0.5 --steps 40 --out b)
run bad-serial 1 serial "$undulate" "${bad[@]}"
run bad-np2 1 np2 mpi 2 1 "$undulate" "${bad[@]}"
same bad-np2 serial/b np2/b sweep.csv sweep.json
grep -q "^1,0,nan,.*did not converge" np2/b/sweep.csv && grep -q "^100,0,[-0-9]" np2/b/sweep.csv && ok ||
  fail "bad-np2: no failed row for max_iterations 1 beside an ok row"
[ "$(grep -c '^undulate: computation failed: 2 of 4 sweep points failed' np2/err.txt)" = 1 ] && ok ||
  { fail "bad-np2: not one error line"; cat np2/err.txt; }

# Rank 0 cannot write its output (the folder is a file) while rank 1 waits for work: one line,
# exit 2, no hang.
touch np2/not_a_folder
run rank0-error 2 np2 mpi 2 1 "$undulate" -q sweep purcell-viscous --gait circle:r=0.5 \
  --vary substrate.drag_ratio=1:3:3 --steps 40 --out not_a_folder
[ "$(grep -c '^undulate: error:' np2/err.txt)" = 1 ] && ok || { fail "rank0-error: not one error line"; cat np2/err.txt; }
# A bad argument: every rank finds it; one line, exit 2.
run bad-vary 2 np2 mpi 2 1 "$undulate" sweep purcell-viscous --gait circle:r=0.5 --vary nope
[ "$(grep -c '^undulate: error: --vary nope' np2/err.txt)" = 1 ] && ok || { fail "bad-vary: not one error line"; cat np2/err.txt; }
# field: the grid's rows over the ranks (limbs: contact and tip-over columns); the files equal the
# serial run's. A point that fails fails the job with the serial run's line and leaves no folder.
field=(-q field lizard-kadwa --set body.elements=16 --grid 9 --out f)
run field-serial 0 serial "$undulate" "${field[@]}"
run field-np2 0 np2 mpi 2 1 "$undulate" "${field[@]}"
same field-np2 serial/f np2/f field.csv field.json
run field-np3 0 np3 mpi 3 2 "$undulate" "${field[@]}"
same field-np3 serial/f np3/f field.csv field.json
bad_field=(-q field lizard-kadwa --set body.elements=16 --set solver.max_iterations=1 --grid 5
           --out bf)
run bad-field-serial 1 serial "$undulate" "${bad_field[@]}"
run bad-field-np2 1 np2 mpi 2 1 "$undulate" "${bad_field[@]}"
[ ! -e np2/bf ] && [ "$(grep -c '^undulate: computation failed: force balance did not converge' \
  np2/err.txt)" = 1 ] && ok || { fail "bad-field-np2: a folder or not one error line"; cat np2/err.txt; }
grep "^undulate:" serial/err.txt | cmp -s - <(grep "^undulate:" np2/err.txt) && ok ||
  fail "bad-field-np2: not the serial run's error line"

# Other commands run on the first rank alone; --help prints once.
run gait-np2 0 np2 mpi 2 1 "$undulate" -q gait purcell-viscous --gait circle:r=0.5 --steps 40 --out g
run gait-serial 0 serial "$undulate" -q gait purcell-viscous --gait circle:r=0.5 --steps 40 --out g
same gait-np2 serial/g np2/g gait.json
run help-np2 0 np2 mpi 2 1 "$undulate" sweep --help
[ "$(grep -c '^Usage' np2/out.txt)" = 1 ] && ok || fail "help-np2: printed $(grep -c '^Usage' np2/out.txt) times"

# Killed part-way under MPI and rerun under MPI: the rest is computed, the bytes are serial's.
slow=(-q sweep lizard-kadwa --set body.elements=16 --gait circle:r=5,direction=cw
      --vary limbs.gamma=0:1:41 --vary limbs.length=0.05,0.3 --steps 800 --out r)
run resume-serial 0 serial "$undulate" "${slow[@]}"
mkdir -p resumed
(cd resumed && exec mpirun --oversubscribe -np 2 -x OMP_NUM_THREADS=1 "$undulate" "${slow[@]}" \
  >/dev/null 2>&1) &
pid=$!
for _ in $(seq 1 3000); do
  [ "$(cat resumed/.r.sweep-journal 2>/dev/null | wc -l)" -ge 4 ] && break
  sleep 0.02
done
kill -s TERM $pid; wait $pid 2>/dev/null
rows_before=$(($(cat resumed/.r.sweep-journal 2>/dev/null | wc -l) - 1))
run resume-np2 0 resumed mpi 2 1 "$undulate" "${slow[@]}"
same resume-np2 serial/r resumed/r sweep.csv sweep.json
[ "$rows_before" -ge 3 ] && [ "$rows_before" -lt 82 ] && [ ! -e resumed/.r.sweep-journal ] && ok ||
  fail "resume-np2: $rows_before rows of 82 were kept by the killed run"

# batch: trials of different cost and one that fails, over 2 and 3 ranks.
{
  echo "path,config,species"
  for i in 1 2; do
    echo "$data/lamprey/lampreydata.csv,$data/lamprey/trial.toml,lamprey"
    echo "$data/prickleback/XMUC02_Trial1_sleap-1.csv,$data/prickleback/trial.toml,prickleback"
  done
  echo "$work/missing.csv,,none"
} >manifest.csv
batch=(-q batch "$work/manifest.csv" --out t --compare sigma:species)
run batch-serial 0 serial "$undulate" "${batch[@]}"
run batch-np2 0 np2 mpi 2 1 "$undulate" "${batch[@]}"
same batch-np2 serial/t np2/t trials.csv groups.csv batch.json
same batch-np2-stdout serial np2 out.txt
run batch-np3 0 np3 mpi 3 2 "$undulate" "${batch[@]}"
same batch-np3 serial/t np3/t trials.csv groups.csv batch.json
grep -q "missing.csv.*,error," np2/t/trials.csv && ok || fail "batch-np2: no failed row for the missing trial"

# The task protocol itself (tests/parallel/job_test.cpp): its last rank leaves early with code 3.
for ranks in 2 3; do
  run job-np$ranks 3 job mpi $ranks 2 "$job_test"
  grep -q "^left early (rank $((ranks - 1)))$" job/err.txt && ! grep -q FAIL job/err.txt && ok ||
    { fail "job-np$ranks"; cat job/err.txt; }
done

# Rank 0 ends the job while another rank asks in a run that rank 0 never makes: stopped, code 5.
for ranks in 2 3; do
  run job-root-leaves-np$ranks 5 job mpi $ranks 2 "$job_test" root-leaves-ahead
  ! grep -q FAIL job/err.txt && ok || { fail "job-root-leaves-np$ranks"; cat job/err.txt; }
done

# Started by mpirun (its environment) but with no plugin where an executable outside the build
# tree looks for it (beside it, with its other library): one line, exit 2, before any MPI.
elsewhere=$(mktemp -d)
cp "$undulate" "$elsewhere/undulate"
placement=$(dirname "$undulate")/libundulate_thread_placement.so
[ ! -f "$placement" ] || cp "$placement" "$elsewhere/"
OMPI_COMM_WORLD_SIZE=2 "$elsewhere/undulate" --version > elsewhere.out 2> elsewhere.err
status=$?
[ "$status" -eq 2 ] && [ "$(wc -l < elsewhere.err)" -eq 1 ] &&
  grep -q "MPI plugin could not be loaded" elsewhere.err && ok ||
  { fail "no plugin: exit $status"; cat elsewhere.err; }
rm -rf "$elsewhere"

echo "mpi_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
