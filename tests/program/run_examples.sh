#!/usr/bin/env bash
# Smoke test of the examples: each case runs to completion (exit 0) and writes series.csv,
# run.json and ParaView .pvd files; the Chung & Ooi impacts land within 1 % of Hertz theory.
# Usage: run_examples.sh GRANUM_BINARY EXAMPLES_DIR WORK_DIR
set -u
granum=$1
examples=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
status=0
run() {  # name case [--set ...]
  local name=$1 case_file=$2
  shift 2
  local t0=$SECONDS
  if ! "$granum" run "$case_file" --out "$work/$name" -q "$@"; then echo "FAIL $name: exit status $?"; status=1; return; fi
  for f in series.csv run.json events.csv vtk/particles.pvd; do
    [[ -s $work/$name/$f ]] || { echo "FAIL $name: no $f"; status=1; }
  done
  echo "$name: ok ($((SECONDS - t0)) s)"
}
for c in glass-glass limestone-limestone al-plane mg-plane; do
  run "chung-ooi-$c" "$examples/chung-ooi/$c.toml"
done
# expected delta_max [um], F_max [kN], t_c [us] (physics.md 4)
check() {
  local name=$1 d=$2 f=$3 t=$4
  local line
  line=$(/usr/bin/python3 "$examples/chung-ooi/evaluate.py" "$work/chung-ooi-$name") || { echo "FAIL $name: evaluate.py"; status=1; return; }
  echo "  $name: $line"
  /usr/bin/python3 - "$line" "$d" "$f" "$t" << 'PY' || { echo "FAIL $name: more than 1 % from Hertz theory"; status=1; }
import re, sys
got = [float(x) for x in re.findall(r"= ([0-9.]+)", sys.argv[1])[:3]]
want = [float(x) for x in sys.argv[2:5]]
sys.exit(0 if all(abs(g - w) <= 0.01 * w for g, w in zip(got, want)) else 1)
PY
}
check glass-glass 274.1 10.70 40.34
check limestone-limestone 368.3 7.11 54.20
check al-plane 49.72 11.37 731.7
check mg-plane 52.12 7.23 767.1
run pour-box "$examples/pour-box/pour-box.toml"
exit $status
