#!/bin/bash
# The lab tests under mpirun (docs/parallel.md): the oedometer Sample 1
# (examples/oedometer/sample1.toml) and the small granule crushed to breakage
# (examples/granule/granule-small.toml) on 2, 3 and 4 ranks of one thread and on 2 ranks of 2
# threads write the serial run's bytes: particles_final.csv, series.csv, the lab test's files
# (oedometer.csv, oedometer_steps.csv, tracked.csv; crush.csv), the ParaView frames, and the lab
# test's summary in run.json. A run on 2 ranks restarted on 3 ranks from a checkpoint taken inside
# a lab test's stage (the oedometer's seat, the crushing test's compression) ends with the same
# files.
#   quick (test mpi_lab, label mpi, in make test): both cases shortened with --set, each through
#     every stage of its test: Sample 1 with a quarter of its sand in a shallow layer, poured until
#     the grains move at a few cm/s, seated and loaded to 12.5 and 25 kPa and unloaded to 12.5 kPa;
#     a granule of 500 primaries crushed to breakage;
#   full (test mpi_lab_full, label validate): both cases as shipped.
# Usage: mpi_lab_test.sh GRANUM MPIEXEC EXAMPLES quick|full
set -u
granum=$1
mpiexec=$2
examples=$3
mode=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export TMPDIR=$work/tmp
mkdir -p "$TMPDIR"
fail=0
say() { echo "mpi_lab ($mode): $*"; }
mpi() { "$mpiexec" --oversubscribe -x OMP_WAIT_POLICY=passive "$@"; }

# the lab test's objects of run.json, and its summary without the clock's checkpoint counts
lab_json() {
  /usr/bin/python3 - "$1" << 'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
s = dict(d.get("summary", {}))
for k in ("checkpoints", "last_checkpoint"):
    s.pop(k, None)
keep = {k: d[k] for k in ("status", "oedometer", "crush", "grains", "tracked") if k in d}
keep["summary"] = s
print(json.dumps(keep, sort_keys=True, indent=1))
EOF
}

same() {  # same REF DIR WHAT FILES...
  local ref=$1 dir=$2 what=$3 f
  shift 3
  for f in "$@"; do
    if [ ! -e "$ref/$f" ]; then
      say "FAIL $what: the serial run wrote no $f"
      fail=1
    elif ! cmp -s "$ref/$f" "$dir/$f"; then
      say "FAIL $what: $f differs from the serial run's: $(cmp "$ref/$f" "$dir/$f" 2>&1)"
      fail=1
    fi
  done
  if [ "${frames:-yes}" = yes ] && ! diff -rq "$ref/vtk" "$dir/vtk" > /dev/null; then
    say "FAIL $what: ParaView frames differ: $(diff -rq "$ref/vtk" "$dir/vtk" | head -3)"
    fail=1
  fi
  if [ "$(lab_json "$ref/run.json")" != "$(lab_json "$dir/run.json")" ]; then
    say "FAIL $what: the lab test's summary in run.json differs: $(diff <(lab_json "$ref/run.json") <(lab_json "$dir/run.json") | head -6)"
    fail=1
  fi
}

