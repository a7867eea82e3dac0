#!/usr/bin/env bash
# `granum calibrate` end to end on the Hertz sphere (docs/calibration.md):
#  recovery: three synthetic repeats at E = 2.2e8, 2.3e8, 2.4e8 Pa (+0.3 % seeded noise);
#    the best E within 1 % of 2.3e8 Pa (the repeats' mean; F is linear in E), the uncertainty (the
#    E range of the evaluations inside the band) within [2.15e8, 2.45e8] and holding the best, the
#    peak force within 1 % of the mean repeat's, friction not identifiable, E identifiable;
#  resume: SIGKILL after 10 evaluations, --resume: the journal (sorted by index), evaluations.csv
#    and calibration.json equal a straight run's but for wall times; the same after SIGINT (exit 4);
#    without --resume, or with changed inputs: refused;
#  failed: a max_overlap that blows some runs up (exit 3): recorded as failed, the calibration
#    finishes; a timeout for every run: exit 5; the wall-time budget stops it; an unknown parameter key, a case that does not
#    check: exit 2 naming the calibration file's line.
# Usage: calibrate_test.sh GRANUM CASES_DIR WORK_DIR MODE (recovery | resume | failed)
set -u
granum=$1 cases=$2 work=$3 mode=$4
py=/usr/bin/python3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"
mkdir -p "$work"
cp "$cases/hertz_sphere.toml" "$cases/hertz_recovery.toml" "$work/"
cd "$work" || exit 1

# the synthetic target: three runs with known E, multiplicative noise from a fixed seed
k=0
for e in 2.2e8 2.3e8 2.4e8; do
  k=$((k + 1))
  "$granum" run hertz_sphere.toml --out "target_run_$k" -q --threads 1 --set material.grain.youngs_modulus=$e > /dev/null 2>&1
  [[ $? -eq 5 ]] || fail "target run $k"
  $py - "target_run_$k/crush.csv" "target_$k.csv" $k << 'PY' || fail "target $k"
import csv, random, sys
random.seed(int(sys.argv[3]))
with open(sys.argv[2], "w") as f:
    f.write("# synthetic measurement: granum run hertz_sphere.toml, 0.3 % noise\ns [m],F [N]\n")
    for r in csv.DictReader(open(sys.argv[1])):
        s = float(r["s [m]"])
        if s >= 0:
            f.write(f"{s:.10g},{float(r['F [N]']) * (1 + random.gauss(0, 0.003)):.10g}\n")
PY
done

strip() {  # the files without their wall times, the journal sorted by index
  $py - "$1" << 'PY'
import json, re, sys
d = sys.argv[1]
j = open(d + "/journal.txt").read().splitlines()
print(j[0])
for line in sorted(j[1:]):
    print(re.sub(r" wall=\S+", "", line))
for line in open(d + "/evaluations.csv"):
    print(",".join(c for k, c in enumerate(line.rstrip("\n").split(",")) if k != len(line.split(",")) - 2))
c = json.load(open(d + "/calibration.json"))
for k in ("wall_seconds", "run", "from_journal"):
    c["evaluations"].pop(k)
print(json.dumps(c, sort_keys=True))
PY
}

case $mode in
recovery)
  "$granum" calibrate hertz_recovery.toml --out rec --workers 2 > rec.log 2>&1 || { tail -20 rec.log; fail "calibrate exited $?"; }
  $py - rec << 'PY' || fail "recovery checks"
