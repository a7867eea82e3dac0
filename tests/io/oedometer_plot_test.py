#!/usr/bin/python3
"""scripts/plots/oedometer.py on synthetic run folders (docs/oedometer.md, the oedometer's output
contract): a constructed incremental oedometer test whose e-log sigma'_v curve is piecewise linear
with known C_c and C_s, then folders with files or columns missing, an older series-only run, an
unknown lab test and a broken run.json. Usage: oedometer_plot_test.py PATH_TO_granum_plot.py"""
import contextlib
import importlib.util
import io
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import traceback

script = os.path.abspath(sys.argv[1])
sys.path.insert(0, os.path.join(os.path.dirname(script), "plots"))
import _common  # noqa: E402
import oedometer  # noqa: E402

fail = []
_common.plt.rcParams["savefig.dpi"] = 50  # in this process only: the cases below check what is drawn, not its looks
CC, CS, CR = 0.12, 0.025, 0.03  # compression, swelling and recompression (seat to 12.5 kPa) indices
E0, SEAT = 0.80, 2e3
PROGRAMME = [("load", p) for p in (12.5e3, 25e3, 50e3, 100e3, 200e3, 400e3)] + \
            [("unload", p) for p in (200e3, 100e3, 50e3)] + [("reload", p) for p in (100e3, 200e3, 400e3)] + \
            [("load", 800e3)]
TITLE = "synthetic oedometer: C_c = 0.12, C_s = 0.025"
HOLD_TANGENT = 7.77e9  # a tangent modulus wrongly written on hold and unload rows: must never be drawn


def e_of(branch, s, state):
    """The constructed curve: recompression to 12.5 kPa, then the virgin line e = e1 - C_c log(s/12.5 kPa);
    unloading and reloading on the swelling line through the largest stress so far."""
    e1 = E0 - CR * math.log10(12.5e3 / SEAT)
    if branch in ("unload", "reload") or s < state["smax"]:
        return state["emax"] + CS * math.log10(state["smax"] / s)
    e = E0 - CR * math.log10(s / SEAT) if s <= 12.5e3 else e1 - CC * math.log10(s / 12.5e3)
    state["smax"], state["emax"] = s, e
    return e


