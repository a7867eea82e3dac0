#!/usr/bin/python3
"""scripts/plots/crush.py on synthetic run folders (docs/crush.md, the crushing test's output
contract): a constructed curve F = c s^1.5 up to a peak, a sharp drop and a residual branch, with
bonds breaking after the peak; then a run without breakage, a crush.csv without the F column, an
absent crush.csv and a broken run.json. Checks the three figures are written (or, for the broken
inputs, that a note is given and nothing fails) and, through a recording axis, that the Hertz fit
is drawn over its fitted range and the breakage point at (s_B, F_B).
Usage: crush_plot_test.py PATH_TO_granum_plot.py"""
import contextlib
import io
import json
import math
import os
import shutil
import sys
import tempfile

script = os.path.abspath(sys.argv[1])
sys.path.insert(0, os.path.join(os.path.dirname(script), "plots"))
import _common  # noqa: E402
import crush  # noqa: E402

_common.plt.rcParams["savefig.dpi"] = 50
fail = []
C, S_B = 2e7, 1e-4  # F = c s^1.5: F_B = 20 N at s_B = 0.1 mm
F_B = C * S_B ** 1.5
HEADER = ("time [s],s [m],F_top [N],F_bottom [N],F [N],broken_tension [-],broken_shear [-],W_plates [J],"
          "E_contact [J],E_bond [J],E_kin [J],E_dissipated [J],inertial_number [-],balance [-]\n")


def build(folder, broken=True, columns=HEADER):
    os.makedirs(folder, exist_ok=True)
    rows, w = [], 0.0
    n = 100
    for k in range(-5, 2 * n):
        s = S_B * k / n
        if s <= 0:
            f = 0.0
        elif s <= S_B or not broken:
            f = C * s ** 1.5
        else:
            f = 0.3 * F_B + 0.1 * F_B * (s - S_B) / S_B  # the residual branch after the drop
        if rows and s > 0:
            w += 0.5 * (f + rows[-1][4]) * (S_B / n)
        bt = 0 if s <= S_B or not broken else int(400 * (s - S_B) / S_B)
        rows.append((1e-3 * k, s, f * 1.01, f * 0.99, f, bt, bt // 3, w, 0.6 * w, 0.2 * w, 0.0, 0.2 * w, 1e-4, 0.02))
    with open(os.path.join(folder, "crush.csv"), "w") as fh:
        fh.write(columns)
        for r in rows:
            fh.write(",".join(f"{v:.10g}" for v in r[:len(columns.split(","))]) + "\n")
    fit_to = 0.3
    s_max = (fit_to * F_B / C) ** (2 / 3)
    c = {"started": True, "broken": broken, "diameter": 2e-3, "bonds_start": 5000,
         "hertz_fit": {"ok": True, "c": C, "e_eff": 3 * C / math.sqrt(2e-3), "log_log_slope": 1.5, "s_max": s_max}}
    if broken:
        c.update({"f_b": F_B, "s_b": S_B})
    else:
        c.update({"f_b": None, "s_b": None})
    with open(os.path.join(folder, "run.json"), "w") as fh:
        json.dump({"title": "synthetic crush", "lab_tests": ["crush"], "crush": c}, fh)
    return s_max


class Recorder:
    """Wraps Axes.plot to record what is drawn."""

    def __init__(self):
        self.calls = []
        self.orig = _common.plt.Axes.plot

    def __enter__(self):
        rec = self

        def plot(ax, *args, **kw):
            rec.calls.append((args, kw))
            return rec.orig(ax, *args, **kw)

        _common.plt.Axes.plot = plot
        return self

    def __exit__(self, *a):
        _common.plt.Axes.plot = self.orig


tmp = tempfile.mkdtemp(prefix="crush_plot_")
try:
    # 1. a breakage: the three figures, the breakage marker at (s_B, F_B) in mm and N, the fit up to s_max
    run = os.path.join(tmp, "broken")
    s_max = build(run)
    out = os.path.join(run, "plots")
    os.makedirs(out)
    written = []
    with Recorder() as rec:
        crush.plot(run, out, written)
    names = sorted(os.path.basename(p) for p in written)
    if names != ["F_vs_s.png", "broken_bonds_vs_s.png", "energy_vs_s.png"]:
        fail.append(f"broken: figures {names}")
    for p in written:
        if not os.path.getsize(p) > 1000:
            fail.append(f"broken: {p} is empty")
    marks = [a for a, kw in rec.calls if "breakage" in str(kw.get("label", ""))]
    if not marks or abs(marks[0][0][0] - S_B * 1e3) > 1e-12 or abs(marks[0][1][0] - F_B) > 1e-9:
        fail.append(f"broken: breakage marker {marks}")
    fits = [a for a, kw in rec.calls if "Hertz fit" in str(kw.get("label", ""))]
    if not fits or abs(max(fits[0][0]) - s_max * 1e3) > 1e-12 or abs(max(fits[0][1]) - C * s_max ** 1.5) > 1e-9:
        fail.append("broken: the Hertz fit is not drawn up to its s_max")
    elif "1.50" not in str([kw.get("label") for a, kw in rec.calls if "Hertz fit" in str(kw.get("label", ""))]):
        fail.append("broken: the fit's slope is not in its label")
    # 2. no breakage: figures without the marker
    run = os.path.join(tmp, "intact")
    build(run, broken=False)
    out = os.path.join(run, "plots")
    os.makedirs(out)
    written = []
    with Recorder() as rec:
        crush.plot(run, out, written)
    if len(written) != 3 or any("breakage" in str(kw.get("label", "")) for a, kw in rec.calls):
        fail.append("intact: expected three figures and no breakage marker")
    # 3. broken inputs: a note, no figure, no exception
    for name, prep in (("no_F", lambda d: build(d, columns=HEADER.replace("F [N],", "G [N],"))),
                       ("absent", lambda d: os.makedirs(d)),
                       ("bad_json", lambda d: (build(d), open(os.path.join(d, "run.json"), "w").write("{oops")))):
        run = os.path.join(tmp, name)
        prep(run)
        written, err = [], io.StringIO()
        with contextlib.redirect_stderr(err):
            try:
                crush.plot(run, run, written)
            except Exception as e:  # noqa: BLE001
                fail.append(f"{name}: raised {type(e).__name__}: {e}")
        if name != "bad_json" and (written or "granum plot: crush" not in err.getvalue()):
            fail.append(f"{name}: expected a note and no figure, got {written} / {err.getvalue()!r}")
        if name == "bad_json" and len(written) != 3:
            fail.append("bad_json: the figures should still be drawn from crush.csv")
finally:
    shutil.rmtree(tmp)
for f in fail:
    print("FAIL:", f)
print("crush plot checks:", "failed" if fail else "ok")
sys.exit(1 if fail else 0)
