"""granum from Python: the same cases, runs and results as the command line (docs/python.md).

    import granum
    case = granum.Case.load("examples/chung-ooi/glass-glass.toml", overrides={"simulation.dt": 1e-7})
    print(case.check())
    sim = granum.Simulation(case, out="runs/py")
    sim.run()
    p = sim.particles()          # dict of read-only numpy arrays, in id order, SI units

A case goes through the program's own parser (TOML, ``--set`` and dicts meet the same checks and
messages), a run through the program's own runner (series.csv and particles_final.csv equal those
of ``granum run`` byte for byte), and a checkpoint written from Python continues with
``granum restart``.
"""

from __future__ import annotations

import math
import os
import sys
import tomllib
from typing import TYPE_CHECKING, Any, cast, Callable, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

if TYPE_CHECKING:
    import pandas as pd  # type: ignore[import]

from . import _core
from ._errors import BlowUpError, FileFormatError, InputError
from ._read import Run, read, read_table
from ._sweep import grid_points, sweep
from .case_types import CaseDict

dict_to_toml = _core.dict_to_toml

__all__ = [
    "Case",
    "CaseDict",
    "Simulation",
    "Interrupted",
    "ParticleView",
    "InputError",
    "BlowUpError",
    "FileFormatError",
    "STOP",
    "read",
    "read_table",
    "Run",
    "sweep",
    "calibrate",
    "keys",
    "dict_to_toml",
    "grid_points",
    "__version__",
]

__version__: str = _core.version

Overrides = Union[Mapping[str, Any], Sequence[str], None]


class _Stop:
    """Return it from a callback to pause the run: run() and step() return "paused"."""

    def __repr__(self) -> str:
        return "granum.STOP"


STOP = _Stop()


def _set_strings(overrides: Overrides) -> List[str]:
    """{"simulation.dt": 1e-7} or ["simulation.dt=1e-7"] -> the --set strings of the CLI."""
    if overrides is None:
        return []
    if isinstance(overrides, Mapping):
        return [f"{k}={_core.toml_value(v)}" for k, v in overrides.items()]
    if isinstance(overrides, str):
        raise TypeError("overrides: expected a dict {key: value} or a list of 'key=value' strings, not one string")
    return [str(s) for s in overrides]


class Case:
    """A parsed, validated case: what ``granum run CASE --set ...`` would run."""

    def __init__(self, core: _core.Case) -> None:
        self._core = core

    @classmethod
    def load(cls, path: Union[str, os.PathLike[str]], overrides: Overrides = None) -> "Case":
        """Reads a case file; ``overrides`` are ``--set`` values: {"simulation.dt": 1e-7}."""
        return cls(_core.Case.load(os.fspath(path), _set_strings(overrides)))

    @classmethod
    def from_toml(cls, text: str, path: str = "case.toml", overrides: Overrides = None) -> "Case":
        """A case from TOML text; ``path`` names it in messages and anchors its relative files."""
        return cls(_core.Case.parse(text, path, _set_strings(overrides)))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], path: str = "case.toml", overrides: Overrides = None) -> "Case":
        """A case from a dict of the case file's tables (``[[stage]]`` as a list of dicts).

        The dict becomes TOML text (``Case.to_toml`` shows it) read by the same parser as a file,
        so a wrong key gives the same InputError, key and message; its line is that text's."""
        return cls.from_toml(_core.dict_to_toml(dict(d)), path, overrides)

    def with_overrides(self, overrides: Overrides) -> "Case":
        """This case with more ``--set`` values (the text stays; the overrides add up)."""
        return Case(_core.Case.parse(self._core.text, self._core.path, self.overrides + _set_strings(overrides)))

    @property
    def path(self) -> str:
        return self._core.path

    @property
    def name(self) -> str:
        return self._core.name

    @property
    def text(self) -> str:
        """The case text as read (overrides not applied): what checkpoints keep."""
        return self._core.text

    @property
    def overrides(self) -> List[str]:
        return list(self._core.overrides)

    @property
    def stages(self) -> List[str]:
        return list(self._core.stages)

    def check(self) -> str:
        """The report of ``granum check``: grains, pair values, time step, stages, the estimate."""
        return self._core.check()

    def to_toml(self) -> str:
        """The case as TOML with its overrides applied."""
        return self._core.to_toml()

    def to_dict(self) -> CaseDict:
        """The case as a dict (from to_toml): ``Case.from_dict(case.to_dict())`` is the same case.
        Its type, CaseDict (granum.case_types), is generated from the key tables."""
        return cast(CaseDict, tomllib.loads(self.to_toml()))

    def __repr__(self) -> str:
        return f"granum.Case({self.path!r}, stages={self.stages!r}, overrides={self.overrides!r})"

    def _repr_html_(self) -> str:
        from html import escape

        rows = "".join(f"<li>{escape(s)}</li>" for s in self.stages)
        ov = "".join(f"<li><code>--set {escape(s)}</code></li>" for s in self.overrides) or "<li>none</li>"
        return f"<b>granum case</b> <code>{escape(self.path)}</code><br>stages:<ol>{rows}</ol>overrides:<ul>{ov}</ul>"


