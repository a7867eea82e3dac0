#!/usr/bin/env bash
# The [crush] lab test end to end through `granum run` (docs/crush.md):
#  - one elastic sphere between the plates: the Hertz fit returns E* = E / (1 - nu^2) within 2 %
#    (docs/crush.md), the plate work equals the stored plus kinetic energy within 2 %, no
#    breakage -> status incomplete, exit 5; the inertial number against its definition and the
#    warning above inertial_limit (none with a looser limit);
#  - a 3 x 3 x 3 block of spheres, both plates moving: the force follows the series-Hertz law of
#    its 9 columns within 2 % and the energy balance holds within 2 %; SIGKILL between two
#    checkpoints and `granum restart` give crush.csv and series.csv byte for byte;
#  - a pile settled on the bottom plate under gravity starts without error, results from s >= 0;
#  - a plate placed inside the granule: exit 2, naming the file, the key and the overlap.
# Usage: crush_test.sh GRANUM_BINARY CASES_DIR WORK_DIR
set -u
granum=$1
cases=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3

"$granum" run "$cases/crush_sphere.toml" --out "$work/sphere" -q > "$work/sphere.log" 2>&1
rc=$?
[[ $rc -eq 5 ]] || { cat "$work/sphere.log"; fail "sphere: exit status $rc, expected 5 (no breakage)"; }
grep -q "the granule did not break" "$work/sphere.log" || fail "sphere: no 'did not break' message"
$py - "$work/sphere" << 'PY' || fail "sphere: checks failed"
import csv, json, sys
d = sys.argv[1]
run = json.load(open(d + "/run.json"))
assert run["status"] == "incomplete", run["status"]
c = run["crush"]
e_star = 1e8 / (1 - 0.25 ** 2)  # E / (1 - nu^2), the plate rigid
h = c["hertz_fit"]
assert h["ok"] and abs(h["e_eff"] / e_star - 1) < 0.02, (h, e_star)
assert abs(h["log_log_slope"] - 1.5) < 0.1, h
assert c["broken"] is False and c["stopped_by"] == "max_displacement", c
assert abs(c["diameter"] - 2e-3) < 1e-12, c["diameter"]
rows = list(csv.DictReader(open(d + "/crush.csv")))
need = ["time [s]", "s [m]", "F_top [N]", "F_bottom [N]", "F [N]", "broken_tension [-]", "broken_shear [-]",
        "W_plates [J]", "E_contact [J]", "E_bond [J]", "E_kin [J]", "E_dissipated [J]", "inertial_number [-]",
        "balance [-]"]
assert list(rows[0].keys()) == need, list(rows[0].keys())
w_end = float(rows[-1]["W_plates [J]"])
assert w_end > 0
for r in rows:
    w = float(r["W_plates [J]"])
    if w > 0.01 * w_end:
        stored = float(r["E_contact [J]"]) + float(r["E_kin [J]"])
        assert abs(w - stored) < 0.02 * w, (r, w, stored)
# s = 0 is the geometric touch: the first row with a force has s >= 0 (within one step of travel)
first = next(r for r in rows if float(r["F [N]"]) > 0)
assert float(first["s [m]"]) > -1e-8, first
# the quasi-static check: I = (v / d) d_mean sqrt(rho / p), p = F / (pi d^2 / 4), on the rows it reads
import math
f_max = max(float(r["F [N]"]) for r in rows)
i_max = 0
for r in rows:
    f = float(r["F [N]"])
    if f >= 0.1 * f_max:
        i_ref = (0.01 / 2e-3) * 2e-3 * math.sqrt(2000 / (f / (math.pi * 2e-3 ** 2 / 4)))
        assert abs(float(r["inertial_number [-]"]) / i_ref - 1) < 1e-6, (r, i_ref)
        i_max = max(i_max, i_ref)
assert abs(c["max_inertial_number"] / i_max - 1) < 1e-6 and i_max > 1e-3, (c["max_inertial_number"], i_max)
assert c["quasi_static"] is False and c["rows_above_inertial_limit"] > 0, c
series = open(d + "/series.csv").readline()
assert "crush.F [N]" in series and "crush.W_plates [J]" in series, series
PY

grep -q "crush: inertial number up to .* > inertial_limit = 0.001" "$work/sphere.log" || fail "sphere: no inertial warning"
# the same with a looser limit: quasi-static, no warning
"$granum" run "$cases/crush_sphere.toml" --out "$work/sphere_qs" -q --set crush.inertial_limit=0.01 > "$work/sphere_qs.log" 2>&1
grep -q "inertial number up to" "$work/sphere_qs.log" && fail "sphere: inertial warning below the limit"
grep -q '"quasi_static": true' "$work/sphere_qs/run.json" || fail "sphere: not quasi-static with inertial_limit = 0.01"

