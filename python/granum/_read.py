"""granum.read(run_dir): a run folder (docs/output.md) as pandas tables with their units."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any, Dict, Optional, Union

import pandas as pd  # type: ignore[import]

_UNIT = re.compile(r"^(?P<name>.*\S)\s*\[(?P<unit>[^\]]*)\]$")
# particles_final.csv writes its units in docs/output.md, not in its header
_PARTICLE_UNITS = {"id": "-", "radius": "m", "material": "", "x": "m", "y": "m", "z": "m"}
_PARTICLE_UNITS.update({k: "m/s" for k in ("vx", "vy", "vz")})
_PARTICLE_UNITS.update({k: "rad/s" for k in ("wx", "wy", "wz")})


def read_table(path: Union[str, os.PathLike[str]]) -> pd.DataFrame:
    """One CSV of a run: columns "name [unit]" become "name", their units in df.attrs["units"]."""
    df = pd.read_csv(path)
    units: Dict[str, str] = {}
    names = []
    for c in df.columns:
        m = _UNIT.match(str(c))
        name = m.group("name") if m else str(c)
        names.append(name)
        units[name] = m.group("unit") if m else _PARTICLE_UNITS.get(name, "") if Path(path).name == "particles_final.csv" else ""
    df.columns = names
    df.attrs["units"] = units
    df.attrs["path"] = str(path)
    return df


class Run:
    """A run folder: ``series``, ``events``, ``particles_final`` (None when the run did not end),
    ``tables`` (every CSV of the folder by file stem: oedometer, crush, tracked grains, ...),
    ``info`` (run.json as a dict) and ``status``. Each table's units: ``df.attrs["units"]``."""

    def __init__(self, path: Union[str, os.PathLike[str]]) -> None:
        self.path = Path(path)
        if not (self.path / "series.csv").exists():
            raise FileNotFoundError(f"{self.path}: not a run folder (no series.csv); give the folder `granum run` wrote")
        self.tables: Dict[str, pd.DataFrame] = {
            p.stem: read_table(p) for p in sorted(self.path.glob("*.csv")) if ".tmp" not in p.name
        }
        rj = self.path / "run.json"
        self.info: Dict[str, Any] = json.loads(rj.read_text()) if rj.exists() else {}

    @property
    def series(self) -> pd.DataFrame:
        return self.tables["series"]

    @property
    def events(self) -> Optional[pd.DataFrame]:
        return self.tables.get("events")

    @property
    def particles_final(self) -> Optional[pd.DataFrame]:
        return self.tables.get("particles_final")

    @property
    def status(self) -> str:
        return str(self.info.get("status", "unknown"))

    def __getitem__(self, name: str) -> pd.DataFrame:
        return self.tables[name]

    def __repr__(self) -> str:
        return f"granum.Run({str(self.path)!r}, status={self.status!r}, tables={sorted(self.tables)!r})"

    def _repr_html_(self) -> str:
        from html import escape

        rows = "".join(
            f"<tr><td><code>{escape(k)}.csv</code></td><td>{len(v)}</td><td>{escape(', '.join(v.columns[:8]))}"
            f"{' ...' if len(v.columns) > 8 else ''}</td></tr>"
            for k, v in self.tables.items()
        )
        return (
            f"<b>granum run</b> <code>{escape(str(self.path))}</code>: {escape(self.status)}"
            f"<table><tr><th>file</th><th>rows</th><th>columns</th></tr>{rows}</table>"
        )


def read(run_dir: Union[str, os.PathLike[str]]) -> Run:
    """The run folder ``run_dir`` as pandas tables with their units, and run.json."""
    return Run(run_dir)
