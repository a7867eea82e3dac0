#!/usr/bin/python3
"""granum plot RUN_DIR: figures of a run's time series.

Reads RUN_DIR/series.csv, whose header names carry their units ("time [s]", "kinetic_energy [J]",
"coordination [-]", "wall.top.fz [N]", "wall.top.z [m]", ...), and writes PNG files into
RUN_DIR/plots/:

  kinetic_energy.png        kinetic (and rotational) energy against time, log scale
  coordination.png          coordination number (and contact count) against time
  wall_<name>_force.png     each wall's force components against time
  wall_<name>_position.png  each wall's position / displacement components against time
  wall_<name>_other.png     any other column of that wall (velocity, contacts, stress, ...)

With an [oedometer] (columns oedo.*, docs/oedometer.md), from the rows after its start:

  e_vs_p.png                void ratio (from the plate gap, and Eq. 2 from e0) against p_top
  e_vs_logp.png             the same against log p_top (the usual e-log p plot)
  p_vs_t.png                p_top, p_bottom and sigma_r against time
  p_vs_u.png                p_top against the top plate's displacement [mm]
  eoed_vs_p.png             tangent E_oed (oedometer.csv) and E_oed per load step (run.json)
  tracked_velocities.png    |v| of the tracked grains and their differences from the central one
                            (tracked.csv, [[track]])

Any subset of the columns may be present; a figure whose columns are missing is skipped. The
paths written are printed, one a line. Exit status 0 on success (also when nothing could be
plotted), 1 when series.csv is missing or unreadable.

Usage: /usr/bin/python3 granum_plot.py RUN_DIR   (or the path of a series CSV file)
"""
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FORCE = re.compile(r"^(f|force|f[xyzn]|force_[xyzn]|f_[xyzn])$")
POSITION = re.compile(r"^([xyz]|d[xyz]|disp_[xyz]|displacement(_[xyz])?|position(_[xyz])?|gap)$")


class Column:
    def __init__(self, header):
        m = re.match(r"^\s*(.*?)\s*(\[(.*)\])?\s*$", header)
        self.header = header
        self.key = m.group(1)
        self.unit = (m.group(3) or "").strip()
        self.values = []

    def label(self, name=None):
        n = name if name is not None else self.key
        return f"{n} [{self.unit}]" if self.unit and self.unit != "-" else n


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_series(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    rows = [r for r in rows if r and not r[0].lstrip().startswith("#")]
    if not rows:
        return []
    cols = [Column(h) for h in rows[0]]
    for r in rows[1:]:
        for k, c in enumerate(cols):
            c.values.append(number(r[k]) if k < len(r) else math.nan)
    return cols


def finite(xs, ys, positive=False):
    pts = [(x, y) for x, y in zip(xs, ys) if math.isfinite(x) and math.isfinite(y) and (y > 0 or not positive)]
    return [p[0] for p in pts], [p[1] for p in pts]


def figure(path, title, xlabel, curves, ylabel, log=False, written=None):
    """curves: list of (label, xs, ys). Writes nothing when no curve has a point."""
    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=110)
    drawn = 0
    use_log = log
    if log:
        # log scale only when there is a positive value to draw
        use_log = any(finite(xs, ys, positive=True)[0] for _, xs, ys in curves)
    for label, xs, ys in curves:
        px, py = finite(xs, ys, positive=use_log)
        if not px:
            continue
        ax.plot(px, py, label=label, lw=1.2)
        drawn += 1
    if not drawn:
        plt.close(fig)
        return
    if use_log:
        ax.set_yscale("log")
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="major", alpha=0.35)
    if drawn > 1 or len(curves) > 1:
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    written.append(path)


