#!/usr/bin/python3
"""The figures of a calibration folder (`granum calibrate` runs this; docs/calibration.md).

Into DIR/plots/:
  curve.png        the measured mean curve and its band (repeats) against the best simulated curve
  convergence.png  the objective of every evaluation (failed ones marked) and the best so far
  sensitivity.png  the one-at-a-time sensitivity of each parameter around the optimum (log scale);
                   the parameters the data cannot identify are marked

Inputs: DIR/calibration.json, DIR/evaluations.csv, DIR/measured.csv and the best run's curve
file DIR/evals/NNNN/<simulated file>. Exit 0 also when a figure lacks its data (a note on stderr).

Usage: /usr/bin/python3 granum_calibrate_plot.py DIR
"""
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "plots"))
from _common import new_figure, save  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f)]


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def main(d):
    cal = json.load(open(os.path.join(d, "calibration.json")))
    out = os.path.join(d, "plots")
    os.makedirs(out, exist_ok=True)
    written = []
    title = f"granum calibrate: {os.path.basename(cal.get('calibration_file', d))}"
    sim = cal["simulated"]
    best = cal.get("best")
    meas = rows(os.path.join(d, "measured.csv"))
    if best and meas:
        fig, (ax,) = new_figure(title, "measured curve and best simulated curve")
        x = [num(r["x"]) for r in meas]
        if cal["measured"].get("band"):
            ax.fill_between(x, [num(r["lo"]) for r in meas], [num(r["hi"]) for r in meas], color="0.85",
                            label=f"measured band ({cal['measured']['repeats']} repeats)")
        ax.plot(x, [num(r["y"]) for r in meas], "k.", ms=3, label="measured (mean)")
        srows = rows(os.path.join(d, best["run"], sim["file"]))
        ax.plot([num(r[sim["x"]]) for r in srows], [num(r[sim["y"]]) for r in srows], "C3-",
                label=f"best simulated (evaluation {best['index']}, J = {best['objective']:.3g})")
        ax.axvspan(cal["measured"]["range_lo"], cal["measured"]["range_hi"], color="C0", alpha=0.05,
                   label="compared range")
        lo, hi = cal["measured"]["range_lo"], cal["measured"]["range_hi"]
        ax.set_xlim(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
        ax.set_xlabel(sim["x"])
        ax.set_ylabel(sim["y"])
        ax.legend(fontsize=8)
        save(fig, os.path.join(out, "curve.png"), written)
    ev = rows(os.path.join(d, "evaluations.csv"))
    if ev:
        fig, (ax,) = new_figure(title, "convergence: objective of each evaluation")
        idx = [int(r["index [-]"]) for r in ev]
        j = [num(r["objective [-]"]) for r in ev]
        ok = [r["status"] == "ok" for r in ev]
        colors = {"global": "C0", "local": "C1", "sensitivity": "C2"}
        for st, c in colors.items():
            pts = [(i, v) for i, v, o, r in zip(idx, j, ok, ev) if o and r["stage"] == st]
            if pts:
                ax.plot(*zip(*pts), "o", color=c, ms=4, label=st)
        bad = [(i, v) for i, v, o in zip(idx, j, ok) if not o]
        if bad:
            ax.plot(*zip(*bad), "x", color="k", ms=5, label="failed (penalty)")
        run, b = [], math.inf
        for i, v, o in zip(idx, j, ok):
            if o:
                b = min(b, v)
            run.append(b)
        ax.step(idx, run, "k-", where="post", lw=1, label="best so far")
        ax.set_yscale("log")
        ax.set_xlabel("evaluation [-]")
        ax.set_ylabel("objective J [-]")
        ax.legend(fontsize=8)
        save(fig, os.path.join(out, "convergence.png"), written)
    sens = (best or {}) and cal.get("sensitivity", {}).get("parameters", [])
    if sens:
        fig, (ax,) = new_figure(title, f"sensitivity: (J(u*-h) + J(u*+h))/2 - J*, h = {cal['sensitivity']['step']:g}")
        keys = [s["key"] for s in sens]
        top = max([s["sensitivity"] for s in sens] + [1e-300])
        floor = top * 1e-6  # a zero (a parameter that changes nothing) drawn at the axis' floor
        vals = [max(s["sensitivity"], floor) for s in sens]
        ax.barh(keys, vals, color=["C0" if s["identifiable"] else "0.6" for s in sens])
        for k, s in enumerate(sens):
            if not s["identifiable"]:
                ax.text(vals[k], k, f"  not identifiable ({s['sensitivity']:.2g})", va="center", fontsize=8)
        ax.set_xscale("log")
        ax.set_xlim(floor / 2, top * 3)
        ax.set_xlabel("sensitivity of J [-]")
        save(fig, os.path.join(out, "sensitivity.png"), written)
    for p in written:
        print(p)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
