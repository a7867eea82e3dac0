"""The type stubs (python/granum/*.pyi) agree with the built module: mypy.stubtest (python3-mypy),
the check the issue names, finds every public name of granum and granum._core in the stubs with
the same signature (pybind11 functions: the names)."""

import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).parent


def test_stubtest(tmp_path):
    env = dict(os.environ, MYPY_CACHE_DIR=str(tmp_path / "mypy_cache"))
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "granum", "--allowlist", str(HERE / "stubtest-allowlist.txt")],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Success" in r.stdout
