"""The module imports from the build's python folder and is this build's engine."""

import os
import subprocess

import granum


def test_version_matches_the_program():
    out = subprocess.run([os.environ["GRANUM_BIN"], "--version"], capture_output=True, text=True, check=True).stdout
    assert granum.__version__ in out


def test_package_layout():
    here = os.path.dirname(granum.__file__)
    for name in ("__init__.py", "__init__.pyi", "py.typed", "_errors.py"):
        assert os.path.exists(os.path.join(here, name)), name
    assert granum._core.__file__.startswith(here)