"$granum" run "$cases/crush_packing.toml" --out "$work/block" -q > "$work/block.log" 2>&1
rc=$?
[[ $rc -eq 5 ]] || { cat "$work/block.log"; fail "block: exit status $rc, expected 5"; }
$py - "$work/block" << 'PY' || fail "block: checks failed"
import csv, json, math, sys
d = sys.argv[1]
c = json.load(open(d + "/run.json"))["crush"]
assert c["mode"] == "symmetric" and c["grains"] == 27, c
rows = list(csv.DictReader(open(d + "/crush.csv")))
e_star, r_grain = 1e8 / (1 - 0.25 ** 2), 5e-4
w_end = float(rows[-1]["W_plates [J]"])
n = 0
for r in rows:
    s, f, w = float(r["s [m]"]), float(r["F [N]"]), float(r["W_plates [J]"])
    if w > 0.01 * w_end:
        stored = float(r["E_contact [J]"]) + float(r["E_kin [J]"])
        assert abs(w - stored) < 0.02 * w, (r, w, stored)
    if s > 0.5e-4:  # the upper half of the curve: 9 columns of 4 Hertz contacts in series
        ref = 9 * (4 / 3) * e_star * math.sqrt(r_grain) * (s / 6) ** 1.5
        assert abs(f / ref - 1) < 0.02, (s, f, ref)
        # both plates carry the same force
        assert abs(float(r["F_top [N]"]) - float(r["F_bottom [N]"])) < 0.02 * f, r
        n += 1
assert n > 10, n
PY

# a pile settled on the bottom plate under gravity: no start error, the bottom plate not moved,
# the results from s >= 0 only
"$granum" run "$cases/crush_settled.toml" --out "$work/settled" -q > "$work/settled.log" 2>&1
rc=$?
[[ $rc -eq 0 || $rc -eq 5 ]] || { cat "$work/settled.log"; fail "settled: exit status $rc"; }
grep -q "crush_start" "$work/settled/events.csv" || fail "settled: no crush_start event"
grep -q "bottom plate 'bottom' moved" "$work/settled/events.csv" && fail "settled: the bottom plate was moved"
$py - "$work/settled" << 'PY' || fail "settled: checks failed"
import json, sys
c = json.load(open(sys.argv[1] + "/run.json"))["crush"]
assert c["started"] and c["grains"] == 40, c
assert c["s_b"] is None or c["s_b"] >= 0, c["s_b"]
assert c["s_at_f_max"] >= 0, c["s_at_f_max"]
PY

# SIGKILL between two checkpoints, then restart: the same files, byte for byte (a finer step makes
# the run long enough to be caught between checkpoints)
slow=(--set simulation.dt_rayleigh_fraction=0.02 --set output.checkpoint_steps=5000)
"$granum" run "$cases/crush_packing.toml" --out "$work/ref" -q "${slow[@]}" > /dev/null 2>&1
[[ $? -eq 5 ]] || fail "restart reference: exit status, expected 5"
"$granum" run "$cases/crush_packing.toml" --out "$work/killed" -q "${slow[@]}" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 3000); do
  compgen -G "$work/killed/checkpoints/step_*.ckpt" > /dev/null && break
  kill -0 $pid 2> /dev/null || break
  sleep 0.01
done
sleep 0.05
kill -0 $pid 2> /dev/null || fail "the run ended before it could be killed"
kill -KILL $pid
{ wait $pid; } 2> /dev/null
"$granum" restart "$work/killed" -q > /dev/null 2>&1
[[ $? -eq 5 ]] || fail "restart: exit status, expected 5"
cmp "$work/ref/crush.csv" "$work/killed/crush.csv" || fail "crush.csv differs after SIGKILL + restart"
cmp "$work/ref/series.csv" "$work/killed/series.csv" || fail "series.csv differs after SIGKILL + restart"

# a plate inside the granule: a clear error naming the file, the key and the overlap
out=$("$granum" run "$cases/crush_inside.toml" --out "$work/inside" -q 2>&1)
rc=$?
[[ $rc -eq 2 ]] || { echo "$out"; fail "plate inside: exit status $rc, expected 2"; }
[[ $out == *"crush_inside.toml:"*"[crush] top = 'top': the plate starts inside the granule"*"overlaps it by 4.9"* ]] ||
  { echo "$out"; fail "plate inside: message"; }
grep -q '"status": "input_error"' "$work/inside/run.json" || fail "plate inside: run.json status"
echo "crush: ok"