def keys(section: Optional[str] = None) -> "pd.DataFrame":
    """The case-file keys, declared once in the engine's key tables (the tables docs/case-file.md
    and ``granum keys`` print, which the parser reads with): one row per key with its section,
    table title, type, unit, allowed range, default and meaning; ``section`` selects a section or a
    group ("simulation", "wall", ...)."""
    import pandas as pd

    rows = []
    names = []
    for t in _core.key_tables():
        names.append(t["section"])
        if section is not None and section not in (t["section"], t["group"]):
            continue
        for k in t["keys"]:
            rows.append({"section": t["section"], "table": t["title"], **k})
    if section is not None and not rows:
        raise ValueError(f"keys({section!r}): no key table for this section; tables: {', '.join(names)}")
    return pd.DataFrame(rows)


class Interrupted(KeyboardInterrupt):
    """Ctrl-C (or Jupyter's interrupt) during a run: the run wrote ``checkpoint`` and run.json says
    "interrupted"; ``granum restart CHECKPOINT`` continues it bitwise."""

    def __init__(self, message: str, checkpoint: str) -> None:
        super().__init__(message)
        self.checkpoint = checkpoint


ProgressSink = Callable[[Dict[str, Any]], None]


def _terminal_progress() -> Optional[ProgressSink]:
    """One live line: on a notebook's output (IPython display) or a terminal's stderr."""
    try:
        from IPython import get_ipython  # type: ignore[import]

        shell = get_ipython()
    except ImportError:
        shell = None
    if shell is not None and getattr(shell, "kernel", None) is not None:
        from IPython.display import display  # type: ignore[import]

        handle = display("", display_id=True)

        def notebook(p: Dict[str, Any]) -> None:
            handle.update(_progress_line(p))

        return notebook
    if sys.stderr.isatty():

        def terminal(p: Dict[str, Any]) -> None:
            sys.stderr.write("\r" + _progress_line(p)[:110].ljust(110))
            sys.stderr.flush()

        return terminal
    return None


def _progress_line(p: Dict[str, Any]) -> str:
    pct = f"{100 * min(1.0, p['fraction']):5.1f}%" if p["fraction"] >= 0 else "   .."
    eta = p["eta_seconds"]
    eta_text = f"{eta:.0f} s" if eta >= 0 else "?"
    q = f", {p['quantity']}" if p["quantity"] else ""
    return (
        f"[{p['stage']} {pct}] t = {p['time']:.6g} s, step {p['step']}, "
        f"{p['steps_per_second']:.3g} steps/s, ETA {eta_text}{q}"
    )


StepCallback = Callable[["Simulation"], Any]
SeriesColumn = Callable[["Simulation"], float]
StageCallback = Callable[["Simulation", str], Any]
OutputCallback = Callable[["Simulation", str, str], Any]


