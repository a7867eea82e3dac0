"""granum.CaseDict, the type stubs of a case as a dict (issue 14, item 1): generated from the key
tables the parser reads with, and checked against them and against the parser.

- python/granum/case_types.py is what scripts/gen-case-types writes from the built tables today;
- CaseDict has exactly the top-level tables the parser accepts (its own error lists them);
- every case file under examples/ fits the TypedDicts, key by key and type by type, and a typo or
  a wrong type does not (the checker below can fail);
- mypy accepts a case written as a CaseDict and names the key of a typo and of a wrong type.
"""

import collections.abc
import importlib.machinery
import importlib.util
import os
import re
import subprocess
import sys
import tomllib
import typing
from pathlib import Path

import pytest

import granum
from granum import _core
from granum.case_types import CaseDict

SRC = Path(os.environ["GRANUM_SOURCE_DIR"])
TINY = SRC / "tests" / "program" / "cases" / "tiny.toml"


def generator():
    path = SRC / "scripts" / "gen-case-types"
    loader = importlib.machinery.SourceFileLoader("gen_case_types", str(path))
    spec = importlib.util.spec_from_loader("gen_case_types", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def test_generated_file_matches_key_tables():
    text = generator().generate(_core.key_tables())
    committed = (SRC / "python" / "granum" / "case_types.py").read_text()
    assert committed == text, "python/granum/case_types.py is stale: run scripts/gen-case-types"


def test_generator_rejects_an_unplaced_table():
    tables = _core.key_tables() + [
        {"section": "wall_hinge", "title": "hinge = { ... }", "group": "wall", "keys": []}
    ]
    with pytest.raises(SystemExit, match="wall_hinge"):
        generator().generate(tables)


def test_top_level_tables_are_the_parsers():
    with pytest.raises(granum.InputError) as e:
        granum.Case.load(TINY, ["no_such_table=1"]).check()
    m = re.search(r"valid keys here: ([a-z_, ]*)", e.value.message)
    assert m, e.value.message
    assert set(m.group(1).split(", ")) == set(CaseDict.__annotations__)


def conforms(value, ty, where="case"):
    """The reasons a TOML value does not fit the type (empty: it fits)."""
    origin = typing.get_origin(ty)
    args = typing.get_args(ty)
    if origin in (typing.Required, typing.NotRequired):
        return conforms(value, args[0], where)
    if typing.is_typeddict(ty):
        if not isinstance(value, dict):
            return [f"{where}: a table expected, got {type(value).__name__}"]
        hints = typing.get_type_hints(ty, include_extras=True)
        errs = []
        for k, v in value.items():
            if k not in hints:
                errs.append(f"{where}: key '{k}' is not in {ty.__name__}")
            else:
                errs += conforms(v, hints[k], f"{where}.{k}")
        for k in ty.__required_keys__:
            if k not in value:
                errs.append(f"{where}: required key '{k}' missing")
        return errs
    if origin in (list, collections.abc.Sequence):
        if not isinstance(value, list):
            return [f"{where}: a list expected, got {type(value).__name__}"]
        return [e for i, v in enumerate(value) for e in conforms(v, args[0], f"{where}[{i}]")]
    if origin is collections.abc.Mapping:
        if not isinstance(value, dict):
            return [f"{where}: a table expected"]
        return [e for k, v in value.items() for e in conforms(v, args[1], f"{where}.{k}")]
    if ty is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    elif ty is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    else:
        ok = isinstance(value, ty)
    return [] if ok else [f"{where}: {ty.__name__} expected, got {value!r}"]


def example_cases():
    out = []
    for p in sorted((SRC / "examples").rglob("*.toml")):
        d = tomllib.loads(p.read_text())
        if "calibration" in d or "parameter" in d:  # a calibration file, not a case
            continue
        out.append(p)
    return out


@pytest.mark.parametrize("path", example_cases(), ids=lambda p: str(p.relative_to(SRC / "examples")))
def test_every_example_fits_case_dict(path):
    d = tomllib.loads(path.read_text())
    assert conforms(d, CaseDict) == []


def test_checker_finds_a_typo_and_a_wrong_type():
    d = tomllib.loads(TINY.read_text())
    assert conforms(d, CaseDict) == []
    d["simulation"]["dtt"] = 1e-6
    d["material"][0]["friction"] = "0.5"
    errs = conforms(d, CaseDict)
    assert any("'dtt'" in e for e in errs), errs
    assert any("material[0].friction" in e for e in errs), errs


def test_mypy_checks_a_case_dict(tmp_path):
    good = tmp_path / "good.py"
    good.write_text(
        "import granum\n"
        "case: granum.CaseDict = {\n"
        "    'simulation': {'dt': 1e-6, 'gravity': [0, 0, -9.81]},\n"
        "    'contact': {'preset': 'hertz_mindlin'},\n"
        "    'material': [{'name': 'm', 'density': 2500, 'youngs_modulus': 1e7, 'poisson_ratio': 0.3,\n"
        "                  'restitution': 0.5, 'friction': 0.5}],\n"
        "    'wall': [{'name': 'floor', 'type': 'plane', 'point': [0, 0, 0], 'normal': [0, 0, 1],\n"
        "              'servo': {'pressure': 1e3, 'area': 1e-4, 'max_speed': 0.1}}],\n"
        "    'stage': [{'name': 'settle', 'time': 0.01, 'walls': {'floor': {'fixed': True}}}],\n"
        "}\n"
        "granum.Case.from_dict(case)\n"
    )
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import granum\n"
        "case: granum.CaseDict = {\n"
        "    'simulation': {'dtt': 1e-6},\n"
        "    'contact': {'preset': 'hertz_mindlin'},\n"
        "    'material': [{'name': 'm', 'restitution': 0.5, 'friction': '0.5'}],\n"
        "}\n"
    )
    env = dict(os.environ, MYPY_CACHE_DIR=str(tmp_path / "cache"))
    run = lambda f: subprocess.run(  # noqa: E731
        [sys.executable, "-m", "mypy", "--strict", "--no-error-summary", str(f)],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    )
    r = run(good)
    assert r.returncode == 0, r.stdout + r.stderr
    r = run(bad)
    assert r.returncode != 0
    assert '"dtt"' in r.stdout, r.stdout
    assert '"friction"' in r.stdout, r.stdout
