#!/usr/bin/env bash
# The [oedometer] load programme through the CLI (docs/oedometer.md):
#  - the stages it generates (seat, doubling load steps, unload, reload) and that --set
#    oedometer.target_pressure changes the test itself;
#  - every step settled: p_top within pressure_tolerance of its target, and the plate's strain rate
#    over the last settle_window below settlement_rate, both read back from series.csv;
#  - the seat's coordination fall that run.json reports (its least settle_window mean against the
#    value at the seat's start) is the one series.csv shows, within 1 % (the two sample at
#    different steps). It is not asserted to stay within 10 %: the loose sample compacts under the
#    plate by collapses, and how deep the worst one goes depends on the packing: 6.6 % with this
#    case's seed, 12-45 % with seeds 1-4 and 6, and 3-28 % at a quarter of the seat's speed
#    (docs/oedometer.md, "What disturbs a sample during the seat");
#  - a sample that is still settling when the plate is seated gets a warning;
#  - e0 and u at the target from the seated plate gap (series.csv), against run.json;
#  - no pressure drop flagged in an unloading stage;
#  - a test that misses its target exits 5 with status "incomplete";
#  - seat_speed_factor scales the seat's speed limit;
#  - seat_ramp_time loads the seat gradually: p_top never above the ramp's line, the seat no shorter.
# Usage: oedometer_programme_test.sh GRANUM CASE WORK
set -u
granum=$1 case=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
status=0
"$granum" run "$case" --out "$work/run" --quiet > "$work/run.out" 2>&1
rc=$?
[[ $rc == 0 ]] || { echo "FAIL: run exited $rc"; cat "$work/run.out"; exit 1; }
grep -q "C_c = " "$work/run.out" || { echo "FAIL: granum run printed no summary"; cat "$work/run.out"; status=1; }
/usr/bin/python3 - "$work/run" << 'PY' || status=1
import csv, json, math, sys
d = sys.argv[1]
j = json.load(open(f"{d}/run.json"))
o, cfg = j["oedometer"], j["case"]["oedometer"]
fail = []
want = ["fill", "level", "settle", "seat", "load_2.5kPa", "load_5kPa", "load_10kPa", "load_20kPa", "unload_10kPa",
        "unload_5kPa", "reload_10kPa", "reload_20kPa"]
stages = {s["name"]: s for s in j["summary"]["stages"]}
if [s["name"] for s in j["summary"]["stages"]] != want:
    fail.append(f"stages {[s['name'] for s in j['summary']['stages']]}, expected {want}")
rows = list(csv.reader(open(f"{d}/series.csv")))
h = {k.split(" [")[0]: i for i, k in enumerate(rows[0])}
ser = [[float(x) if x not in ("nan", "") else math.nan for x in r] for r in rows[1:]]
col = lambda k: [r[h[k]] for r in ser]
t, z, ztop, zbot = col("time"), col("coordination"), col("wall.top.z"), col("wall.bottom.z")
ptop = col("oedo.p_top")
def at(time):  # the series row at a stage end
    k = min(range(len(t)), key=lambda i: abs(t[i] - time))
    return k
R, tol, rate, win = cfg["radius"], cfg["pressure_tolerance"], cfg["settlement_rate"], cfg["settle_window"]
A = math.pi * R * R
seat = stages["seat"]
k0, k1 = at(seat["t_start"]), at(seat["t_end"])
# the coordination's least mean over consecutive settle_window blocks from the seat's start (a
# slip's pulse opens ~10 nm contacts for a fraction of a block; docs/oedometer.md)
blocks, b0 = [], k0
for k in range(k0, k1 + 1):
    if t[k] - t[b0] >= win - 1e-12:
        blocks.append(sum(z[b0:k]) / (k - b0))
        b0 = k
zmin = min(blocks) if blocks else z[k0]
drop = 1 - zmin / z[k0]
if not (0 <= o["seating"]["coordination_drop"] < 1 and abs(o["seating"]["coordination_drop"] - drop) <= 0.01):
    fail.append(f"run.json seating {o['seating']} against a fall of {drop:.4f} in series.csv")
h_seated = ztop[k1] - zbot[k1]
e0 = (A * h_seated - o["grain_volume"]) / o["grain_volume"]
if abs(e0 - o["e0"]) > 1e-9 * e0:
    fail.append(f"e0 {o['e0']} against {e0} from the seated plate gap")
