"""Figures of the crushing test (docs/crush.md): a granule compressed between two plates.

Inputs (run folder): crush.csv (one row per series row from the start of the approach: s, F_top,
F_bottom, F, broken bonds by mode, the energies) and run.json ("crush": f_b, s_b, diameter,
hertz_fit {ok, c, e_eff, log_log_slope, s_max}, broken, fragments).

Outputs (into the plots folder):
  F_vs_s.png             F against the plate approach s (and F_top, F_bottom), the breakage point
                         (F_B, s_B) marked, the Hertz fit F = c s^1.5 drawn over the range it was
                         fitted on; an inset of the same on log-log axes with its slope
  broken_bonds_vs_s.png  bonds broken in tension and in shear against s, the breakage marked
  energy_vs_s.png        plate work, contact and bond elastic energy, kinetic energy and the
                         dissipated remainder against s
"""
import math
import os

from _common import load_run_json, load_table, new_figure, note, real, run_title, save

MM = 1e3  # m -> mm on the s axes


def _curve(table, key):
    v = table.num(key)
    return v if v is not None else [math.nan] * table.rows


def _mark_breakage(ax, crush, scale=1.0, y=None):
    s_b, f_b = real(crush.get("s_b")), real(crush.get("f_b"))
    if s_b is None:
        return
    ax.axvline(s_b * MM, color="#c0392b", ls=":", lw=1)
    if y is not None and f_b is not None:
        ax.plot([s_b * MM], [f_b * scale], "o", color="#c0392b", ms=7, mfc="none", mew=1.5,
                label=f"breakage: F$_B$ = {f_b:.4g} N at s$_B$ = {s_b * MM:.4g} mm")


def plot_force(run_dir, out, written, t, crush, title):
    s = _curve(t, "s")
    f, ft, fb = _curve(t, "F"), _curve(t, "F_top"), _curve(t, "F_bottom")
    keep = [k for k in range(t.rows) if math.isfinite(s[k]) and s[k] >= 0 and math.isfinite(f[k])]
    if not keep:
        note("crush: no row with s >= 0 in crush.csv; F_vs_s.png not drawn")
        return
    x = [s[k] * MM for k in keep]
    fig, (ax,) = new_figure(title, "force against plate approach")
    ax.plot(x, [ft[k] for k in keep], color="0.6", lw=0.8, label="F$_{top}$")
    ax.plot(x, [fb[k] for k in keep], color="0.75", lw=0.8, ls="--", label="F$_{bottom}$")
    ax.plot(x, [f[k] for k in keep], color="#1f4e9c", lw=1.5, zorder=3, label="F = (F$_{top}$ + F$_{bottom}$)/2")
    hertz = crush.get("hertz_fit") if isinstance(crush.get("hertz_fit"), dict) else {}
    c, s_max = real(hertz.get("c")), real(hertz.get("s_max"))
    if hertz.get("ok") and c and s_max:
        n = 60
        hs = [s_max * k / n for k in range(n + 1)]
        e_eff, slope = real(hertz.get("e_eff")), real(hertz.get("log_log_slope"))
        label = "Hertz fit F = (1/3) E* $\\sqrt{d}$ s$^{1.5}$"
        if e_eff is not None:
            label += f": E$_{{eff}}$ = {e_eff / 1e6:.4g} MPa"
        if slope is not None:
            label += f", log-log slope {slope:.2f}"
        ax.plot([v * MM for v in hs], [c * v * math.sqrt(v) for v in hs], color="#e67e22", lw=2.2, alpha=0.8,
                label=label)
        # continued (thin) beyond the fitted range, to show where the curve leaves Hertz
        s_end = min(max(x) / MM, 3 * s_max)
        hs2 = [s_max + (s_end - s_max) * k / n for k in range(n + 1)]
        ax.plot([v * MM for v in hs2], [c * v * math.sqrt(v) for v in hs2], color="#e67e22", lw=0.8, ls=":")
    _mark_breakage(ax, crush, y=True)
    ax.set_xlabel("plate approach s [mm]")
    ax.set_ylabel("force F [N]")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    if crush.get("broken") is False:
        ax.text(0.98, 0.03, "no breakage (stopped at max_displacement)", transform=ax.transAxes, ha="right",
                color="#c0392b")
    ax.legend(loc="upper left")
    save(fig, os.path.join(out, "F_vs_s.png"), written)


def plot_bonds(run_dir, out, written, t, crush, title):
    s = _curve(t, "s")
    bt, bs = _curve(t, "broken_tension"), _curve(t, "broken_shear")
    keep = [k for k in range(t.rows) if math.isfinite(s[k]) and s[k] >= 0]
    if not keep:
        return
    x = [s[k] * MM for k in keep]
    fig, (ax,) = new_figure(title, "broken bonds against plate approach")
    ax.plot(x, [bt[k] for k in keep], color="#c0392b", lw=1.5, label="broken in tension")
    ax.plot(x, [bs[k] for k in keep], color="#1f4e9c", lw=1.5, ls="--", label="broken in shear")
    ax.plot(x, [bt[k] + bs[k] for k in keep], color="0.3", lw=0.8, ls=":", label="total")
    _mark_breakage(ax, crush)
    start = crush.get("bonds_start")
    if isinstance(start, int) and start == 0:
        ax.text(0.02, 0.97, "the granule has no bonds", transform=ax.transAxes, va="top", color="0.3")
    ax.set_xlabel("plate approach s [mm]")
    ax.set_ylabel("broken bonds [-]")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper left")
    save(fig, os.path.join(out, "broken_bonds_vs_s.png"), written)


def plot_energy(run_dir, out, written, t, crush, title):
    s = _curve(t, "s")
    keep = [k for k in range(t.rows) if math.isfinite(s[k]) and s[k] >= 0]
    if not keep:
        return
    x = [s[k] * MM for k in keep]
    fig, (ax,) = new_figure(title, "energy balance: W_plates = E_contact + E_bond + E_kin + E_dissipated")
    for key, style in (("W_plates", {"color": "black", "lw": 1.8, "label": "plate work W"}),
                       ("E_contact", {"color": "#1f4e9c", "lw": 1.2, "label": "elastic, contacts"}),
                       ("E_bond", {"color": "#2e8b57", "lw": 1.2, "label": "elastic, bonds"}),
                       ("E_kin", {"color": "#e67e22", "lw": 1.0, "label": "kinetic"}),
                       ("E_dissipated", {"color": "#c0392b", "lw": 1.2, "ls": "--",
                                         "label": "dissipated (the remainder)"})):
        v = t.num(key)
        if v is None:
            continue
        ax.plot(x, [v[k] * 1e3 for k in keep], **style)
    _mark_breakage(ax, crush)
    ax.set_xlabel("plate approach s [mm]")
    ax.set_ylabel("energy [mJ]")
    ax.set_xlim(left=0)
    ax.legend(loc="upper left")
    save(fig, os.path.join(out, "energy_vs_s.png"), written)


def plot(run_dir, out, written):
    t = load_table(os.path.join(run_dir, "crush.csv"), "crush")
    if t is None:
        note("crush: no crush.csv in the run folder; no crush figures")
        return
    missing = t.missing("s", "F")
    if missing:
        note(f"crush: crush.csv lacks the column(s) {', '.join(missing)}; no crush figures")
        return
    run = load_run_json(run_dir)
    crush = run.get("crush") if isinstance(run.get("crush"), dict) else {}
    title = run_title(run_dir, run)
    plot_force(run_dir, out, written, t, crush, title)
    plot_bonds(run_dir, out, written, t, crush, title)
    plot_energy(run_dir, out, written, t, crush, title)
