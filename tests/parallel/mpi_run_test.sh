#!/bin/bash
# `granum run` and `restart` under mpirun (docs/parallel.md), test mpi_run (label mpi):
#  1. the pour and settle of 5,000 grains (tests/parallel/cases/pour_settle.toml) on 2, 3 and 4 ranks
#     of one thread and on 2 ranks of 2 threads writes byte-identical particles_final.csv,
#     series.csv, tracked.csv and ParaView frames to the serial run's;
#  2. a servo-driven plate (tests/parallel/cases/servo_press.toml) on 2 and 3 ranks: the serial bytes;
#  3. a run on 2 ranks killed with kill -9 after its first checkpoint and restarted from its folder
#     on 3 ranks ends with the serial run's bytes;
#  4. a blow-up on 2 ranks ends with exit status 3 and the serial run's report and blown-up frame;
#  5. a run whose rank is killed ends (no hang) with a nonzero exit status.
# Usage: mpi_run_test.sh GRANUM MPIEXEC
set -u
granum=$1
mpiexec=$2
case_file=$(dirname "$0")/cases/pour_settle.toml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export TMPDIR=$work/tmp  # the ranks' scratch folders, checked below
mkdir -p "$TMPDIR"
fail=0
say() { echo "mpi_run: $*"; }
same() {  # same REF DIR WHAT
  local f
  for f in particles_final.csv series.csv tracked.csv; do
    if ! cmp -s "$1/$f" "$2/$f"; then
      say "FAIL $3: $f differs from the serial run's: $(cmp "$1/$f" "$2/$f" 2>&1)"
      fail=1
    fi
  done
  if [ -d "$1/vtk" ] && ! diff -rq "$1/vtk" "$2/vtk" > /dev/null; then
    say "FAIL $3: ParaView frames differ: $(diff -rq "$1/vtk" "$2/vtk" | head -3)"
    fail=1
  fi
}
mpi() { "$mpiexec" --oversubscribe -x OMP_WAIT_POLICY=passive "$@"; }

OMP_NUM_THREADS=1 "$granum" run "$case_file" --out "$work/serial" -q 2> "$work/serial.err" ||
  { say "FAIL the serial run: $(cat "$work/serial.err")"; exit 1; }
for n in 2 3 4; do
  mpi -np $n -x OMP_NUM_THREADS=1 "$granum" run "$case_file" --out "$work/r$n" -q 2> "$work/r$n.err" ||
    { say "FAIL $n ranks: exit $?: $(tail -5 "$work/r$n.err")"; fail=1; continue; }
  same "$work/serial" "$work/r$n" "$n ranks"
  grep -q "\"ranks\": $n" "$work/r$n/run.json" || { say "FAIL $n ranks: run.json does not record $n ranks"; fail=1; }
done
mpi -np 2 -x OMP_NUM_THREADS=2 "$granum" run "$case_file" --out "$work/r2x2" -q 2> "$work/r2x2.err" ||
  { say "FAIL 2 ranks x 2 threads: $(tail -5 "$work/r2x2.err")"; fail=1; }
same "$work/serial" "$work/r2x2" "2 ranks x 2 threads"
leftover=$(ls -d "$TMPDIR"/granum-rank* 2> /dev/null | wc -l)

# a servo (tests/parallel/cases/servo_press.toml): the plate's motion and the stage that ends on its
# pressure read every rank's wall rows each step
servo_case=$(dirname "$0")/cases/servo_press.toml
OMP_NUM_THREADS=1 "$granum" run "$servo_case" --out "$work/sv" -q 2> "$work/sv.err" ||
  { say "FAIL the serial servo run: $(tail -3 "$work/sv.err")"; fail=1; }
for n in 2 3; do
  mpi -np $n -x OMP_NUM_THREADS=1 "$granum" run "$servo_case" --out "$work/sv$n" -q 2> "$work/sv$n.err" ||
    { say "FAIL the servo on $n ranks: $(tail -3 "$work/sv$n.err")"; fail=1; continue; }
  for f in particles_final.csv series.csv; do
    cmp -s "$work/sv/$f" "$work/sv$n/$f" || { say "FAIL the servo on $n ranks: $f differs from the serial run's"; fail=1; }
  done
