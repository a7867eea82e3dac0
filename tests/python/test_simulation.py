"""granum.Simulation: the program's Runner from Python (issue 14, items 3-5).

A run from Python, paused and resumed by step(), run(until_stage=...) and callbacks, writes
series.csv and particles_final.csv byte-identical to `granum run` of the same case; arrays are
read-only copies in id order.
"""

import filecmp
import json
import os
import re
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pytest

import granum

SRC = Path(os.environ["GRANUM_SOURCE_DIR"])
CASES = SRC / "tests" / "program" / "cases"
GRANUM = os.environ["GRANUM_BIN"]
POUR = CASES / "restart.toml"  # 400 grains poured into a box, then a lid pressed: ~20,000 steps, 1 s


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    subprocess.run([GRANUM, "run", str(POUR), "--out", str(out), "-q", "--threads", "1"], check=True)
    return out


def same_files(a, b):
    for name in ("series.csv", "particles_final.csv", "events.csv"):
        if name == "events.csv":
            # the messages name the case and the folder alike; the rows' kinds and steps must agree
            rows = lambda d: [r.split(",")[1:4] for r in (d / name).read_text().splitlines()]
            assert rows(a) == rows(b), name
            continue
        assert filecmp.cmp(a / name, b / name, shallow=False), f"{name} differs from the program's"


def test_run_equals_the_program_bitwise(cli_run, tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False)
    assert sim.run() == "completed"
    same_files(cli_run, tmp_path)
    assert json.loads((tmp_path / "run.json").read_text())["status"] == "completed"
    assert (tmp_path / "checkpoints" / "final.ckpt").exists()


def test_paused_run_equals_the_program_bitwise(cli_run, tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False)
    seen = []
    sim.on_step(lambda s: seen.append(s.step_count), every=997)
    starts, ends = [], []
    sim.on_stage_start(lambda s, name: starts.append((name, s.stage_name)))
    sim.on_stage_end(lambda s, name: ends.append(name))
    assert sim.step(10) == "paused" and sim.step_count == 10
    assert sim.run(until_stage="pour") == "paused"
    assert sim.stage_name == "press" and ends == ["pour"]
    assert sim.time >= 0.04 - 1.5 * sim.dt  # the pour stage lasts 0.04 s
    assert sim.step(123) == "paused"
    assert sim.run() == "completed"
    assert seen == list(range(997, sim.step_count + 1, 997))
    assert starts == [("pour", "pour"), ("press", "press")] and ends == ["pour", "press"]
    same_files(cli_run, tmp_path)
    with pytest.raises(RuntimeError, match="has ended"):
        sim.step()


def test_stop_from_a_callback(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False)
    sim.on_step(lambda s: granum.STOP if s.step_count >= 300 else None, every=100)
    assert sim.run() == "paused" and sim.step_count == 300 and sim.status == "paused"


def test_arrays_are_read_only_copies_in_id_order(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False)
    sim.step(500)
    p = sim.particles()
    n = len(p["id"])
    assert n == 400 and list(p["id"]) == list(range(400))
    assert p["x"].shape == (n, 3) and p["x"].dtype == np.float64
    for k, a in p.items():
        assert not a.flags.writeable, k
        with pytest.raises(ValueError):
            a[0] = 0
    # a copy: stepping on leaves it as it was
    x0 = p["x"].copy()
    sim.step(50)
    assert np.array_equal(p["x"], x0) and not np.array_equal(sim.particles()["x"], x0)
    # the radii come from the case's range, the masses from the density (2500 kg/m^3)
    r = p["radius"]
    assert r.min() >= 0.0008 and r.max() <= 0.0012
    assert np.allclose(p["mass"], 2500 * 4 / 3 * np.pi * r**3, rtol=1e-12)
    assert sim.material_names[p["material"][0]] == "glass"
    w = sim.walls()
    assert "lid" in w["name"] and w["force"].shape == (len(w["name"]), 3)
    assert not w["force"].flags.writeable


def test_case_errors_before_a_run(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, progress=False)
    with pytest.raises(ValueError, match="no such stage"):
        sim.run(until_stage="settle")
    with pytest.raises(TypeError):
        granum.Simulation("case.toml")  # type: ignore[arg-type]


def test_progress_sink_and_messages(tmp_path, capsys):
    got = []
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=got.append)
    sim.run(until_stage="pour")
    for p in got:
        assert set(p) >= {"stage", "fraction", "time", "step", "steps_per_second", "eta_seconds", "quantity"}
        assert p["stage"] in ("pour 1/2", "press 2/2")  # the last may come from the step that ended pour
    assert capsys.readouterr().err == ""  # the engine writes nothing to the terminal by itself