class Simulation:
    """A run of a case, through the same Runner as ``granum run``: the same files in ``out``.

    ``out``: the run folder (default: the case's [output] dir, else runs/CASE_NAME).
    ``threads``: OpenMP threads (0: the case's [simulation] threads, else OpenMP's default).
    ``progress``: True (a live line in a notebook or terminal), False, or a callable given a dict
    (stage, fraction, time, step, steps_per_second, eta_seconds, quantity); default: True when
    interactive. ``poll_every``: steps between two visits of Python (Ctrl-C, progress) while the
    engine runs without the GIL. ``series``: extra series.csv columns computed in Python,
    {"name [unit]": fn(sim) -> float}, after the engine's, at every series row.
    """

    def __init__(
        self,
        case: Case,
        out: Union[str, os.PathLike[str], None] = None,
        threads: int = 0,
        progress: Union[bool, ProgressSink, None] = None,
        poll_every: int = 100,
        series: Optional[Mapping[str, SeriesColumn]] = None,
    ) -> None:
        if not isinstance(case, Case):
            raise TypeError(f"case: expected a granum.Case, got {type(case).__name__}")
        names, row = self._series(series)
        core = _core.Runner(case._core, "" if out is None else os.fspath(out), int(threads), int(poll_every), names, row)
        self._setup(case, core, progress)

    def _series(self, series: Optional[Mapping[str, SeriesColumn]]) -> tuple[List[str], Any]:
        """The Python series.csv columns: their headers and the callable of one row's values."""
        if not series:
            return [], None
        names = [str(k) for k in series]
        for n in names:
            if not n or any(ch in n for ch in ',"\n\r'):
                raise ValueError(f"series column {n!r}: expected a name without commas, quotes or newlines, e.g. 'h [m]'")
        fns = list(series.values())
        for n, fn in zip(names, fns):
            if not callable(fn):
                raise TypeError(f"series column {n!r}: expected a callable fn(sim) -> float")
        return names, lambda: [float(fn(self)) for fn in fns]

    @classmethod
    def restart(
        cls,
        checkpoint: Union[str, os.PathLike[str]],
        out: Union[str, os.PathLike[str], None] = None,
        threads: int = 0,
        progress: Union[bool, ProgressSink, None] = None,
        poll_every: int = 100,
        accept_changed: bool = False,
        series: Optional[Mapping[str, SeriesColumn]] = None,
        overrides: Overrides = None,
    ) -> "Simulation":
        """Continues a run from a checkpoint (or the newest in a run folder), as ``granum restart``
        does: the case text and overrides stored in it, the folder's outputs up to its step, bitwise
        the run it continues. ``out``: another folder (default: the checkpoint's run folder);
        ``series``: the Python series columns of the run, the same as it began with;
        ``overrides``: ``granum restart --set``, the case changed from here on (a raised target,
        more load steps): the run goes on from the first stage the change touches."""
        self = cls.__new__(cls)
        names, row = self._series(series)
        core = _core.Runner.restart(
            os.fspath(checkpoint), "" if out is None else os.fspath(out), int(threads), int(poll_every),
            bool(accept_changed), _set_strings(overrides), names, row,
        )
        self._setup(Case(core.case()), core, progress)
        self._started = True  # its stage began before the checkpoint
        return self

    def _setup(self, case: Case, core: _core.Runner, progress: Union[bool, ProgressSink, None]) -> None:
        self.case = case
        self._core = core
        if progress is None:
            progress = sys.stderr.isatty() or "ipykernel" in sys.modules
        self._progress: Optional[ProgressSink]
        if progress is True:
            self._progress = _terminal_progress()
        elif progress is False:
            self._progress = None
        else:
            self._progress = progress
        self._on_step: List[tuple[int, StepCallback]] = []
        self._on_time: List[List[Any]] = []  # [every, fn, next time]
        self._on_stage_start: List[StageCallback] = []
        self._on_stage_end: List[StageCallback] = []
        self._on_output: List[OutputCallback] = []
        self._on_checkpoint: List[OutputCallback] = []
        self._started = False
        self._advancing = False
        self.status = "ready"

    # ---- callbacks ------------------------------------------------------------------------

    def on_step(self, fn: StepCallback, every: int = 1) -> StepCallback:
        """Calls fn(sim) after every ``every``-th step (step counts as in series.csv); fn returning
        granum.STOP pauses the run."""
        if every < 1:
            raise ValueError(f"every = {every}: expected an integer >= 1")
        self._on_step.append((int(every), fn))
        return fn

    def on_time(self, fn: StepCallback, every: float) -> StepCallback:
        """Calls fn(sim) at the first step at or past every multiple of ``every`` [s] of simulated
        time (within half a step); fn returning granum.STOP pauses the run."""
        if not every > 0:
            raise ValueError(f"every = {every}: expected a time > 0 [s]")
        self._on_time.append([float(every), fn, (math.floor(self.time / every + 1e-9) + 1) * every])
        return fn

    def on_stage_start(self, fn: StageCallback) -> StageCallback:
        """Calls fn(sim, stage_name) when a stage begins (the first: before the first step)."""
        self._on_stage_start.append(fn)
        return fn

    def on_stage_end(self, fn: StageCallback) -> StageCallback:
        """Calls fn(sim, stage_name) when a stage has ended."""
        self._on_stage_end.append(fn)
        return fn

    def on_output(self, fn: OutputCallback) -> OutputCallback:
        """Calls fn(sim, kind, path) after each output the run writes: a series.csv row (kind
        "series", path the file) or a ParaView frame ("vtk", the folder). It runs inside the
        engine's stepping, between two steps: it may read the simulation (particles(), time, ...)
        but not step it; its return value is ignored, and an exception it raises pauses the run
        and is raised by run() or step()."""
        self._on_output.append(fn)
        return fn

    def on_checkpoint(self, fn: OutputCallback) -> OutputCallback:
        """Calls fn(sim, "checkpoint", path) after each checkpoint the run writes (periodic ones,
        checkpoint(), the one of a stop, final.ckpt), as on_output does."""
        self._on_checkpoint.append(fn)
        return fn

    def _output(self, kind: str, path: str) -> None:
        for fn in self._on_checkpoint if kind == "checkpoint" else self._on_output:
            fn(self, kind, path)

    # ---- running --------------------------------------------------------------------------

    def run(self, until_stage: Optional[str] = None) -> str:
        """Runs to the end (or until the stage ``until_stage`` has ended); returns the status:
        "completed", "incomplete" (a lab test missed its target) or "paused" (until_stage, or a
        callback returned STOP). Raises Interrupted (a KeyboardInterrupt) on Ctrl-C, after the
        checkpoint, and BlowUpError on a blow-up."""
        k: Optional[int] = None
        if until_stage is not None:
            if until_stage not in self.case.stages:
                raise ValueError(f"until_stage = {until_stage!r}: no such stage; stages: {', '.join(self.case.stages)}")
            k = self.case.stages.index(until_stage)
        return self._advance(None, k)

    def step(self, n: int = 1) -> str:
        """Runs n steps (fewer when the run ends first); returns the status as run() does."""
        if n < 1:
            raise ValueError(f"n = {n}: expected an integer >= 1")
        return self._advance(int(n), None)

    def _advance(self, steps: Optional[int], until_stage: Optional[int]) -> str:
        if self._core.done:
            raise RuntimeError(f"the run has ended ({self.status}); start a new Simulation")
        if self._advancing:
            raise RuntimeError("run() and step() cannot be called from the run's own callbacks; return granum.STOP")
        self._advancing = True
        try:
            return self._loop(steps, until_stage)
        except Interrupted:
            raise
        except BlowUpError:
            self.status = "blow_up"
            raise
        except InputError:
            self.status = "input_error"
            raise
        except KeyboardInterrupt as e:
            # Ctrl-C while Python ran (a callback, between two stretches of steps): the same stop
            if not self._core.interrupt():
                raise
            raise self._interrupted() from e
        finally:
            self._advancing = False

    def _interrupted(self) -> "Interrupted":
        self.status = "interrupted"
        ck = self.last_checkpoint
        return Interrupted(f"granum: interrupted; checkpoint {ck}; continue with: granum restart {ck}", ck)

    def _loop(self, steps: Optional[int], until_stage: Optional[int]) -> str:
        if not self._started:
            self._started = True
            if self._stage_calls(self._on_stage_start, self.stage_name):
                return self._paused()
        end = None if steps is None else self.step_count + steps
        stage_change = bool(self._on_stage_start or self._on_stage_end)
        message = _print_message
        while True:
            chunk = None if end is None else end - self.step_count
            for every, _ in self._on_step:
                due = every - self.step_count % every
                chunk = due if chunk is None else min(chunk, due)
            for _, _, t_next in self._on_time:  # steps to the first step within dt/2 of t_next
                due = max(1, math.ceil((t_next - self.time) / self.dt - 0.5))
                chunk = due if chunk is None else min(chunk, due)
            stage0 = self.stage
            output = self._output if (self._on_output or self._on_checkpoint) else None
            res = self._core.advance(chunk, until_stage, stage_change, self._progress, message, output)
            if res == "interrupted":
                raise self._interrupted()
            stop = False
            if self.stage != stage0:
                names = self.case.stages
                stop |= self._stage_calls(self._on_stage_end, names[stage0])
                if self.stage < len(names):
                    stop |= self._stage_calls(self._on_stage_start, names[self.stage])
            for every, fn in self._on_step:
                if self.step_count % every == 0 and fn(self) is STOP:
                    stop = True
            for entry in self._on_time:
                if self.time >= entry[2] - 0.5 * self.dt:
                    while entry[2] <= self.time + 0.5 * self.dt:
                        entry[2] += entry[0]
                    if entry[1](self) is STOP:
                        stop = True
            if res != "paused":
                self.status = res
                return res
            if stop or (end is not None and self.step_count >= end):
                return self._paused()
            if until_stage is not None and self.stage > until_stage:
                return self._paused()

    def _paused(self) -> str:
        self.status = "paused"
        return "paused"

    def _stage_calls(self, fns: List[StageCallback], name: str) -> bool:
        return any([fn(self, name) is STOP for fn in fns])

    # ---- state ----------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self._core.time

    @property
    def step_count(self) -> int:
        return self._core.step

    @property
    def dt(self) -> float:
        """Time step [s]."""
        return self._core.dt

    @property
    def stage(self) -> int:
        """Index of the current stage (len(case.stages) when all have run)."""
        return self._core.stage

    @property
    def stage_name(self) -> str:
        k = self.stage
        return self.case.stages[k] if k < len(self.case.stages) else ""

    @property
    def out(self) -> str:
        """The run folder (absolute)."""
        return self._core.out

    @property
    def last_checkpoint(self) -> str:
        return self._core.last_checkpoint

    def summary(self) -> str:
        """The lab tests' summary lines, as ``granum run`` ends with."""
        return self._core.summary()

    def particles(self) -> Dict[str, np.ndarray]:
        """The grains: id, radius [m], mass [kg], material (index into material_names), x [m],
        v [m/s], omega [rad/s], force [N], torque [N m], contacts; copies in id order, read-only."""
        return _read_only(self._core.particles())

    def walls(self) -> Dict[str, Any]:
        """The walls in the engine's order (a box as its faces): name, point [m], normal, velocity
        [m/s], displacement [m], force [N] and torque [N m] of the grains on it, contacts."""
        return _read_only(self._core.walls())

    def view(self) -> "ParticleView":
        """Zero-copy, read-only arrays over the engine's memory (id, radius, mass, x, v, omega,
        force, torque), in the store's slot order, not id order (``view["id"]`` maps them). While
        any of them is alive, run() and step() refuse (RuntimeError): the engine moves and
        reorders that memory. Use it as ``with sim.view() as v: ...``, or ``del`` the arrays."""
        return ParticleView(self._core.view(), self._core)

    @property
    def views_alive(self) -> int:
        """How many view() results still hold arrays over the engine's memory."""
        return self._core.views_alive

    def contacts(self) -> Dict[str, np.ndarray]:
        """The touching grain pairs of the last step, by (id_i, id_j), id_i < id_j: overlap [m],
        force [N] on grain id_i (n x 3); copies, read-only."""
        return _read_only(self._core.contacts())

    def wall_contacts(self) -> Dict[str, np.ndarray]:
        """The touching (grain, wall) pairs of the last step, by (wall, id): id, wall (index into
        walls()), overlap [m], force [N] on the grain, point [m] of contact; copies, read-only."""
        return _read_only(self._core.wall_contacts())

    def set_positions(self, ids: Sequence[int], x: Any) -> None:
        """Moves the grains ``ids`` to ``x`` [m] (one row [x, y, z] per id), between steps. The
        neighbour list is marked stale and rebuilt at the next step; that step's first half kick
        still uses the forces of the old positions. Every id and value is checked first."""
        self._core.set_vectors("positions", np.asarray(ids, dtype=np.int64), np.asarray(x, dtype=float))

    def set_velocities(self, ids: Sequence[int], v: Any) -> None:
        """Sets the velocities [m/s] of the grains ``ids`` (one row per id), between steps."""
        self._core.set_vectors("velocities", np.asarray(ids, dtype=np.int64), np.asarray(v, dtype=float))

    def set_angular_velocities(self, ids: Sequence[int], omega: Any) -> None:
        """Sets the angular velocities [rad/s] (global frame) of the grains ``ids``, between steps."""
        self._core.set_vectors("angular_velocities", np.asarray(ids, dtype=np.int64), np.asarray(omega, dtype=float))

    def checkpoint(self) -> str:
        """Writes a checkpoint now (checkpoints/step_N.ckpt in the run folder, kept like the
        periodic ones) and returns its path; ``granum restart`` or Simulation.restart of it
        continues the run as from a periodic one."""
        path = str(self._core.checkpoint())
        self._output("checkpoint", path)  # outside the stepping: the engine's hook is not set
        return path

    def read(self) -> Run:
        """The run folder as tables (granum.read)."""
        return read(self.out)

    @property
    def material_names(self) -> List[str]:
        return list(self._core.material_names())

    def __repr__(self) -> str:
        return (
            f"granum.Simulation({self.case.path!r}, out={self.out!r}, status={self.status!r}, "
            f"t={self.time:.6g} s, step={self.step_count}, stage={self.stage_name!r})"
        )

    def _repr_html_(self) -> str:
        from html import escape

        return (
            f"<b>granum simulation</b> of <code>{escape(self.case.path)}</code>: {escape(self.status)}, "
            f"t = {self.time:.6g} s, step {self.step_count}, stage {escape(self.stage_name) or '(done)'}, "
            f"out <code>{escape(self.out)}</code>"
        )