def safe(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def scatter_figure(path, title, xlabel, ylabel, curves, logx=False, written=None, steps=None):
    """curves: list of (label, xs, ys, style); steps: optional (label, xs, ys) drawn as markers."""
    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=110)
    drawn = 0
    for label, xs, ys, style in curves:
        px, py = finite(xs, ys)
        if logx:
            pts = [(x, y) for x, y in zip(px, py) if x > 0]
            px, py = [q[0] for q in pts], [q[1] for q in pts]
        if not px:
            continue
        ax.plot(px, py, style, label=label, lw=1.2, ms=3)
        drawn += 1
    if steps:
        label, xs, ys = steps
        if xs:
            ax.plot(xs, ys, "o", label=label, ms=6)
            drawn += 1
    if not drawn:
        plt.close(fig)
        return
    if logx:
        ax.set_xscale("log")
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.35)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    written.append(path)


def oedometer_plots(run_dir, out, by_key, written):
    p = by_key.get("oedo.p_top")
    if p is None:
        return
    t = by_key["time"].values
    e2 = by_key.get("oedo.void_ratio_eq2")
    started = [k for k, v in enumerate(e2.values)] if e2 is None else [k for k, v in enumerate(e2.values) if math.isfinite(v)]
    if not started:
        return

    def col(name):
        c = by_key.get(name)
        return [c.values[k] for k in started] if c is not None else []

    pt = col("oedo.p_top")
    pk = [v / 1e3 for v in pt]
    curves = [("e from the plate gap", pk, col("oedo.void_ratio"), "-"), ("e, Eq. 2 from e0 (cylinder)", pk, col("oedo.void_ratio_eq2"), "-")]
    scatter_figure(os.path.join(out, "e_vs_p.png"), "Void ratio against pressure", "p_top [kPa]", "void ratio e [-]", curves, written=written)
    scatter_figure(os.path.join(out, "e_vs_logp.png"), "Void ratio against pressure (log)", "p_top [kPa]", "void ratio e [-]", curves,
                   logx=True, written=written)
    ts = [t[k] for k in started]
    scatter_figure(os.path.join(out, "p_vs_t.png"), "Plate pressures against time", "time [s]", "stress [kPa]",
                   [("p_top", ts, pk, "-"), ("p_bottom", ts, [v / 1e3 for v in col("oedo.p_bottom")], "-"),
                    ("sigma_r (side wall)", ts, [v / 1e3 for v in col("oedo.sigma_r")], "-")], written=written)
    scatter_figure(os.path.join(out, "p_vs_u.png"), "Pressure against displacement", "top plate displacement u [mm]", "p_top [kPa]",
                   [("p_top", [v * 1e3 for v in col("oedo.displacement")], pk, "-")], written=written)

    curve = os.path.join(run_dir, "oedometer.csv")
    tangent = []
    if os.path.isfile(curve):
        cc = {c.key: c for c in read_series(curve)}
        if "p_top" in cc and "e_oed_tangent" in cc:
            tangent = [("tangent E_oed (oedometer.csv)", [v / 1e3 for v in cc["p_top"].values],
                        [v / 1e6 if v > 0 else math.nan for v in cc["e_oed_tangent"].values], "-")]
    steps = None
    run_json = os.path.join(run_dir, "run.json")
    if os.path.isfile(run_json):
        import json
        try:
            with open(run_json) as f:
                ls = json.load(f).get("oedometer", {}).get("load_steps", [])
            steps = ("E_oed per load step (run.json)", [0.5 * (s["p_from"] + s["p_to"]) / 1e3 for s in ls], [s["e_oed"] / 1e6 for s in ls])
        except (OSError, ValueError, KeyError):
            steps = None
    scatter_figure(os.path.join(out, "eoed_vs_p.png"), "Oedometric modulus", "p_top [kPa]", "E_oed [MPa]", tangent, written=written,
                   steps=steps)

    tracked = os.path.join(run_dir, "tracked.csv")
    if os.path.isfile(tracked):
        tc = read_series(tracked)
        tk = {c.key: c for c in tc}
        if "time" in tk:
            tt = tk["time"].values
            fig, axes = plt.subplots(2, 1, figsize=(7, 6), dpi=110, sharex=True)
            for c in tc:
                if c.key.startswith("v."):
                    axes[0].plot(*finite(tt, c.values), lw=1, label=c.key)
                elif c.key.startswith("dv."):
                    axes[1].plot(*finite(tt, c.values), lw=1, label=c.key)
            axes[0].set_ylabel("|v| [m/s]")
            axes[1].set_ylabel("|v| - |v_central| [m/s]")
            axes[1].set_xlabel("time [s]")
            axes[0].set_title("Tracked grains (the first is the central one)")
            for a in axes:
                a.grid(True, alpha=0.35)
                a.legend(fontsize="x-small", ncol=3)
            fig.tight_layout()
            path = os.path.join(out, "tracked_velocities.png")
            fig.savefig(path)
            plt.close(fig)
            written.append(path)


