"""granum.sweep: a parameter grid of one case on N worker processes, resumable, one row per run.

Each point of the grid is a set of ``--set`` overrides; its run goes to OUT/NAME (NAME from the
point's index and values) and ends with OUT/NAME/sweep.json (the point, the status, the error).
A sweep called again skips the points whose sweep.json holds the same overrides, so an
interrupted sweep resumes where it stopped. Workers are started with the forkserver method:
a fork of a process that has run OpenMP can hang in the child.
"""

from __future__ import annotations

import itertools
import json
import multiprocessing as mp
import os
import re
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
import collections.abc as _abc
from typing import Any, Callable, Dict, List, Optional, Union

import pandas as pd  # type: ignore[import]

from . import _core

Grid = Union[_abc.Mapping[str, _abc.Sequence[Any]], _abc.Sequence[_abc.Mapping[str, Any]]]


def grid_points(grid: Grid) -> List[Dict[str, Any]]:
    """{key: [values]} -> the Cartesian product as dicts (the first key varies slowest); a list of
    dicts is taken as the points themselves."""
    if isinstance(grid, _abc.Mapping):
        keys = list(grid)
        for k in keys:
            if isinstance(grid[k], (str, bytes)) or not isinstance(grid[k], _abc.Sequence):
                raise TypeError(f"grid[{k!r}]: expected a list of values")
        return [dict(zip(keys, vals)) for vals in itertools.product(*(grid[k] for k in keys))]
    return [dict(p) for p in grid]


def _name(k: int, point: _abc.Mapping[str, Any]) -> str:
    words = [f"{key.split('.')[-1]}={_core.toml_value(v)}" for key, v in point.items()]
    stem = re.sub(r"[^A-Za-z0-9=._-]+", "_", "_".join(words))[:80]
    return f"run{k:04d}_{stem}" if stem else f"run{k:04d}"


def _write_json(path: Path, d: Dict[str, Any]) -> None:
    tmp = path.with_name(path.name + f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(d, indent=2) + "\n")
    os.replace(tmp, path)


def _run_one(text: str, path: str, sets: List[str], out: str, threads: int, record: Dict[str, Any]) -> Dict[str, Any]:
    """One point, in a worker: parse, run, and record the outcome in OUT/sweep.json."""
    from . import Case, Simulation
    from ._errors import BlowUpError, InputError

    t0 = time.perf_counter()
    os.makedirs(out, exist_ok=True)
    try:
        sim = Simulation(Case(_core.Case.parse(text, path, sets)), out=out, threads=threads, progress=False)
        record["status"] = sim.run()
        record["message"] = sim._core.missed()
        record["time"], record["steps"] = sim.time, sim.step_count
    except InputError as e:
        record.update(status="failed", message=f"input error: {e}")
    except BlowUpError as e:
        record.update(status="failed", message=f"blow-up: {e}")
    except Exception as e:  # recorded, so that one bad point does not end the sweep
        record.update(status="failed", message=f"{type(e).__name__}: {e}")
    record["wall_seconds"] = time.perf_counter() - t0
    _write_json(Path(out) / "sweep.json", record)
    return record


def sweep(
    case: Any,
    grid: Grid,
    workers: int = 1,
    out: Union[str, os.PathLike[str]] = "runs/sweep",
    threads: int = 1,
    retry_failed: bool = False,
    measure: Optional[Callable[[Any], _abc.Mapping[str, Any]]] = None,
) -> pd.DataFrame:
    """Runs ``case`` (a granum.Case) at every point of ``grid`` ({"material.glass.friction": [0.3, 0.5]}, or a list
    of override dicts) on ``workers`` processes of ``threads`` OpenMP threads each; returns one row
    per point: the point's values, ``run`` (its folder), ``status`` (completed, incomplete or
    failed), ``message``, ``time`` [s], ``steps``, ``wall_seconds``, ``redone`` (False when an
    earlier call had finished it), and the columns ``measure(granum.read(run))`` gives for a run
    that did not fail. Also written to OUT/sweep.csv."""
    from ._read import read

    points = grid_points(grid)
    if workers < 1:
        raise ValueError(f"workers = {workers}: expected an integer >= 1")
    root = Path(out)
    root.mkdir(parents=True, exist_ok=True)
    from . import _set_strings

    records: List[Dict[str, Any]] = []
    todo = []
    for k, point in enumerate(points):
        sets = case.overrides + _set_strings(point)
        run_dir = root / _name(k, point)
        record: Dict[str, Any] = {"index": k, **point, "run": str(run_dir), "overrides": sets}
        done = run_dir / "sweep.json"
        if done.exists():
            old = json.loads(done.read_text())
            if old.get("overrides") == sets and (retry_failed is False or old.get("status") != "failed"):
                old["redone"] = False
                records.append(old)
                continue
        record["redone"] = True
        records.append(record)
        todo.append((case.text, case.path, sets, str(run_dir), threads, record))
    if todo:
        ctx = mp.get_context("forkserver")
        with ProcessPoolExecutor(max_workers=min(workers, len(todo)), mp_context=ctx) as pool:
            futures = [pool.submit(_run_one, *args) for args in todo]
            results = [f.result() for f in futures]
        by_index = {r["index"]: r for r in results}
        records = [by_index.get(r["index"], r) for r in records]
    rows = []
    for r in records:
        row = {k: v for k, v in r.items() if k != "overrides"}
        if measure is not None and r.get("status") != "failed":
            row.update(measure(read(r["run"])))
        rows.append(row)
    df = pd.DataFrame(rows).set_index("index")
    df.to_csv(root / "sweep.csv")
    return df