def build(folder, title=TITLE):
    """Writes series.csv, oedometer.csv, oedometer_steps.csv, tracked.csv and run.json; returns the rows."""
    os.makedirs(folder, exist_ok=True)
    h = 0.01  # sample height [m]: u = H (e0 - e)/(1 + e0)
    state = {"smax": SEAT, "emax": E0}
    rows, steps = [], [(0, "seat", "seat", SEAT, SEAT, E0, 0.0)]
    t, s_prev, e_prev = 0.0, SEAT, E0
    for k in range(5):  # seated state held
        rows.append((t, "seat", "seat", SEAT, E0, math.nan))
        t += 1e-3
    for n, (branch, target) in enumerate(PROGRAMME, start=1):
        stage = f"step{n:02d}_{target / 1e3:g}kPa"
        e_target = e_of(branch, target, state)
        for m in range(1, 21):  # ramp of the stress (10 rows) then settlement at constant stress (10 rows)
            f = min(m / 10, 1.0)
            s = s_prev * (target / s_prev) ** f
            # 90 % of the step's change of e during the ramp, the rest as settlement at constant stress
            lag = 1 - 0.9 * f if m <= 10 else 0.1 * math.exp(-(m - 10) / 2.5)
            e = e_target - (e_target - e_prev) * (lag if m < 20 else 0.0)
            tan = (1 + E0) * s * math.log(10) / ((CC if s > 12.5e3 else CR) if branch == "load" else CS)
            rows.append((t, stage, branch, s, e, tan if branch in ("load", "reload") and m <= 10 else
                         (HOLD_TANGENT if branch == "unload" else math.nan)))
            t += 1e-3
        steps.append((n, stage, branch, target, target, e_target, t - 1e-3))
        s_prev, e_prev = target, e_target
    for m in range(10):  # a hold stage at the end, with a (wrong) modulus written on it
        rows.append((t, "hold", "hold", s_prev, e_prev, HOLD_TANGENT))
        t += 1e-3

    def k0(branch, s):
        return 0.45 if branch in ("load", "seat") else 0.45 * (state_max[0] / s) ** 0.4

    state_max = [SEAT]
    with open(os.path.join(folder, "oedometer.csv"), "w") as f:
        f.write("time [s],stage,branch,displacement [m],strain [-],p_top [Pa],p_bottom [Pa],sigma_v [Pa],k0 [-],"
                "void_ratio [-],void_ratio_eq2 [-],e_oed_tangent [Pa]\n")
        for (tt, stage, branch, s, e, tan) in rows:
            state_max[0] = max(state_max[0], s)
            u = h * (E0 - e) / (1 + E0)
            f.write(f"{tt:.6g},\"{stage}\",{branch},{u:.9g},{u / h:.9g},{s * 1.05:.9g},{s * 0.95:.9g},{s:.9g},"
                    f"{k0(branch, s):.6g},{e:.9g},{e:.9g},{tan:.6g}\n")
    state_max = [SEAT]
    with open(os.path.join(folder, "oedometer_steps.csv"), "w") as f:
        f.write("step [-],stage,branch,target [Pa],sigma_v [Pa],p_top [Pa],displacement [m],strain [-],void_ratio [-],"
                "k0 [-],e_oed [Pa],time [s]\n")
        for k, (n, stage, branch, target, s, e, tt) in enumerate(steps):
            state_max[0] = max(state_max[0], s)
            u = h * (E0 - e) / (1 + E0)
            eoed = (s - steps[k - 1][4]) * (1 + E0) / -(e - steps[k - 1][5]) if k else math.nan
            eoed = abs(eoed)
            f.write(f"{n},{stage},{branch},{target:.9g},{s:.9g},{s * 1.05:.9g},{u:.9g},{u / h:.9g},{e:.9g},"
                    f"{k0(branch, s):.6g},{eoed:.9g},{tt:.6g}\n")
    with open(os.path.join(folder, "series.csv"), "w") as f:
        f.write("time [s],kinetic_energy [J],coordination [-]\n")
        for (tt, *_rest) in rows:
            f.write(f"{tt:.6g},{1e-9 * (1 + math.sin(tt * 300)) + 1e-12},4.2\n")
    with open(os.path.join(folder, "tracked.csv"), "w") as f:
        f.write("time [s],v.C [m/s],v.L [m/s],dv.L [m/s]\n")
        for (tt, *_rest) in rows:
            f.write(f"{tt:.6g},{1e-4 * math.cos(tt * 50) ** 2},{1.2e-4 * math.cos(tt * 50) ** 2},"
                    f"{0.2e-4 * math.cos(tt * 50) ** 2}\n")
    st = {n: (s, e) for (n, _stage, _b, _t, s, e, _tt) in steps}
    run = {"title": title, "lab_tests": ["oedometer"],
           "oedometer": {"e0": E0, "seating_pressure": SEAT, "c_c": CC, "c_s": CS, "e_ur": 25e6,
                         "cc_points": [list(st[5]), list(st[6])], "cs_points": [list(st[6]), list(st[9])],
                         "target": {"pressure": 400e3, "reached": True}, "load_steps": []}}
    with open(os.path.join(folder, "run.json"), "w") as f:
        json.dump(run, f)
    return rows, steps


spec = importlib.util.spec_from_file_location("granum_plot", script)
granum_plot = importlib.util.module_from_spec(spec)
spec.loader.exec_module(granum_plot)


def run(folder, subprocess_run=False):
    """granum_plot.py FOLDER: exit status, stdout, stderr. In this process (saving a Python start and
    the matplotlib import per case) unless subprocess_run; an exception escaping main() is reported
    as the traceback the command would print."""
    if subprocess_run:
        r = subprocess.run([sys.executable, script, folder], capture_output=True, text=True)
        return r.returncode, r.stdout, r.stderr
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = granum_plot.main(["granum_plot.py", folder])
        except BaseException:  # noqa: B902 - any escape is a failure of the script
            rc = -1
            err.write("Traceback (in process)\n" + traceback.format_exc())
    return rc, out.getvalue(), err.getvalue()


def variant(full, folder):
    """A copy of the full folder without its figures and its tracked grains (fewer figures to draw)."""
    shutil.copytree(full, folder, ignore=shutil.ignore_patterns("plots", "tracked.csv"))


