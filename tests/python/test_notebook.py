"""examples/python/oedometer.ipynb executes (nbclient, python3-nbclient and python3-ipykernel),
its run completes, and its cells show what they promise: the case's HTML summary, the progress
line and the run folder's table."""

import json
import os
from pathlib import Path

import pytest

import granum

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

SRC = Path(os.environ["GRANUM_SOURCE_DIR"])
NB = SRC / "examples" / "python" / "oedometer.ipynb"


def test_notebook_runs(tmp_path, monkeypatch):
    monkeypatch.setenv("GRANUM_EXAMPLE_DIR", str(NB.parent))
    monkeypatch.setenv("GRANUM_NOTEBOOK_OUT", str(tmp_path / "run"))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    # the kernel runs in tmp_path: the package's folder as an absolute path
    monkeypatch.setenv("PYTHONPATH", os.path.dirname(os.path.dirname(os.path.abspath(granum.__file__))))
    nb = nbformat.read(NB, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    assert json.loads((tmp_path / "run" / "run.json").read_text())["status"] == "completed"
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    html = [o["data"]["text/html"] for o in outputs if "data" in o and "text/html" in o["data"]]
    assert any("granum case" in h for h in html) and any("granum run" in h for h in html)
    text = "".join(o.get("text", "") for o in outputs)
    assert "grains after leveling" in text and "oedometer" in text
    assert any("steps/s" in str(o.get("data", {}).get("text/plain", "")) for o in outputs) or "steps/s" in text
