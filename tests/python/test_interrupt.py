"""Ctrl-C during Simulation.run() (issue 14, item 4): SIGINT to a Python process running a case
gives granum.Interrupted (a KeyboardInterrupt) naming the checkpoint, run.json "interrupted", and
`granum restart` of that checkpoint ends with the particles_final.csv and series.csv of a straight
`granum run`, byte for byte: for a signal while the engine steps without the GIL (served by the
stop test's PyErr_CheckSignals) and for one while a Python callback runs."""

import filecmp
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

import granum

SRC = Path(os.environ["GRANUM_SOURCE_DIR"])
CASE = SRC / "tests" / "program" / "cases" / "restart.toml"
GRANUM = os.environ["GRANUM_BIN"]
SLOWER = "simulation.dt_rayleigh_fraction=0.1"  # twice the steps: room to interrupt

CHILD = r"""
import sys, time, granum
case = granum.Case.load(sys.argv[1], overrides=[sys.argv[3]])
sim = granum.Simulation(case, out=sys.argv[2], threads=1, progress=False, poll_every=50)
def ready(s):
    if s.step_count == 2000:
        print("READY", flush=True)
        if sys.argv[4] == "callback":
            time.sleep(30)  # the signal lands here, in Python
sim.on_step(ready, every=1000)
try:
    sim.run()
except granum.Interrupted as e:
    print("CHECKPOINT", e.checkpoint, "STEP", sim.step_count, flush=True)
    raise
print("COMPLETED", flush=True)
"""


_ref = []


def reference(tmp_path):
    """The straight run from the command line, once for both tests."""
    if not _ref:
        ref = tmp_path / "ref"
        subprocess.run([GRANUM, "run", str(CASE), "--out", str(ref), "-q", "--threads", "1", "--set", SLOWER], check=True)
        _ref.append(ref)
    return _ref[0]


@pytest.mark.parametrize("where", ["engine", "callback"])
def test_sigint_checkpoint_and_bitwise_restart(tmp_path, where):
    ref = reference(tmp_path)
    out = tmp_path / "py"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(CASE), str(out), SLOWER, where],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert child.stdout.readline().strip() == "READY"
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=120)
    assert "COMPLETED" not in stdout, "the run ended before the signal"
    assert child.returncode != 0
    assert "granum.Interrupted" in stderr and "KeyboardInterrupt" not in stdout
    words = stdout.split()
    ckpt = Path(words[words.index("CHECKPOINT") + 1])
    assert f"checkpoint {ckpt}" in stderr and "granum restart" in stderr
    assert ckpt.exists() and ckpt.parent == out / "checkpoints"
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "interrupted"
    events = (out / "events.csv").read_text()
    assert "interrupted" in events and "SIGINT" in events
    assert not (out / "particles_final.csv").exists()
    # from Python, into another folder: the same continuation
    again = tmp_path / "py_restarted"
    sim = granum.Simulation.restart(ckpt, out=again, threads=1, progress=False)
    assert sim.step_count == int(words[words.index("STEP") + 1]) and sim.status == "ready"
    assert sim.run() == "completed"
    for name in ("particles_final.csv", "series.csv"):
        assert filecmp.cmp(ref / name, again / name, shallow=False), f"{name} differs after Simulation.restart"
    r = subprocess.run([GRANUM, "restart", str(ckpt), "-q", "--threads", "1"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for name in ("particles_final.csv", "series.csv"):
        assert filecmp.cmp(ref / name, out / name, shallow=False), f"{name} differs after interrupt and restart"