def main(argv):
    if len(argv) != 2:
        print("usage: granum_plot.py RUN_DIR", file=sys.stderr)
        return 1
    arg = argv[1]
    if os.path.isfile(arg):
        series, run_dir = arg, os.path.dirname(os.path.abspath(arg))
    else:
        series, run_dir = os.path.join(arg, "series.csv"), arg
    if not os.path.isfile(series):
        print(f"granum plot: no time series at '{series}' (is '{arg}' a run folder?)", file=sys.stderr)
        return 1
    try:
        cols = read_series(series)
    except (OSError, csv.Error, UnicodeDecodeError) as e:
        print(f"granum plot: cannot read '{series}': {e}", file=sys.stderr)
        return 1
    by_key = {c.key: c for c in cols}
    if not cols or not cols[0].values:
        print(f"granum plot: '{series}' has no data rows; nothing to plot")
        return 0

    t = by_key.get("time")
    if t is not None:
        xs, xlabel = t.values, t.label()
    else:
        xs, xlabel = list(range(len(cols[0].values))), "row"
    out = os.path.join(run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    written = []

    energies = [c for c in cols if c.key in ("kinetic_energy", "rotational_energy")]
    if energies:
        unit = energies[0].unit or "J"
        figure(os.path.join(out, "kinetic_energy.png"), "Kinetic energy", xlabel,
               [(c.key.replace("_", " "), xs, c.values) for c in energies], f"energy [{unit}]", log=True,
               written=written)

    coord = by_key.get("coordination")
    contacts = by_key.get("contacts")
    if coord is not None:
        figure(os.path.join(out, "coordination.png"), "Coordination number", xlabel,
               [("coordination", xs, coord.values)], coord.label("coordination number"), written=written)
    elif contacts is not None:
        figure(os.path.join(out, "coordination.png"), "Contacts", xlabel,
               [("contacts", xs, contacts.values)], contacts.label("contacts"), written=written)

    walls = {}  # name -> [(quantity, Column)], in column order
    for c in cols:
        if c.key.startswith("wall.") and c.key.count(".") >= 2:
            name, qty = c.key[len("wall."):].rsplit(".", 1)
            walls.setdefault(name, []).append((qty, c))
    for name, items in walls.items():
        groups = {"force": [], "position": [], "other": []}
        for qty, c in items:
            kind = "force" if FORCE.match(qty) else "position" if POSITION.match(qty) else "other"
            groups[kind].append((qty, c))
        for kind, members in groups.items():
            if not members:
                continue
            units = sorted({c.unit for _, c in members if c.unit})
            ylabel = {"force": "force", "position": "position", "other": "value"}[kind]
            if len(members) == 1:
                ylabel = members[0][1].label(members[0][0])
            elif len(units) == 1 and units[0] != "-":
                ylabel += f" [{units[0]}]"
            curves = [(c.label(q) if len(units) > 1 else q, xs, c.values) for q, c in members]
            figure(os.path.join(out, f"wall_{safe(name)}_{kind}.png"), f"Wall '{name}': {kind}", xlabel, curves,
                   ylabel, written=written)

    oedometer_plots(run_dir, out, by_key, written)

    for p in written:
        print(p)
    if not written:
        print(f"granum plot: no plottable columns in '{series}' (looked for kinetic_energy, coordination, "
              "contacts, wall.<name>.<quantity>)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
