"""granum.Simulation setters and checkpoint between steps, and granum.calibrate (issue 14).

- set_velocities: a grain in free flight moves by v dt in the next step (velocity Verlet, no force
  along x);
- set_positions: a grain moved onto another one touches it after the next step (the neighbour list
  was marked stale: the pair was not among the candidates before);
- every id and value is checked before anything changes;
- checkpoint(): `granum restart` of it ends with the same particles_final.csv as the straight run;
- calibrate(): recovers the hidden Young's modulus of examples/calibration/hertz-sphere.
"""

import filecmp
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import granum

SRC = Path(os.environ["GRANUM_SOURCE_DIR"])
POUR = SRC / "tests" / "program" / "cases" / "restart.toml"
GRANUM = os.environ["GRANUM_BIN"]


def free_grain(sim):
    p = sim.particles()
    free = np.flatnonzero(p["contacts"] == 0)
    assert free.size > 0, "no grain in free flight"
    return int(p["id"][free[0]]), p


def test_set_velocities_moves_a_free_grain_by_v_dt(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path / "run", threads=1)
    sim.step(10)
    gid, p = free_grain(sim)
    k = int(np.flatnonzero(p["id"] == gid)[0])
    x0 = p["x"][k].copy()
    sim.set_velocities([gid], [[0.25, 0.0, p["v"][k][2]]])
    q = sim.particles()
    assert q["v"][k][0] == 0.25 and q["x"][k][0] == x0[0]
    sim.step(1)
    x1 = sim.particles()["x"][k]
    assert x1[0] - x0[0] == pytest.approx(0.25 * sim.dt, rel=1e-12)
    sim.set_angular_velocities([gid], [[0.0, 0.0, 3.0]])
    assert sim.particles()["omega"][k][2] == 3.0


def test_set_positions_makes_the_new_contact(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path / "run", threads=1)
    sim.step(10)
    a, p = free_grain(sim)
    ka = int(np.flatnonzero(p["id"] == a)[0])
    # the grain farthest from a: certainly not among a's neighbour candidates
    d = np.linalg.norm(p["x"] - p["x"][ka], axis=1)
    kb = int(np.argmax(d))
    b = int(p["id"][kb])
    gap = p["radius"][ka] + p["radius"][kb] - 1e-7  # 0.1 um overlap
    target = p["x"][kb] + np.array([gap, 0.0, 0.0])
    sim.set_positions([a], [target])
    sim.set_velocities([a], [p["v"][kb]])
    sim.step(1)
    c = sim.contacts()
    pairs = set(zip(c["id_i"].tolist(), c["id_j"].tolist()))
    assert (min(a, b), max(a, b)) in pairs


def test_setters_check_everything_first(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path / "run", threads=1)
    sim.step(2)
    p = sim.particles()
    ids = p["id"][:2]
    with pytest.raises(ValueError, match="no grain has id"):
        sim.set_velocities([ids[0], 10**9], [[1, 0, 0], [1, 0, 0]])
    with pytest.raises(ValueError, match="not finite"):
        sim.set_positions(ids, [[0, 0, 0], [np.nan, 0, 0]])
    with pytest.raises(ValueError, match="shape"):
        sim.set_velocities(ids, [[1, 0, 0]])
    q = sim.particles()
    assert np.array_equal(q["v"], p["v"]) and np.array_equal(q["x"], p["x"])  # nothing changed


def test_checkpoint_restarts_bitwise(tmp_path):
    straight = tmp_path / "straight"
    subprocess.run([GRANUM, "run", str(POUR), "--out", str(straight), "-q", "--threads", "1"], check=True)
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path / "py", threads=1)
    sim.step(3000)
    ck = sim.checkpoint()
    assert Path(ck).is_file() and Path(ck).name == f"step_{sim.step_count:012d}.ckpt"
    sim.run()
    cont = tmp_path / "cont"
    subprocess.run([GRANUM, "restart", ck, "--out", str(cont), "-q", "--threads", "1"], check=True)
    for d in (tmp_path / "py", cont):
        assert filecmp.cmp(straight / "particles_final.csv", d / "particles_final.csv", shallow=False), d


def test_calibrate_recovers_the_hertz_modulus(tmp_path, monkeypatch):
    monkeypatch.setenv("GRANUM_PROGRAM", GRANUM)
    cal = SRC / "examples" / "calibration" / "hertz-sphere" / "hertz-sphere.calibration.toml"
    r = granum.calibrate(cal, tmp_path / "cal", workers=2)
    e = r["best"]["parameters"]["material.grain.youngs_modulus"]
    assert e == pytest.approx(2.3e8, rel=0.02)  # the targets: E = 2.2, 2.3, 2.4e8 Pa
    assert len(r["table"]) >= 8 and r["exit_code"] == 0


def test_calibrate_bad_file_is_an_input_error(tmp_path, monkeypatch):
    monkeypatch.setenv("GRANUM_PROGRAM", GRANUM)
    bad = tmp_path / "bad.calibration.toml"
    bad.write_text('case = "nothere.toml"\n')
    with pytest.raises(granum.InputError) as e:
        granum.calibrate(bad, tmp_path / "out")
    assert e.value.line == 1 and e.value.file == str(bad)


def test_output_and_checkpoint_callbacks(tmp_path):
    """on_output sees every series.csv row as it is written (the rows in the file are the calls),
    and on_checkpoint every checkpoint file, with the simulation readable at that moment."""
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path / "run", threads=1)
    rows, frames, ckpts, steps = [], [], [], []

    def out(s, kind, path):
        (rows if kind == "series" else frames).append(path)
        steps.append(s.step_count)

    sim.on_output(out)
    sim.on_checkpoint(lambda s, kind, path: ckpts.append((kind, path, Path(path).is_file())))
    sim.step(2500)
    ck = sim.checkpoint()
    sim.run()
    n_rows = len((tmp_path / "run" / "series.csv").read_text().splitlines()) - 1
    assert len(rows) == n_rows and set(rows) == {str(tmp_path / "run" / "series.csv")}
    assert steps == sorted(steps)
    assert (("checkpoint", ck, True) in ckpts) and ckpts[-1][1].endswith("final.ckpt") and all(c[2] for c in ckpts)


def test_a_raising_output_callback_pauses_and_raises(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path / "run", threads=1)

    def bad(s, kind, path):
        if s.step_count >= 1000:
            raise RuntimeError("stop here")

    sim.on_output(bad)
    with pytest.raises(RuntimeError, match="stop here"):
        sim.run()
    assert 1000 <= sim.step_count < 1300