def pngs(folder):
    d = os.path.join(folder, "plots")
    return sorted(os.listdir(d)) if os.path.isdir(d) else []


def check_clean(name, rc, out, err, want_rc=0):
    if rc != want_rc:
        fail.append(f"{name}: exit {rc} (want {want_rc}): {err}")
    if "Traceback" in err or "Traceback" in out:
        fail.append(f"{name}: a traceback: {err}")


OEDO = ["e_log_sigma.png", "eoed_vs_sigma.png", "k0_vs_sigma.png", "settlement_vs_time.png", "p_vs_u.png",
        "tracked_velocities.png"]

with tempfile.TemporaryDirectory() as tmp:
    # 1. the full run folder: every figure, nothing to complain about
    full = os.path.join(tmp, "full")
    rows, steps = build(full)
    # every figure carries the run's title, axis labels and a legend: seen as each one is saved
    seen = []
    real_save = _common.save

    def spy(fig, path, written):
        ax = fig.axes[0]
        seen.append((os.path.basename(path), fig._suptitle.get_text() if fig._suptitle else "",
                     all(a.get_xlabel() or a.get_shared_x_axes().get_siblings(a) != [a] for a in fig.axes),
                     bool(ax.get_ylabel()), any(a.get_legend() is not None for a in fig.axes)))
        real_save(fig, path, written)

    _common.save = granum_plot.save = spy  # the lab-test modules import it from _common when loaded
    rc, out, err = run(full)
    _common.save = granum_plot.save = real_save
    for name, sup, xl, yl, leg in seen:
        if sup.replace("\n", " ") != TITLE or not (xl and yl and leg):
            fail.append(f"{name}: title {sup!r}, labels {xl} {yl}, legend {leg}")
    if sorted(s[0] for s in seen) != sorted(OEDO + ["kinetic_energy.png", "coordination.png"]):
        fail.append(f"figures drawn: {[s[0] for s in seen]}")
    check_clean("full", rc, out, err)
    if err.strip():
        fail.append(f"full: unexpected notes: {err!r}")
    for name in OEDO + ["kinetic_energy.png", "coordination.png"]:
        p = os.path.join(full, "plots", name)
        if not os.path.isfile(p) or os.path.getsize(p) < 5000:
            fail.append(f"full: {name} missing or near empty")
        elif p not in out.split("\n"):
            fail.append(f"full: {p} not printed")

    # 2. C_c and C_s from the step end points against the constructed curve
    st = oedometer.read_steps(full)
    ix = oedometer.indices_from_steps(st)
    if ix["c_c"] is None or abs(ix["c_c"] - CC) > 1e-6:
        fail.append(f"C_c from the steps {ix['c_c']} != {CC}")
    if ix["c_s"] is None or abs(ix["c_s"] - CS) > 1e-6:
        fail.append(f"C_s from the steps {ix['c_s']} != {CS}")
    if ix["cs_points"] and [p[0] for p in ix["cs_points"]] != [400e3, 50e3]:
        fail.append(f"C_s points {ix['cs_points']}: want 400 kPa to 50 kPa")

    # 3. the modulus plot: tangent only from load/reload rows, step moduli at the steps' mean stress
    rec = oedometer.read_record(full)
    m = oedometer.modulus_series(rec, st, {"e_ur": 25e6})
    tx, ty = m["tangent"]
    want_t = [(s, tan) for (_t, _st, b, s, _e, tan) in rows if b in ("load", "reload") and math.isfinite(tan)]
    if len(tx) != len(want_t) or any(abs(a - b[0]) > 1e-6 * b[0] for a, b in zip(tx, want_t)):
        fail.append(f"tangent: {len(tx)} points, want the {len(want_t)} load/reload rows")
    if any(abs(v - HOLD_TANGENT) < 1 for v in ty):
        fail.append("tangent: a hold or unload row's modulus is drawn")
    branches = [s["branch"] for s in m["steps"]]
    if branches != [b for (_n, _s, b, *_r) in steps[1:]]:
        fail.append(f"step moduli branches {branches}")
    for s, (n, _stage, b, _tg, sig, e, _tt) in zip(m["steps"], steps[1:]):
        s0, e_0 = steps[n - 1][4], steps[n - 1][5]
        # virgin steps: E_oed = (1 + e0) dsigma / (C_c log10(s1/s0)), the constructed line's value
        ref = (1 + E0) * (sig - s0) / (-(e - e_0))
        if abs(s["sigma_mean"] - 0.5 * (sig + s0)) > 1e-6 or abs(s["e_oed"] - abs(ref)) > 1e-6 * abs(ref):
            fail.append(f"step {n}: {s}")
        if b == "load" and s0 >= 12.5e3 and n < 7:
            want = (1 + E0) * (sig - s0) / (CC * math.log10(sig / s0))
            if abs(s["e_oed"] - want) > 1e-5 * want:
                fail.append(f"step {n}: E_oed {s['e_oed']} != {want} of the constructed line")
    if m["e_ur"] != 25e6 or m["e_ur_range"] != (50e3, 400e3):
        fail.append(f"E_ur {m['e_ur']} over {m['e_ur_range']}")
    # a hold row reaching the modulus series through the branch "other" rule neither
    rec.branch = ["other" if b == "hold" else b for b in rec.branch]
    rec.branch = oedometer.classify_other(rec.stage, rec.branch, rec.u)
    if any(abs(v - HOLD_TANGENT) < 1 for v in oedometer.modulus_series(rec, st, {})["tangent"][1]):
        fail.append("tangent: an 'other' stage without plate motion is drawn as a modulus")

    if _common.run_title(os.path.join(tmp, "my_run"), {}) != "my_run" or \
            _common.run_title(tmp, {"case": {"title": "old"}}) != "old":
        fail.append("run_title fallbacks")

    # 4. files missing: a note, the generic figures, exit 0, no traceback
    bare = os.path.join(tmp, "bare")
    variant(full, bare)
    for f in ("oedometer.csv", "oedometer_steps.csv"):
        os.remove(os.path.join(bare, f))
    rc, out, err = run(bare, subprocess_run=True)  # once as the command runs: exit status and stderr
    check_clean("bare", rc, out, err)
    if "no oedometer.csv, oedometer_steps.csv" not in err or pngs(bare) != ["coordination.png", "kinetic_energy.png"]:
        fail.append(f"bare: {pngs(bare)} {err!r}")

    # only the steps: the step figures, no record figures
    steps_only = os.path.join(tmp, "steps_only")
    variant(full, steps_only)
    os.remove(os.path.join(steps_only, "oedometer.csv"))
    rc, out, err = run(steps_only)
    check_clean("steps_only", rc, out, err)
    if not {"e_log_sigma.png", "eoed_vs_sigma.png", "k0_vs_sigma.png"} <= set(pngs(steps_only)) or \
            "settlement_vs_time.png" in pngs(steps_only) or "no displacement record" not in err:
        fail.append(f"steps_only: {pngs(steps_only)} {err!r}")

    # a column missing in both files (k0): the note names it, no K0 figure
    nok0 = os.path.join(tmp, "nok0")
    variant(full, nok0)
    for f in ("oedometer.csv", "oedometer_steps.csv"):
        p = os.path.join(nok0, f)
        lines = open(p).read().splitlines()
        k = [c.split(" [")[0] for c in lines[0].split(",")].index("k0")
        with open(p, "w") as g:  # the stage names hold no comma: a plain split is exact here
            g.write("\n".join(",".join(c for j, c in enumerate(ln.split(",")) if j != k) for ln in lines) + "\n")
    rc, out, err = run(nok0)
    check_clean("nok0", rc, out, err)
    if "k0_vs_sigma.png" in pngs(nok0) or "k0" not in err or "e_log_sigma.png" not in pngs(nok0):
        fail.append(f"nok0: {pngs(nok0)} {err!r}")

    # unreadable bytes and a broken run.json: notes, exit 0
    broken = os.path.join(tmp, "broken")
    variant(full, broken)
    with open(os.path.join(broken, "oedometer_steps.csv"), "wb") as g:
        g.write(b"\xff\xfe\x00garbage\n")
    with open(os.path.join(broken, "run.json"), "w") as g:
        g.write("{\"title\": ")
    rc, out, err = run(broken)
    check_clean("broken", rc, out, err)
    if "run.json" not in err or "oedometer_steps.csv" not in err or "e_log_sigma.png" not in pngs(broken):
        fail.append(f"broken: {pngs(broken)} {err!r}")

    # an unknown lab test: a note, the rest drawn
    other = os.path.join(tmp, "other")
    variant(full, other)
    j = json.load(open(os.path.join(other, "run.json")))
    j["lab_tests"] = ["triaxial", "../evil", "oedometer"]
    json.dump(j, open(os.path.join(other, "run.json"), "w"))
    rc, out, err = run(other)
    check_clean("other", rc, out, err)
    if "lab test 'triaxial'" not in err or "'../evil'" not in err or "e_log_sigma.png" not in pngs(other):
        fail.append(f"other: {pngs(other)} {err!r}")

    # 5. an older run: series.csv oedo.* columns, an oedometer.csv without branch, no lab_tests
    old = os.path.join(tmp, "old")
    os.makedirs(old)
    with open(os.path.join(old, "series.csv"), "w") as f:
        f.write("time [s],kinetic_energy [J],oedo.p_top [Pa],oedo.p_bottom [Pa],oedo.k0 [-],oedo.displacement [m],"
                "oedo.void_ratio [-],oedo.void_ratio_eq2 [-]\n")
        f.write("0,1e-6,0,0,nan,0,0.9,nan\n")  # before the start
        for k in range(60):
            p = 400e3 * k / 40 if k <= 40 else 400e3 - 300e3 * (k - 40) / 19
            u = 1e-4 * (p / 400e3) ** 0.5 if k <= 40 else 1e-4 - 1e-5 * (400e3 - p) / 300e3
            f.write(f"{1e-3 * (k + 1)},1e-7,{p},{0.9 * p},0.45,{u},{0.8 - 1.8 * u / 0.01},{0.8 - 1.8 * u / 0.01}\n")
    with open(os.path.join(old, "oedometer.csv"), "w") as f:
        f.write("time [s],stage,displacement [m],strain [-],p_top [Pa],void_ratio [-],void_ratio_eq2 [-],e_oed_tangent [Pa]\n")
        for k in range(60):
            p = 400e3 * k / 40 if k <= 40 else 400e3 - 300e3 * (k - 40) / 19
            u = 1e-4 * (p / 400e3) ** 0.5 if k <= 40 else 1e-4 - 1e-5 * (400e3 - p) / 300e3
            f.write(f"{1e-3 * (k + 1)},{'compress' if k <= 40 else 'unload'},{u},{u / 0.01},{p},0.8,0.8,"
                    f"{1e7 if k <= 40 else HOLD_TANGENT}\n")
    json.dump({"case": {"title": "an older run"},
               "oedometer": {"e0_cylinder": 0.8, "load_steps": [{"p_from": 100e3, "p_to": 200e3, "e_oed": 2e7},
                                                                 {"p_from": 200e3, "p_to": 400e3, "e_oed": 3e7}]}},
              open(os.path.join(old, "run.json"), "w"))
    rc, out, err = run(old)
    check_clean("old", rc, out, err)
    for name in ("e_log_sigma.png", "eoed_vs_sigma.png", "k0_vs_sigma.png", "settlement_vs_time.png", "p_vs_u.png"):
        if name not in pngs(old):
            fail.append(f"old: {name} missing ({pngs(old)}, {err!r})")
    with contextlib.redirect_stderr(io.StringIO()):
        old_record = oedometer.read_record(old)
    mo = oedometer.modulus_series(old_record, None, json.load(open(os.path.join(old, "run.json")))["oedometer"])
    if len(mo["tangent"][0]) != 40 or any(abs(v - HOLD_TANGENT) < 1 for v in mo["tangent"][1]) or \
            [s["sigma_mean"] for s in mo["steps"]] != [150e3, 300e3]:
        fail.append(f"old: modulus series {len(mo['tangent'][0])} tangent points, steps {mo['steps']}")

for f in fail:
    print("FAIL:", f)
print("oedometer_plot_test:", "ok" if not fail else f"{len(fail)} failure(s)")
sys.exit(1 if fail else 0)