done
grep -q "stage 'hold' ended .*(condition)" "$work/sv/events.csv" ||
  { say "FAIL the servo case's plate never reached its pressure: the case no longer tests the servo"; fail=1; }

# kill -9 on 2 ranks after the first checkpoint, restart on 3 ranks
mpi -np 2 -x OMP_NUM_THREADS=1 "$granum" run "$case_file" --out "$work/killed" -q 2> /dev/null &
job=$!
for _ in $(seq 600); do
  [ -e "$work/killed/checkpoints/step_000000004000.ckpt" ] && break
  sleep 0.1
done
pkill -9 -f -- "--out $work/killed" 2> /dev/null
wait $job 2> /dev/null
if [ -e "$work/killed/particles_final.csv" ]; then
  say "FAIL the run ended before it could be killed; the test needs a longer case"
  fail=1
fi
mpi -np 3 -x OMP_NUM_THREADS=1 "$granum" restart "$work/killed" -q 2> "$work/restart.err" ||
  { say "FAIL the restart on 3 ranks: $(tail -5 "$work/restart.err")"; fail=1; }
same "$work/serial" "$work/killed" "killed on 2 ranks, restarted on 3"

# a blow-up (grains far too soft for the pour) on 2 ranks: exit status 3, the serial run's report
# (the grains named, the causes) and blown-up state
soft="--set material.glass.youngs_modulus=2e3"
OMP_NUM_THREADS=1 "$granum" run "$case_file" --out "$work/bs" -q $soft 2> "$work/bs.err"
mpi -np 2 -x OMP_NUM_THREADS=1 "$granum" run "$case_file" --out "$work/b2" -q $soft 2> "$work/b2.err"
status=$?
report() { sed -n '/the simulation blew up/,/^  note:/p' "$1"; }
if [ $status -ne 3 ]; then
  say "FAIL a blow-up on 2 ranks exits with $status, not 3: $(tail -3 "$work/b2.err")"
  fail=1
elif [ -z "$(report "$work/bs.err")" ] || [ "$(report "$work/bs.err")" != "$(report "$work/b2.err")" ]; then
  say "FAIL the blow-up report on 2 ranks is not the serial one: $(diff <(report "$work/bs.err") <(report "$work/b2.err") | head -5)"
  fail=1
elif ! diff -rq "$work/bs/blowup/blown_up" "$work/b2/blowup/blown_up" > /dev/null; then
  say "FAIL the blown-up frame on 2 ranks is not the serial one"
  fail=1
fi

# a rank that dies: the run must end, with a nonzero status, never hang
mpi -np 2 -x OMP_NUM_THREADS=1 "$granum" run "$case_file" --out "$work/dies" -q 2> "$work/dies.err" &
job=$!
for _ in $(seq 600); do
  [ -e "$work/dies/checkpoints" ] && break
  sleep 0.1
done
sleep 0.5
victim=$(pgrep -f -- "^$granum run $case_file --out $work/dies" | tail -1)  # a rank, not mpiexec
if [ -z "$victim" ]; then
  say "FAIL no rank of the run to kill was found"
  fail=1
else
  kill -9 "$victim"
fi
code=0
timeout 120 tail --pid=$job -f /dev/null || code=124
wait $job
status=$?
if [ $code -eq 124 ]; then
  say "FAIL a run whose rank was killed hangs"
  fail=1
  pkill -9 -f -- "--out $work/dies"
elif [ $status -eq 0 ]; then
  say "FAIL a run whose rank was killed exited with status 0"
  fail=1
else
  say "a killed rank ends the run with status $status: $(grep -m1 -i "exited\|killed\|signal" "$work/dies.err")"
fi
[ "$leftover" -eq 0 ] || { say "FAIL the ranks' scratch folders were left behind"; fail=1; }
[ $fail -eq 0 ] && say "all passed (1 to 4 ranks, 2 x 2 threads, a servo, kill -9 and restart on 3 ranks, a blow-up, a killed rank)"
exit $fail