def test_blow_up_raises(tmp_path):
    case = granum.Case.load(CASES / "blowup_dt.toml")
    sim = granum.Simulation(case, out=tmp_path, threads=1, progress=False)
    with pytest.raises(granum.BlowUpError) as e:
        sim.run()
    assert json.loads((tmp_path / "run.json").read_text())["status"] == "blow_up"
    assert e.value.message and sim.status == "blow_up"
    with pytest.raises(RuntimeError, match="has ended"):
        sim.step()
    # blowup/ as `granum run` keeps it: the last good step, restartable, at the program's step
    kept = tmp_path / "blowup"
    assert (kept / "last_good.ckpt").exists() and (kept / "blown_up.ckpt").exists()
    assert (kept / "last_good" / "particles.pvd").exists() and (kept / "blown_up" / "particles.pvd").exists()
    assert f"kept in {kept}" in e.value.message, e.value.message
    r = subprocess.run(
        [GRANUM, "run", str(CASES / "blowup_dt.toml"), "--out", str(tmp_path / "cli"), "-q", "--threads", "1"],
        capture_output=True,
        text=True,
    )
    assert r.returncode != 0 and "kept in" in r.stderr
    step = lambda text: re.search(r"last_good/particles.pvd \(step (\d+);", text).group(1)
    assert step(e.value.message) == step(r.stderr)
    again = granum.Simulation.restart(kept / "last_good.ckpt", out=tmp_path / "again", threads=1, progress=False)
    assert again.step_count == int(step(r.stderr))


def test_contacts_against_brute_force(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False)
    sim.run()  # the pressed packing
    p, c = sim.particles(), sim.contacts()
    x, r = p["x"], p["radius"]
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    gap = d - (r[:, None] + r[None, :])
    i, j = np.nonzero(np.triu(gap < 0, k=1))  # ids are 0..n-1 in id order
    assert len(i) > 100
    assert list(zip(c["id_i"], c["id_j"])) == list(zip(i, j))
    assert np.allclose(c["overlap"], -gap[i, j], rtol=1e-9, atol=1e-15)
    assert not c["force"].flags.writeable
    # grain-wall: the box floor (z = 0) touches the grains with z < r
    w = sim.walls()
    floor = w["name"].index("box_zlo")
    wc = sim.wall_contacts()
    on_floor = wc["id"][wc["wall"] == floor]
    assert list(on_floor) == list(np.nonzero(x[:, 2] < r)[0])
    assert np.allclose(wc["overlap"][wc["wall"] == floor], (r - x[:, 2])[on_floor], rtol=1e-9, atol=1e-15)


def test_read_run_folder(cli_run):
    run = granum.read(cli_run)
    assert run.status == "completed" and run.info["case"]["name"] == "restart"
    s = run.series
    assert s.attrs["units"]["time"] == "s" and s.attrs["units"]["kinetic_energy"] == "J"
    lines = (cli_run / "series.csv").read_text().splitlines()
    assert len(s) == len(lines) - 1
    assert list(s["step"]) == [int(row.split(",")[1]) for row in lines[1:]]
    pf = run.particles_final
    assert pf.attrs["units"]["vx"] == "m/s" and list(pf["id"]) == list(range(400))
    assert run.events is not None and "run_end" in set(run.events["kind"])
    assert "series" in run._repr_html_()
    with pytest.raises(FileNotFoundError, match="not a run folder"):
        granum.read(cli_run / "checkpoints")


def test_views_are_zero_copy_read_only_and_block_the_run(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False)
    sim.step(200)
    copies = sim.particles()
    with sim.view() as v:
        order = np.argsort(v["id"])
        for k in ("radius", "mass", "x", "v", "omega", "force", "torque"):
            assert np.array_equal(v[k][order], copies[k]), k  # the same values, in slot order
            assert not v[k].flags.writeable and not v[k].flags.owndata
            with pytest.raises(ValueError):
                v[k].flags.writeable = True
        assert sim.views_alive == 1
        with pytest.raises(RuntimeError, match="view"):
            sim.step()
        assert sim.step_count == 200
    assert sim.views_alive == 0
    x = sim.view()["x"]  # an array kept beyond its dict still blocks
    with pytest.raises(RuntimeError, match="view"):
        sim.run()
    del x
    assert sim.step(10) == "paused" and sim.step_count == 210


def test_series_columns_from_python(cli_run, tmp_path):
    top = {"z_top [m]": lambda s: float((s.particles()["x"][:, 2] + s.particles()["radius"]).max())}
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False, series=top)
    assert sim.run() == "completed"
    ours = (tmp_path / "series.csv").read_text().splitlines()
    cli = (cli_run / "series.csv").read_text().splitlines()
    assert ours[0] == cli[0] + ",z_top [m]"
    assert len(ours) == len(cli)
    for a, b in zip(ours, cli):
        assert a.rsplit(",", 1)[0] == b  # the engine's columns are the program's, byte for byte
    run = granum.read(tmp_path)
    assert run.series.attrs["units"]["z_top"] == "m"
    pf = run.particles_final
    assert abs(run.series["z_top"].iloc[-1] - (pf["z"] + pf["radius"]).max()) < 1e-9 * 0.1
    assert filecmp.cmp(cli_run / "particles_final.csv", tmp_path / "particles_final.csv", shallow=False)