for p in cfg["programme"]:
    s = stages[p["stage"]]
    if s["end_reason"] != "condition":
        fail.append(f"{p['stage']} ended by {s['end_reason']}")
    k = at(s["t_end"])
    if abs(ptop[k] - p["pressure"]) > tol * p["pressure"]:
        fail.append(f"{p['stage']}: p_top {ptop[k]:.6g} at its end, target {p['pressure']:.6g}")
    ka = at(s["t_end"] - win)
    r = abs(ztop[k] - ztop[ka]) / (h_seated * (t[k] - t[ka]))
    if r > 1.2 * rate:  # series.csv samples every 100 steps, the criterion every check_every: 20 % slack
        fail.append(f"{p['stage']}: strain rate {r:.3g} 1/s over the last window, limit {rate}")
tgt = stages["load_20kPa"]
u = ztop[k1] - ztop[at(tgt["t_end"])]
if not o["target"]["reached"] or abs(u - o["target"]["displacement"]) > 1e-12:
    fail.append(f"u at the target {o['target']} against {u} from the plate")
for s in o["pressure_drops"]:
    if s["stage"].startswith("unload"):
        fail.append(f"pressure drop flagged in an unloading stage: {s}")
if not (o["c_c"] > 0 and o["c_s"] > 0 and o["c_s"] < o["c_c"] * 5 and o["e_ur"] > 0):
    fail.append(f"C_c {o['c_c']}, C_s {o['c_s']}, E_ur {o['e_ur']}")
steps = list(csv.DictReader(open(f"{d}/oedometer_steps.csv")))
if len(steps) != len(cfg["programme"]):
    fail.append(f"oedometer_steps.csv has {len(steps)} rows for {len(cfg['programme'])} steps")
for f in fail:
    print("FAIL", f)
print(f"  programme: e0 {o['e0']:.4f}, 20 kPa at u = {1e3 * u:.4f} mm, C_c {o['c_c']:.4f}, C_s {o['c_s']:.4f}, "
      f"seating coordination {z[k0]:.3f} -> least {zmin:.3f} ({100 * drop:.1f} % lower)")
sys.exit(1 if fail else 0)
PY
# continue the finished run with a raised target: it goes on from the new load step, then unloads
# and reloads again; its timings and earlier stages are kept
wall1=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['timings']['wall_seconds'])" "$work/run/run.json")
"$granum" restart "$work/run" --quiet --set oedometer.target_pressure=40e3 > "$work/cont.out" 2>&1
rc=$?
[[ $rc == 0 ]] || { echo "FAIL: restart --set target_pressure exited $rc"; cat "$work/cont.out"; status=1; }
/usr/bin/python3 - "$work/run/run.json" "$wall1" << 'PY' || status=1
import json, sys
j = json.load(open(sys.argv[1]))
o, names = j["oedometer"], [s["name"] for s in j["summary"]["stages"]]
fail = []
if j["status"] != "completed" or not o["target"]["reached"] or abs(o["target"]["p_top"] - 40e3) > 0.02 * 40e3:
    fail.append(f"continued run: status {j['status']}, target {o['target']}")
if names[:12] != ["fill", "level", "settle", "seat", "load_2.5kPa", "load_5kPa", "load_10kPa", "load_20kPa",
                  "unload_10kPa", "unload_5kPa", "reload_10kPa", "reload_20kPa"] or names[12:] != [
        "load_40kPa", "unload_10kPa", "unload_5kPa", "reload_10kPa", "reload_40kPa"]:
    fail.append(f"continued run's stages {names}")
if j["timings"]["segments"] != 2 or j["timings"]["wall_seconds"] < float(sys.argv[2]):
    fail.append(f"timings {j['timings']} lost the first segment's {sys.argv[2]} s")
for f in fail:
    print("FAIL", f)
sys.exit(1 if fail else 0)
PY
"$granum" restart "$work/run" --quiet --set oedometer.target_pressure=40e3 > "$work/cont2.out" 2>&1
rc=$?
[[ $rc == 2 ]] || { echo "FAIL: a --set that changes no stage of a finished run exited $rc, expected 2"; status=1; }
# the target is the test: --set raises it and the programme gains the load step
"$granum" check "$case" --set oedometer.target_pressure=40e3 > "$work/check40.out" 2>&1 || { echo "FAIL: check 40 kPa"; status=1; }
grep -q "load_40kPa \[load\]" "$work/check40.out" || { echo "FAIL: target_pressure=40e3 did not add load_40kPa"; cat "$work/check40.out"; status=1; }
# a step that cannot settle in time: the run goes on but ends incomplete, exit 5; its fill ends
# while the grains still move (1e-10 J per grain, ~1 cm/s), which the seat warns about
"$granum" run "$case" --out "$work/missed" --quiet --set oedometer.max_step_time=3e-3 \
  --set stage.fill.kinetic_energy_per_grain_below=1e-10 --set stage.settle.kinetic_energy_per_grain_below=1e-10 \
  --set stage.settle.min_time=5e-3 > "$work/missed.out" 2>&1
