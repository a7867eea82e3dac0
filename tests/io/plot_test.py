#!/usr/bin/python3
"""scripts/granum_plot.py on synthetic run folders: a full series, a subset of columns, odd values,
and a missing file. Usage: plot_test.py PATH_TO_granum_plot.py"""
import math
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
fail = []


def run(folder):
    r = subprocess.run([sys.executable, script, folder], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def write(folder, text):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "series.csv"), "w") as f:
        f.write(text)


with tempfile.TemporaryDirectory() as tmp:
    full = os.path.join(tmp, "full")
    lines = ["time [s],step [-],kinetic_energy [J],rotational_energy [J],contacts [-],coordination [-],"
             "wall.top.fz [N],wall.top.z [m],wall.top.vz [m/s],wall.bottom.fz [N]"]
    for k in range(50):
        t = k * 1e-3
        lines.append(f"{t},{k * 100},{math.exp(-k / 5) if k else 0},{1e-3 * math.exp(-k / 4)},{3 * k},{k / 10},"
                     f"{-0.1 * k},{0.02 - 1e-4 * k},{-0.1},{0.1 * k}")
    write(full, "\n".join(lines) + "\n")
    rc, out, err = run(full)
    want = ["kinetic_energy.png", "coordination.png", "wall_top_force.png", "wall_top_position.png",
            "wall_top_other.png", "wall_bottom_force.png"]
    if rc != 0:
        fail.append(f"full: exit {rc}: {err}")
    for name in want:
        p = os.path.join(full, "plots", name)
        if not os.path.isfile(p) or os.path.getsize(p) < 1000:
            fail.append(f"full: {name} missing or empty")
        if p not in out.split("\n"):
            fail.append(f"full: {p} not printed")
    if len(out.strip().split("\n")) != len(want):
        fail.append(f"full: printed {out!r}")

    # only some columns, a blank value and a nan; no time column at all in the second case
    part = os.path.join(tmp, "part")
    write(part, "time [s],coordination [-]\n0,0\n0.1,\n0.2,nan\n0.3,4.1\n")
    rc, out, err = run(part)
    if rc != 0 or os.listdir(os.path.join(part, "plots")) != ["coordination.png"]:
        fail.append(f"part: exit {rc}, {out!r} {err!r}")
    notime = os.path.join(tmp, "notime")
    write(notime, "kinetic_energy [J]\n0\n0\n")  # nothing positive: linear scale
    rc, out, err = run(notime)
    if rc != 0 or "kinetic_energy.png" not in out:
        fail.append(f"notime: exit {rc}, {out!r} {err!r}")

    empty = os.path.join(tmp, "empty")
    write(empty, "time [s],kinetic_energy [J]\n")
    rc, out, err = run(empty)
    if rc != 0 or "no data rows" not in out:
        fail.append(f"empty: exit {rc}, {out!r}")

    rc, out, err = run(os.path.join(tmp, "absent"))
    if rc != 1 or "no time series" not in err:
        fail.append(f"absent: exit {rc}, {err!r}")

for f in fail:
    print("FAIL:", f)
print("plot_test:", "ok" if not fail else f"{len(fail)} failure(s)")
sys.exit(1 if fail else 0)
