"""granum.sweep (issue 14): a three-point sweep on two forkserver workers finishes, records its
failing point as failed, resumes without redoing finished points, and each run equals the
program's run of the same overrides bitwise."""

import filecmp
import json
import os
import subprocess
from pathlib import Path

import granum

SRC = Path(os.environ["GRANUM_SOURCE_DIR"])
TINY = SRC / "tests" / "program" / "cases" / "tiny.toml"
GRANUM = os.environ["GRANUM_BIN"]
GRID = {"material.glass.friction": [0.3, 0.5, -1.0]}  # -1: out of range, the failing run


def final_z(run):
    return {"z_mean": float(run.particles_final["z"].mean())}


def test_sweep_finishes_fails_one_and_resumes(tmp_path):
    case = granum.Case.load(TINY)
    df = granum.sweep(case, GRID, workers=2, out=tmp_path, measure=final_z)
    assert len(df) == 3
    assert list(df["material.glass.friction"]) == [0.3, 0.5, -1.0]
    assert list(df["status"]) == ["completed", "completed", "failed"]
    assert "friction = -1 is out of range" in df["message"][2]
    assert list(df["redone"]) == [True, True, True]
    assert (tmp_path / "sweep.csv").exists()
    # the 27 beads (3 mm apart, 2 mm wide, the lowest 0.5 mm above the floor) fall freely for the
    # 2 ms of the case: mean height 4.5 mm - g t^2 / 2 (velocity Verlet is exact for it)
    for k in (0, 1):
        t = df["time"][k]
        assert abs(t - 0.002) < 3e-6
        assert abs(df["z_mean"][k] - (0.0045 - 0.5 * 9.81 * t**2)) < 1e-12
    # a point's run is the program's run of the same overrides, bitwise
    ref = tmp_path / "ref"
    subprocess.run([GRANUM, "run", str(TINY), "--out", str(ref), "-q", "--threads", "1", "--set",
                    "material.glass.friction=0.3"], check=True)
    run0 = Path(df["run"][0])
    for name in ("series.csv", "particles_final.csv"):
        assert filecmp.cmp(ref / name, run0 / name, shallow=False), name
    # resumed: nothing redone, the same table; the finished runs' files untouched
    stamp = (run0 / "run.json").stat().st_mtime_ns
    again = granum.sweep(case, GRID, workers=2, out=tmp_path, measure=final_z)
    assert list(again["redone"]) == [False, False, False]
    assert list(again["status"]) == list(df["status"])
    assert list(again["z_mean"][:2]) == list(df["z_mean"][:2])
    assert (run0 / "run.json").stat().st_mtime_ns == stamp
    # a sweep interrupted after its first point: the others are run, the first is not
    (Path(df["run"][1]) / "sweep.json").unlink()
    third = granum.sweep(case, GRID, workers=1, out=tmp_path)
    assert list(third["redone"]) == [False, True, False]
    assert json.loads((Path(df["run"][1]) / "sweep.json").read_text())["status"] == "completed"
    # retry_failed runs the failed point again (it fails again)
    retry = granum.sweep(case, GRID, workers=1, out=tmp_path, retry_failed=True)
    assert list(retry["redone"]) == [False, False, True] and retry["status"][2] == "failed"


def test_grid_points():
    assert granum.grid_points({"a": [1, 2], "b": ["x", "y"]}) == [
        {"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 2, "b": "x"}, {"a": 2, "b": "y"}]
    assert granum.grid_points([{"a": 1}]) == [{"a": 1}]