rc=$?
[[ $rc == 5 ]] || { echo "FAIL: a missed target exited $rc, expected 5"; cat "$work/missed.out"; status=1; }
grep -q "not at rest when the plate is seated" "$work/missed.out" || { echo "FAIL: no warning for a settling sample"; cat "$work/missed.out"; status=1; }
grep -q "not at rest" "$work/run.out" && { echo "FAIL: the at-rest sample was warned about"; status=1; }
grep -q '"status": "incomplete"' "$work/missed/run.json" || { echo "FAIL: run.json status is not incomplete"; status=1; }
# seat_speed_factor = 0.5 halves the seat's speed limit: the plate's top speed in the seat (reached
# while it approaches the sample) is half that of the first run, which began the seat from the
# same state (max_step_time raised: the slower seat takes longer)
"$granum" run "$case" --out "$work/half" --quiet --set oedometer.seat_speed_factor=0.5 --set oedometer.max_step_time=1.2 \
  > "$work/half.out" 2>&1
rc=$?
[[ $rc == 0 ]] || { echo "FAIL: seat_speed_factor=0.5 run exited $rc"; cat "$work/half.out"; status=1; }
/usr/bin/python3 - "$work/run" "$work/half" << 'PY' || status=1
import csv, json, sys
def seat_top_speed(d):
    j = json.load(open(f"{d}/run.json"))
    s = next(s for s in j["summary"]["stages"] if s["name"] == "seat")
    rows = list(csv.reader(open(f"{d}/series.csv")))
    h = {k.split(" [")[0]: i for i, k in enumerate(rows[0])}
    tz = [(float(r[h["time"]]), float(r[h["wall.top.z"]])) for r in rows[1:]]
    tz = [p for p in tz if s["t_start"] <= p[0] <= s["t_end"]]
    return max(abs(b[1] - a[1]) / (b[0] - a[0]) for a, b in zip(tz, tz[1:]) if b[0] > a[0])
v1, v2 = seat_top_speed(sys.argv[1]), seat_top_speed(sys.argv[2])
print(f"  seat top speed {v1:.4g} m/s, with seat_speed_factor 0.5: {v2:.4g} m/s")
if abs(v2 / v1 - 0.5) > 1e-3:
    print(f"FAIL seat_speed_factor 0.5: top speed {v2} against {v1} at factor 1 (ratio {v2 / v1})")
    sys.exit(1)
PY
# seat_ramp_time = 0.3 s: the servo's target grows linearly from the plate's load at the seat's
# start (0: it is above the sample) to seating_pressure, so p_top stays on or below that line at
# every series row (the servo does not overshoot: alpha < 1), and the seat, judged against the full
# seating pressure, cannot end before the line is within pressure_tolerance of it
"$granum" run "$case" --out "$work/ramp" --quiet --set oedometer.seat_ramp_time=0.3 > "$work/ramp.out" 2>&1
rc=$?
[[ $rc == 0 ]] || { echo "FAIL: seat_ramp_time=0.3 run exited $rc"; cat "$work/ramp.out"; status=1; }
/usr/bin/python3 - "$work/ramp" << 'PY' || status=1
import csv, json, sys
d = sys.argv[1]
j = json.load(open(f"{d}/run.json"))
cfg = j["case"]["oedometer"]
ps, ramp, tol = cfg["seating_pressure"], cfg["seat_ramp_time"], cfg["pressure_tolerance"]
s = next(s for s in j["summary"]["stages"] if s["name"] == "seat")
rows = list(csv.reader(open(f"{d}/series.csv")))
h = {k.split(" [")[0]: i for i, k in enumerate(rows[0])}
seat = [(float(r[h["time"]]) - s["t_start"], float(r[h["oedo.p_top"]])) for r in rows[1:]
        if s["t_start"] <= float(r[h["time"]]) <= s["t_end"]]
excess = max(p - ps * min(1.0, t / ramp) for t, p in seat)
length = s["t_end"] - s["t_start"]
print(f"  seat_ramp_time {ramp} s: seat {length:.4g} s, p_top at most {excess:.3g} Pa above the ramp")
if excess > tol * ps:
    print(f"FAIL seat_ramp_time: p_top {excess} Pa above the ramp line (tolerance {tol * ps} Pa)")
    sys.exit(1)
if length < ramp * (1 - tol):
    print(f"FAIL seat_ramp_time: the seat ended after {length} s, before the ramp reached seating_pressure")
    sys.exit(1)
PY
# a ramp the seat cannot outlast: check refuses it, naming the key (as run does)
out=$("$granum" check "$case" --set oedometer.seat_ramp_time=0.6 2>&1)
rc=$?
[[ $rc == 2 && $out == *"seat_ramp_time"*"could never settle"* ]] || { echo "FAIL: a ramp past max_step_time: exit $rc: $out"; status=1; }
exit $status
