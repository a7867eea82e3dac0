"""granum.Case: the program's parser behind TOML, --set and dicts (issue 14, item 1).

The bad-input corpus (tests/program/bad, each file's first line `# expect: SUBSTRING`, as
run_bad_corpus.sh checks it through `granum check`) gives, through Case.load and through
Case.from_dict of the same tables, the same key, value and message; the --set corpus of
run_bad_corpus.sh gives the program's own message word for word.
"""

import os
import re
import subprocess
import tomllib
from pathlib import Path

import pytest

import granum

SRC = Path(os.environ["GRANUM_SOURCE_DIR"])
BAD = SRC / "tests" / "program" / "bad"
TINY = SRC / "tests" / "program" / "cases" / "tiny.toml"
GRANUM = os.environ["GRANUM_BIN"]
LOCATION = re.compile(r"[^\s:'\"]+:\d+:\d+")


def error_of(make):
    """The InputError of building and checking a case (None when there is none)."""
    try:
        make().check()
    except granum.InputError as e:
        return e
    return None


def without_locations(s):
    return LOCATION.sub("FILE:L:C", s)


def bad_files():
    return sorted(BAD.glob("*.toml"))


@pytest.mark.parametrize("path", bad_files(), ids=lambda p: p.name)
def test_bad_corpus_same_through_toml_and_dict(path, monkeypatch):
    monkeypatch.chdir(BAD)  # the corpus's relative files, as run_bad_corpus.sh runs it
    expect = path.read_text(errors="replace").splitlines()[0].removeprefix("# expect: ")
    e1 = error_of(lambda: granum.Case.load(path.name))
    assert e1 is not None, f"{path.name}: no InputError"
    assert expect in e1.message
    assert path.name in e1.message or "--set" in e1.message, e1.message
    try:
        tables = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError):
        pytest.skip("not TOML: a dict cannot carry it")
    e2 = error_of(lambda: granum.Case.from_dict(tables, path=path.name))
    assert e2 is not None, f"{path.name}: no InputError through from_dict ({e1.message})"
    assert e2.key == e1.key
    assert e2.value == e1.value
    assert e2.expected == e1.expected
    assert e2.file == e1.file
    assert without_locations(e2.problem) == without_locations(e1.problem)


SET_CORPUS = [  # from run_bad_corpus.sh
    "simulation.dt=-1",
    "simulation.dtt=1e-7",
    "material[1].restitution=2",
    "contact.preset=hertz",
    "material.glass.poisson_ratio=0.7",
    "stage[5].time=1",
    "simulation.dt",
    "particles[1].material=",
]


@pytest.mark.parametrize("spec", SET_CORPUS)
def test_set_corpus_same_message_as_the_program(spec):
    cli = subprocess.run([GRANUM, "check", str(TINY), "--set", spec], capture_output=True, text=True)
    assert cli.returncode == 2
    e = error_of(lambda: granum.Case.load(TINY, overrides=[spec]))
    assert e is not None
    assert cli.stderr.strip() == f"granum: error: {e.message}"


def test_override_dict_equals_set_strings():
    a = granum.Case.load(TINY, overrides={"simulation.dt": 1e-7, "contact.preset": "hertz_mindlin"})
    b = granum.Case.load(TINY, overrides=["simulation.dt=1e-7", "contact.preset=hertz_mindlin"])
    assert a.to_toml() == b.to_toml()
    assert tomllib.loads(a.to_toml())["simulation"]["dt"] == 1e-7
    e = error_of(lambda: granum.Case.load(TINY, overrides={"simulation.dt": -1.5}))
    assert (e.file, e.key, e.value, e.expected) == ("--set", "simulation.dt", "-1.5", "a number > 0 [s]")


def test_input_error_fields_from_a_file(tmp_path):
    text = TINY.read_text().replace("restitution = 0.5\nfriction = 0.5", "restitution = 1.5\nfriction = 0.5")
    f = tmp_path / "c.toml"
    f.write_text(text)
    e = error_of(lambda: granum.Case.load(f))
    line = next(k for k, s in enumerate(text.splitlines(), 1) if "restitution = 1.5" in s)
    assert (e.file, e.line, e.key, e.value) == (str(f), line, "material[1].restitution", "1.5")
    assert e.expected == "a number in (0, 1] [-]"
    assert isinstance(e, ValueError)


def test_dict_round_trip_and_relative_files():
    c = granum.Case.load(TINY)
    d = c.to_dict()
    c2 = granum.Case.from_dict(d, path=str(TINY))
    assert c2.to_dict() == d
    assert c2.stages == ["settle"]
    assert c2.check().endswith("ok\n")
    assert "27 at the start" in c2.check()


def test_from_dict_rejects_what_toml_cannot_hold():
    d = granum.Case.load(TINY).to_dict()
    d["simulation"]["dt"] = object()
    with pytest.raises(TypeError, match=r"simulation\.dt"):
        granum.Case.from_dict(d)
    with pytest.raises(TypeError, match="keys must be strings"):
        granum.Case.from_dict({1: 2})


def test_check_is_the_programs_report():
    cli = subprocess.run([GRANUM, "check", str(TINY)], capture_output=True, text=True, check=True).stdout
    py = granum.Case.load(TINY).check()
    # the last lines carry a measured cost; the rest is the same report
    assert cli.splitlines()[:-2] == py.splitlines()[:-2]


def test_keys_are_the_programs_tables():
    cli = subprocess.run([GRANUM, "keys"], capture_output=True, text=True, check=True).stdout
    tables = granum._core.key_tables()
    assert "".join(t["markdown"] + "\n" for t in tables) == cli
    k = granum.keys("simulation").set_index("key")
    assert k.loc["dt", "unit"] == "s"
    # every key of a valid case's [simulation] and [[material]] is declared, and nothing else passes
    d = granum.Case.load(TINY).to_dict()
    assert set(d["simulation"]) <= set(k.index)
    assert set(d["material"][0]) <= set(granum.keys("material")["key"])
    with pytest.raises(ValueError, match="no key table"):
        granum.keys("nonsense")


def test_dict_error_line_points_into_its_toml_text():
    d = granum.Case.load(TINY).to_dict()
    d["material"][1]["restitution"] = 7
    e = error_of(lambda: granum.Case.from_dict(d, path="mine.toml"))
    assert (e.file, e.key, e.value) == ("mine.toml", "material[2].restitution", "7")
    lines = granum.dict_to_toml(d).splitlines()
    assert lines[e.line - 1].strip() == "restitution = 7"
    # the second [[material]] block: the line lies after the second header
    headers = [k for k, s in enumerate(lines, 1) if s.strip() == "[[material]]"]
    assert headers[1] < e.line
