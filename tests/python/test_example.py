"""examples/python/friction_sweep.py runs (label example): five oedometer runs on two forkserver
workers, the table and the figure written; e0 agrees with its definition from run.json's
volumes, and a second call redoes nothing."""

import json
import os
import subprocess
import sys
from math import pi
from pathlib import Path

import pandas as pd

SRC = Path(os.environ["GRANUM_SOURCE_DIR"])
SCRIPT = SRC / "examples" / "python" / "friction_sweep.py"


def test_friction_sweep(tmp_path):
    r = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    t = pd.read_csv(tmp_path / "friction_sweep.csv")
    assert list(t["material.grain.friction"]) == [0.05, 0.1, 0.2, 0.4, 0.8]
    assert set(t["status"]) == {"completed"}
    assert (tmp_path / "friction_sweep.png").stat().st_size > 10_000
    for run in sorted((tmp_path / "runs").glob("run*")):
        oed = json.loads((run / "run.json").read_text())["oedometer"]
        # e0 = (A H - V_s) / V_s, the cylinder of R = 2.5 mm filled to the nominal 4 mm
        vs = oed["grain_volume"]
        assert abs(oed["e0"] - (pi * 0.0025**2 * 0.004 - vs) / vs) < 1e-9
        assert 0 < oed["target"]["k0"] < 1.5
    stamp = {p: p.stat().st_mtime_ns for p in (tmp_path / "runs").glob("run*/run.json")}
    r = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert stamp == {p: p.stat().st_mtime_ns for p in (tmp_path / "runs").glob("run*/run.json")}