# CASE NAME "SETS" STEP FILES...: the serial run, then 2, 3, 4 ranks and 2 ranks x 2 threads, then a
# run on 2 ranks restarted on 3 from its checkpoint at STEP
check_case() {
  local case_file=$1 name=$2 sets=$3 step=$4 n
  shift 4
  local t0=$SECONDS
  # shellcheck disable=SC2086  # the --set words
  OMP_NUM_THREADS=1 "$granum" run "$case_file" $sets --out "$work/$name" -q 2> "$work/$name.err"
  local rc=$?
  if [ $rc -ne 0 ] && [ $rc -ne 5 ]; then  # 5: ran to its end with a target missed (docs/cli.md)
    say "FAIL the serial $name run: exit $rc: $(tail -3 "$work/$name.err")"
    fail=1
    return
  fi
  say "$name: serial run in $((SECONDS - t0)) s"
  for n in 2 3 4 2x2; do
    local np=${n%x*} threads=1
    [ "$n" = 2x2 ] && threads=2
    t0=$SECONDS
    # shellcheck disable=SC2086
    mpi -np "$np" -x OMP_NUM_THREADS=$threads "$granum" run "$case_file" $sets --out "$work/$name-$n" -q \
      2> "$work/$name-$n.err"
    local got=$?
    if [ $got -ne $rc ]; then
      say "FAIL $name on $n ranks: exit $got, the serial run's $rc: $(tail -5 "$work/$name-$n.err")"
      fail=1
      continue
    fi
    same "$work/$name" "$work/$name-$n" "$name on $n ranks" "$@"
    grep -q "\"ranks\": $np" "$work/$name-$n/run.json" || { say "FAIL $name on $n ranks: run.json does not record $np ranks"; fail=1; }
    say "$name: $n ranks in $((SECONDS - t0)) s"
  done
  local ckpt
  ckpt=$(printf "%s/%s-ck/checkpoints/step_%012d.ckpt" "$work" "$name" "$step")
  # shellcheck disable=SC2086
  mpi -np 2 -x OMP_NUM_THREADS=1 "$granum" run "$case_file" $sets --set output.checkpoint_steps="$step" \
    --set output.checkpoint_keep=1000 --out "$work/$name-ck" -q 2> "$work/$name-ck.err"
  if [ ! -e "$ckpt" ]; then
    say "FAIL $name on 2 ranks wrote no checkpoint at step $step: $(tail -3 "$work/$name-ck.err")"
    fail=1
    return
  fi
  mpi -np 3 -x OMP_NUM_THREADS=1 "$granum" restart "$ckpt" --out "$work/$name-re" -q 2> "$work/$name-re.err"
  local got=$?
  if [ $got -ne $rc ]; then
    say "FAIL $name restarted on 3 ranks: exit $got, the serial run's $rc: $(tail -5 "$work/$name-re.err")"
    fail=1
    return
  fi
  # (its frames start anew in the new folder: not compared)
  frames=no same "$work/$name" "$work/$name-re" "$name on 2 ranks restarted on 3 from step $step" "$@"
}

oedo=$examples/oedometer/sample1.toml
granule=$examples/granule/granule-small.toml
# the granule file goes to the work folder, not next to the example
gsave="--set particles[1].granule.save=$work/granule.csv"
if [ "$mode" = quick ]; then
  oedo_sets="--set particles[1].volume=0.05e-6 --set particles[1].random.cylinder.z_max=0.003 --set oedometer.height=0.0012
    --set oedometer.load_steps=[12.5e3,25e3] --set oedometer.target_pressure=25e3 --set oedometer.unload_steps=[12.5e3]
    --set stage[1].min_time=0.005 --set stage[1].kinetic_energy_per_grain_below=2e-10
    --set stage[2].kinetic_energy_per_grain_below=2e-10 --set oedometer.max_speed=0.01"
  granule_sets="$gsave --set particles[1].granule.primaries=500 --set particles[1].granule.porosity=0.45"
  oedo_step=200000     # inside the seat (steps 191,400 to 230,450)
  granule_step=20000   # inside the compression
else
  oedo_sets=""
  granule_sets="$gsave"
  oedo_step=1000000    # inside the seat (steps 650,000 to 1,595,100)
  granule_step=30000   # inside the compression (from step 2,612)
fi
check_case "$oedo" sample1 "$oedo_sets" "$oedo_step" particles_final.csv series.csv oedometer.csv oedometer_steps.csv tracked.csv
check_case "$granule" granule "$granule_sets" "$granule_step" particles_final.csv series.csv crush.csv
# the cases must still reach what they test
grep -q "target_pressure" "$work/sample1/events.csv" || { say "FAIL Sample 1 never reached its target pressure"; fail=1; }
grep -q "crush_stop.*below the peak" "$work/granule/events.csv" ||
  { say "FAIL the granule did not break (no force drop below its peak)"; fail=1; }
leftover=$(find "$TMPDIR" -maxdepth 1 -name 'granum-rank*' | wc -l)
[ "$leftover" -eq 0 ] || { say "FAIL the ranks' scratch folders were left behind"; fail=1; }
[ $fail -eq 0 ] && say "all passed: Sample 1 and the granule to breakage on 2, 3, 4 ranks and 2 x 2 threads"
exit $fail