class ParticleView(Dict[str, np.ndarray]):
    """The result of Simulation.view(): a dict of read-only arrays over the engine's memory; leaving
    its ``with`` block empties it (arrays taken out of it stay alive, and still block the run)."""

    def __init__(self, arrays: Dict[str, np.ndarray], core: Any) -> None:
        super().__init__(arrays)

    def __enter__(self) -> "ParticleView":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.clear()


def _print_message(m: str) -> None:
    print(f"granum: {m}", file=sys.stderr)


def _read_only(d: Dict[str, Any]) -> Dict[str, Any]:
    for v in d.values():
        if isinstance(v, np.ndarray):
            v.flags.writeable = False
    return d


def _program() -> str:
    """The granum program: GRANUM_PROGRAM, else the one built beside this package
    (build/release/apps/granum/granum for build/release/python/granum), else granum on PATH."""
    env = os.environ.get("GRANUM_PROGRAM")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    built = os.path.join(here, "..", "..", "apps", "granum", "granum")
    if os.path.isfile(built) and os.access(built, os.X_OK):
        return os.path.normpath(built)
    import shutil

    found = shutil.which("granum")
    if not found:
        raise FileNotFoundError("the granum program was not found: set GRANUM_PROGRAM to its path")
    return found


def calibrate(
    calibration: Union[str, os.PathLike[str]],
    out: Union[str, os.PathLike[str]],
    workers: int = 1,
    resume: bool = False,
    quiet: bool = True,
) -> Dict[str, Any]:
    """Runs ``granum calibrate CALIBRATION --out OUT`` (docs/calibration.md): the evaluations are
    runs of the program, ``workers`` at once, resumable with ``resume=True``. Returns
    calibration.json as a dict (``best["parameters"]`` the fitted values), with ``table``: every
    evaluation (evaluations.csv) as a pandas DataFrame, and ``exit_code`` (0, or 5 when no
    evaluation succeeded).
    A calibration file or case that does not check raises InputError with the program's message;
    an interrupted calibration raises Interrupted (continue with resume=True)."""
    import json
    import subprocess

    import pandas as pd

    cmd = [_program(), "calibrate", os.fspath(calibration), "--out", os.fspath(out), "--workers", str(int(workers))]
    if resume:
        cmd.append("--resume")
    if quiet:
        cmd.append("-q")
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode == 2:
        err = p.stderr.strip()
        at = err.find("granum: error: ")
        raise InputError(err[at + len("granum: error: "):] if at >= 0 else err)
    if p.returncode == 4:
        raise Interrupted(p.stderr.strip(), "")
    if p.returncode not in (0, 5):
        raise RuntimeError(f"granum calibrate exited {p.returncode}: {p.stderr.strip()}")
    with open(os.path.join(os.fspath(out), "calibration.json")) as f:
        result: Dict[str, Any] = json.load(f)
    result["table"] = pd.read_csv(os.path.join(os.fspath(out), "evaluations.csv"))
    result["exit_code"] = p.returncode
    return result
