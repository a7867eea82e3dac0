#!/usr/bin/env bash
# Recovery on a bonded granule (docs/calibration.md; label validate, about 4 min on 2 cores):
# a 300-primary granule (tests/calibrate/cases/granule/) built and saved once by the
# calibration's `prepare` case, crushed at hidden bonds.normal_stiffness = 2.5e13 Pa/m and
# bonds.tensile_strength = 1e8 Pa, 1 % seeded noise on F: the calibration (curve over
# s in [0, 0.06 mm] and the initial slope) recovers the stiffness within 5 % and the strength
# within 10 % (found: -1.9 % and -4.1 %), both identifiable.
# Usage: calibrate_granule_test.sh GRANUM CASES_DIR WORK_DIR
set -u
granum=$1 cases=$2 work=$3
py=/usr/bin/python3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"
mkdir -p "$work"
cp "$cases"/granule/*.toml "$work/"
cd "$work" || exit 1
"$granum" run build.toml --out build -q > build.log 2>&1 || { cat build.log; fail "build"; }
"$granum" run crush.toml --out hidden -q --threads 1 --set bonds.normal_stiffness=2.5e13 \
  --set bonds.tensile_strength=1e8 > hidden.log 2>&1 || { cat hidden.log; fail "hidden run"; }
$py - << 'PY' || fail "target"
import csv, random
random.seed(11)
with open("target.csv", "w") as f:
    f.write("s [m],F [N]\n")
    for r in csv.DictReader(open("hidden/crush.csv")):
        s = float(r["s [m]"])
        if s >= 0:
            f.write(f"{s:.10g},{float(r['F [N]']) * (1 + random.gauss(0, 0.01)):.10g}\n")
PY
rm granule-300.csv  # the calibration's prepare run makes it again
"$granum" calibrate granule.calibration.toml --out cal --workers 2 -q > cal.log 2>&1 || { tail -20 cal.log; fail "calibrate"; }
[[ -f granule-300.csv ]] && grep -q '"status": "completed"' cal/prepare/run.json || fail "no prepare run"
$py - << 'PY' || fail "recovery checks"
import json
c = json.load(open("cal/calibration.json"))
assert c["status"] == "completed", c["status"]
p = c["best"]["parameters"]
kn, st = p["bonds.normal_stiffness"], p["bonds.tensile_strength"]
assert abs(kn / 2.5e13 - 1) < 0.05, kn
assert abs(st / 1e8 - 1) < 0.10, st
assert c["sensitivity"]["not_identifiable"] == [], c["sensitivity"]
print(f"recovered normal_stiffness {kn:.4g} Pa/m (hidden 2.5e13), tensile_strength {st:.4g} Pa (hidden 1e8), "
      f"{c['evaluations']['total']} evaluations, {c['evaluations']['wall_seconds']:.0f} s")
PY
echo PASS