import csv, json, os, sys
d = sys.argv[1]
c = json.load(open(d + "/calibration.json"))
assert c["status"] == "completed", c["status"]
b = c["best"]
e = b["parameters"]["material.grain.youngs_modulus"]
assert abs(e / 2.3e8 - 1) < 0.01, e
u = {p["key"]: p for p in c["uncertainty"]["parameters"]}
assert c["uncertainty"]["criterion"].startswith("the simulated curve within"), c["uncertainty"]
ue = u["material.grain.youngs_modulus"]
assert ue["identifiable"] and 2.15e8 <= ue["lo"] <= e <= ue["hi"] <= 2.45e8, ue
assert ue["hi"] - ue["lo"] > 0.01 * e, ue  # a band of +-4 % gives a range, not a point
assert u["material.grain.friction"]["identifiable"] is False
assert c["sensitivity"]["not_identifiable"] == ["material.grain.friction"], c["sensitivity"]
f = {x["name"]: x for x in b["features"]}
assert abs(f["peak force"]["relative_error"]) < 0.01, f
assert abs(f["E_eff of the Hertz fit"]["relative_error"]) < 0.01, f
rows = list(csv.DictReader(open(d + "/evaluations.csv")))
assert len(rows) == c["evaluations"]["total"] and all(r["status"] == "ok" for r in rows)
for p in ("curve", "convergence", "sensitivity"):
    assert os.path.getsize(f"{d}/plots/{p}.png") > 10000, p
print(f"recovered E = {e:.5g} Pa (hidden 2.3e8), band range [{ue['lo']:.4g}, {ue['hi']:.4g}], "
      f"{c['evaluations']['total']} evaluations")
PY
  ;;
resume)
  "$granum" calibrate hertz_recovery.toml --out straight --workers 2 -q > straight.log 2>&1 || fail "straight run"
  "$granum" calibrate hertz_recovery.toml --out killed --workers 2 -q > killed.log 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do
    n=$(($(wc -l < killed/journal.txt 2> /dev/null || echo 1) - 1))
    ((n >= 10)) && break
    sleep 0.05
  done
  kill -9 $pid
  wait $pid 2> /dev/null
  n=$(($(wc -l < killed/journal.txt) - 1))
  ((n >= 10 && n < 30)) || fail "killed after $n evaluations, expected 10 to 29"
  "$granum" calibrate hertz_recovery.toml --out killed -q > again.log 2>&1
  [[ $? -eq 2 ]] && grep -q "continue it with --resume" again.log || fail "a second start without --resume not refused"
  "$granum" calibrate hertz_recovery.toml --out killed --workers 2 --resume > resumed.log 2>&1 || { cat resumed.log; fail "resume"; }
  grep -q "from the journal" resumed.log || fail "no replay"
  r=$(grep -o "[0-9]* from the journal)" resumed.log | tail -1 | cut -d' ' -f1)
  ((r >= n)) || fail "resume took $r evaluations from the journal, $n were in it"
  strip straight > a.txt
  strip killed > b.txt
  diff a.txt b.txt > d.txt || { head -20 d.txt; fail "resumed calibration differs from the straight one"; }
  # Ctrl-C (SIGINT): running evaluations killed, the report written, exit 4; --resume finishes it
  "$granum" calibrate hertz_recovery.toml --out int --workers 2 -q > int.log 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do
    (($(wc -l < int/journal.txt 2> /dev/null || echo 1) > 4)) && break
    sleep 0.05
  done
  kill -INT $pid
  wait $pid
  rc=$?
  [[ $rc -eq 4 ]] && grep -q "continue with: granum calibrate hertz_recovery.toml --out int --resume" int.log ||
    { cat int.log; fail "SIGINT: exit $rc, expected 4"; }
  grep -q '"status": "interrupted"' int/calibration.json || fail "SIGINT: calibration.json not interrupted"
  "$granum" calibrate hertz_recovery.toml --out int --workers 2 --resume -q > int2.log 2>&1 || fail "resume after SIGINT"
  strip int > c.txt
  diff a.txt c.txt > d2.txt || { head -20 d2.txt; fail "resumed after SIGINT differs from the straight run"; }
  # another input: refused
  sed -i 's/global_points = 8/global_points = 9/' hertz_recovery.toml
  "$granum" calibrate hertz_recovery.toml --out killed --resume > other.log 2>&1
  [[ $? -eq 2 ]] && grep -q "written for other inputs" other.log || { cat other.log; fail "changed inputs not refused"; }
  echo "killed after $n evaluations; resumed with $r from the journal; identical to the straight run"
  ;;
