#!/usr/bin/env bash
# Restart equivalence at the program level: a run killed with SIGKILL between two checkpoints and
# continued with `granum restart` ends bitwise where an uninterrupted run ends (particles_final.csv,
# written with %.17g, and series.csv compared byte for byte); a run stopped with SIGTERM exits 4
# with a checkpoint and continues the same way.
# Usage: restart_test.sh GRANUM_BINARY CASE WORK_DIR
set -u
granum=$1
case_file=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

"$granum" run "$case_file" --out "$work/ref" -q || fail "uninterrupted run exited $?"

# start a run, wait for its first periodic checkpoint and a moment more, stop it with signal $1
stop_between_checkpoints() {
  local sig=$1 out=$2
  "$granum" run "$case_file" --out "$out" -q &
  local pid=$!
  for _ in $(seq 1 3000); do
    compgen -G "$out/checkpoints/step_*.ckpt" > /dev/null && break
    kill -0 $pid 2> /dev/null || break
    sleep 0.01
  done
  sleep 0.05
  kill -0 $pid 2> /dev/null || fail "the run ended before it could be stopped; make the case longer"
  kill -"$sig" $pid
  wait $pid
  return $?
}

stop_between_checkpoints KILL "$work/killed"
rc=$?
[[ $rc -eq 137 ]] || fail "SIGKILL: exit status $rc, expected 137"
[[ -f $work/killed/particles_final.csv ]] && fail "the killed run finished anyway"
last=$(ls "$work/killed/checkpoints"/step_*.ckpt | sort | tail -n 1)
echo "killed run: restarting from $last"
"$granum" restart "$work/killed" -q || fail "restart after SIGKILL exited $?"
cmp "$work/ref/particles_final.csv" "$work/killed/particles_final.csv" || fail "final particles differ after SIGKILL + restart"
cmp "$work/ref/series.csv" "$work/killed/series.csv" || fail "series.csv differs after SIGKILL + restart"

stop_between_checkpoints TERM "$work/term"
rc=$?
[[ $rc -eq 4 ]] || fail "SIGTERM: exit status $rc, expected 4 (interrupted, checkpoint written)"
grep -q '"status": "interrupted"' "$work/term/run.json" || fail "run.json does not say interrupted"
"$granum" restart "$work/term" -q || fail "restart after SIGTERM exited $?"
cmp "$work/ref/particles_final.csv" "$work/term/particles_final.csv" || fail "final particles differ after SIGTERM + restart"
cmp "$work/ref/series.csv" "$work/term/series.csv" || fail "series.csv differs after SIGTERM + restart"
grep -q '"status": "completed"' "$work/term/run.json" || fail "run.json of the restarted run does not say completed"
echo "restart equivalence: ok"
