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
# expected delta_max [um], F_max [kN], t_c [us] (Chung & Ooi (2011), Granular Matter 13:643-656; examples/chung-ooi/README.md)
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
# the oedometer, Sample 1 with grains 100x softer and a 10x longer step (about 40 s instead of
# minutes): the fill and leveling, then the [oedometer] load programme (seat, load steps to
# 400 kPa, unload), every step settled, and its outputs
run oedometer-sample1 "$examples/oedometer/sample1.toml" --set material.sand.youngs_modulus=7.3e8 --set simulation.dt=1.5e-6
for f in oedometer.csv oedometer_steps.csv tracked.csv; do
  [[ -s $work/oedometer-sample1/$f ]] || { echo "FAIL oedometer-sample1: no $f"; status=1; }
done
/usr/bin/python3 - "$work/oedometer-sample1/run.json" << 'PY' || { echo "FAIL oedometer-sample1: run.json"; status=1; }
import json, sys
j = json.load(open(sys.argv[1]))
o = j["oedometer"]
prog = j["case"]["oedometer"]["programme"]
ok = (j["status"] == "completed" and o["target"]["reached"] and o["unsettled_steps"] == 0
      and len(o["steps"]) == len(prog) and all(s["settled"] for s in o["steps"]) and j["grains"]["removed"] > 0
      and o["c_c"] > 0 and o["c_s"] > 0)
print(f"  oedometer-sample1: e0 {o['e0']:.3f} (nominal H), {o['e0_occupied']:.3f} (occupied); 400 kPa at u = "
      f"{1e3 * o['target']['displacement']:.4f} mm; C_c {o['c_c']:.4f}, C_s {o['c_s']:.4f}; seating coordination "
      f"{o['seating']['coordination_start']:.3f} -> least {o['seating']['coordination_min']:.3f}; max I "
      f"{o['max_inertial_number']:.2g}")
sys.exit(0 if ok else 1)
PY
/usr/bin/python3 "$examples/../scripts/granum_plot.py" "$work/oedometer-sample1" > /dev/null || { echo "FAIL oedometer-sample1: plot"; status=1; }
for f in e_log_sigma eoed_vs_sigma k0_vs_sigma settlement_vs_time p_vs_u tracked_velocities; do
  [[ -s $work/oedometer-sample1/plots/$f.png ]] || { echo "FAIL oedometer-sample1: no plots/$f.png"; status=1; }
done
# the small bonded granule: built, bonded, pressed until it breaks (exit 0, the force dropped
# after its peak); bonds broke in tension and shear and the granule fell apart into fragments
run granule-small "$examples/granule/granule-small.toml"
/usr/bin/python3 - "$work/granule-small/run.json" << 'PY' || { echo "FAIL granule-small: run.json"; status=1; }
import json, sys
j = json.load(open(sys.argv[1]))
c = j["crush"]
f = c["fragments"]
print(f"  granule-small: F_B {c['f_b']:.3g} N at s_B {1e3 * c['s_b']:.4f} mm, {c['broken_tension']} + "
      f"{c['broken_shear']} of {c['bonds_start']} bonds broken, {f['count']} fragments, largest "
      f"{f['largest_fraction']:.3f}; max I {c['max_inertial_number']:.2g}, max imbalance {c['max_balance']:.2g}")
ok = (j["status"] == "completed" and c["broken"] and c["stopped_by"] == "drop" and c["broken_tension"] > 0
      and f["count"] >= 2 and f["largest_fraction"] < 1)
sys.exit(0 if ok else 1)
PY
exit $status