failed)
  # max_overlap below the sphere's 0.05 R overlap at the end of the stroke: a blow-up (exit 3)
  cat > blow.toml << 'TOML'
case = "hertz_sphere.toml"
accept_exit = [5]
[simulated]
file = "crush.csv"
x = "s [m]"
y = "F [N]"
[measured]
files = ["target_2.csv"]
[[parameter]]
key = "simulation.max_overlap"
min = 0.005
max = 0.2
[optimiser]
global_points = 6
local = "none"
TOML
  "$granum" calibrate blow.toml --out blow -q > blow.log 2>&1 || { cat blow.log; fail "blow: exit $?"; }
  $py - blow << 'PY' || fail "blow-up checks"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/evaluations.csv")))
bad = [r for r in rows if r["status"] == "failed"]
ok = [r for r in rows if r["status"] == "ok"]
assert bad and ok, [(r["simulation.max_overlap [-]"], r["status"]) for r in rows]
for r in bad:
    assert r["exit [-]"] == "3" and "blow-up" in r["failure"] and float(r["objective [-]"]) == 1000, r
    assert float(r["simulation.max_overlap [-]"]) < 0.05, r
for r in ok:
    assert float(r["simulation.max_overlap [-]"]) > 0.05, r
print(f"{len(bad)} blown-up evaluations recorded as failed, {len(ok)} ok")
PY
  sed 's/^accept_exit = \[5\]/accept_exit = [5]\ntimeout = 0.001/' blow.toml > timeout.toml
  "$granum" calibrate timeout.toml --out timeout -q > timeout.log 2>&1
  rc=$?
  [[ $rc -eq 5 ]] || { cat timeout.log; fail "all timed out: exit $rc, expected 5"; }
  grep -q "^0,global,timeout,124," timeout/evaluations.csv || fail "no timeout row"
  # the wall-time budget: no evaluation starts after it; the report says so
  sed 's/^local = "none"/local = "none"\nmax_wall_time = 0.3/; s/global_points = 6/global_points = 40/' blow.toml > budget.toml
  "$granum" calibrate budget.toml --out budget -q > budget.log 2>&1 || { cat budget.log; fail "budget: exit $?"; }
  grep -q '"status": "wall_time_budget"' budget/calibration.json || fail "budget: status"
  nb=$(($(wc -l < budget/evaluations.csv) - 1))
  ((nb >= 1 && nb < 40)) || fail "budget: $nb evaluations, expected fewer than 40"
  sed 's/simulation.max_overlap/material.grain.youngs_modulusx/' blow.toml > unknown.toml
  "$granum" calibrate unknown.toml --out unknown -q > unknown.log 2>&1
  rc=$?
  [[ $rc -eq 2 ]] && grep -q "unknown.toml:9:1: parameter\[1\].key = \"material.grain.youngs_modulusx\": not a key the case" unknown.log ||
    { cat unknown.log; fail "unknown key: exit $rc"; }
  # the sphere half inside the bottom plate: parses, but `granum check` refuses it
  sed 's/^case = .*/case = "inside.toml"/' blow.toml > inside.toml.cal
  sed 's/origin = \[0, 0, 0.0012\]/origin = [0, 0, 0.0005]/' hertz_sphere.toml > inside.toml
  grep -q "0.0005" inside.toml || fail "inside.toml not made"
  "$granum" calibrate inside.toml.cal --out inside -q > inside.log 2>&1
  rc=$?
  [[ $rc -eq 2 ]] && grep -q "inside.toml.cal:1:8: case = \"inside.toml\": the case does not check" inside.log || { cat inside.log; fail "case that does not check: exit $rc"; }
  echo "blow-ups, timeouts, unknown keys and a case that does not check handled"
  ;;
*) fail "unknown mode $mode" ;;
esac
echo PASS