def test_series_columns_and_restart(tmp_path):
    col = {"t2 [s]": lambda s: 2 * s.time}
    out = tmp_path / "a"
    sim = granum.Simulation(granum.Case.load(POUR), out=out, threads=1, progress=False, series=col)
    sim.step(3100)  # past the checkpoint at step 3000
    ckpt = out / "checkpoints" / "step_000000003000.ckpt"
    assert ckpt.exists()
    # the program cannot compute the Python column: it refuses to continue, with a clear message
    r = subprocess.run([GRANUM, "restart", str(ckpt), "-q", "--out", str(tmp_path / "b")], capture_output=True, text=True)
    assert r.returncode == 2 and "t2 [s]" in r.stderr and "granum.Simulation.restart" in r.stderr
    again = granum.Simulation.restart(ckpt, out=tmp_path / "c", threads=1, progress=False, series=col)
    assert again.run() == "completed"
    s = granum.read(tmp_path / "c").series
    assert np.allclose(s["t2"], 2 * s["time"], rtol=1e-9)
    with pytest.raises(ValueError, match="without commas"):
        granum.Simulation(granum.Case.load(POUR), out=tmp_path / "d", series={"a,b": lambda s: 0.0})


def test_no_reentry_from_callbacks(tmp_path):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False)
    seen = {}

    def inner(s):  # callbacks run between steps: a look is fine, stepping from inside the run is not
        seen["n"] = len(s.particles()["id"])
        with pytest.raises(RuntimeError, match="callbacks"):
            s.step(1)
        return granum.STOP

    sim.on_step(inner, every=50)
    series_view = []
    top = {"n [-]": lambda s: (series_view.append(pytest.raises(RuntimeError, s.view)), 0.0)[1]}
    assert sim.step(100) == "paused" and sim.step_count == 50 and seen["n"] == 400
    sim2 = granum.Simulation(granum.Case.load(POUR), out=tmp_path / "b", threads=1, progress=False, series=top)
    sim2.step(100)
    assert len(series_view) >= 1  # a series column callable ran inside the engine's stepping and got no view


def test_other_thread_waits_for_steps(tmp_path):
    import threading

    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False, poll_every=10)
    errors, started = [], threading.Event()
    sim.on_step(lambda s: started.set(), every=10)
    t = threading.Thread(target=lambda: sim.step(3000))
    t.start()
    started.wait(10)
    try:
        for _ in range(200):  # while the other thread steps, its state is refused, never read torn
            try:
                sim.particles()
            except RuntimeError as e:
                errors.append(str(e))
    finally:
        t.join()
    assert sim.step_count == 3000
    assert all("another thread" in e for e in errors)


def test_on_time(tmp_path, cli_run):
    sim = granum.Simulation(granum.Case.load(POUR), out=tmp_path, threads=1, progress=False)
    times = []
    sim.on_time(lambda s: times.append(s.time), every=0.01)
    assert sim.run() == "completed"
    dt = sim.dt
    expect = [0.01 * k for k in range(1, int((sim.time + 0.5 * dt) / 0.01) + 1)]
    assert len(times) == len(expect)
    assert all(abs(t - e) <= 0.5 * dt + 1e-12 for t, e in zip(times, expect))
    same_files(cli_run, tmp_path)  # the calls cut the run into stretches and change nothing


def test_restart_with_overrides_equals_the_program(tmp_path):
    """Simulation.restart(overrides=...) is `granum restart --set`: a finished run whose stage is
    changed runs that stage again from where the run ended (docs/cli.md, "Continuing a run"), to
    the particles of a straight run with the changed stage appended, and writes what the program's
    continuation writes, byte for byte."""
    tiny = CASES / "tiny.toml"
    longer = {"stage[1].time": 0.004}
    d = tomllib.loads(tiny.read_text())
    d["stage"].append(dict(d["stage"][0], name="settle_again", time=0.004))
    straight = tmp_path / "straight"
    granum.Simulation(granum.Case.from_dict(d, path=str(tiny)), out=straight, threads=1, progress=False).run()
    first = tmp_path / "first"
    assert granum.Simulation(granum.Case.load(tiny), out=first, threads=1, progress=False).run() == "completed"
    cli = tmp_path / "cli"
    subprocess.run(
        [GRANUM, "restart", str(first), "--out", str(cli), "-q", "--threads", "1", "--set", "stage[1].time=0.004"],
        check=True,
    )
    sim = granum.Simulation.restart(first, out=tmp_path / "py", threads=1, progress=False, overrides=longer)
    (ov,) = sim.case.overrides
    assert ov.startswith("stage[1].time=") and float(ov.split("=")[1]) == 0.004
    assert sim.run() == "completed"
    assert sim.time == pytest.approx(0.006, abs=sim.dt)
    same_files(cli, tmp_path / "py")
    assert filecmp.cmp(straight / "particles_final.csv", tmp_path / "py" / "particles_final.csv", shallow=False)
    with pytest.raises(granum.InputError, match="nothing to continue"):
        granum.Simulation.restart(first, out=tmp_path / "none", progress=False, overrides={"output.vtk": False})
