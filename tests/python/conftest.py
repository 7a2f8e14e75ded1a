# The Python module's tests (docs/python.md), run by ctest's `python` (tests/CMakeLists.txt) as
#   python3 -m pytest tests/python   with PYTHONPATH=build/python
# YAWLAB_BINARY names the build's command (to compare with), YAWLAB_SOURCE_DIR the source tree.
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get(
    "YAWLAB_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
DATA = os.path.join(SOURCE_DIR, "data")
BINARY = os.path.abspath(
    os.environ.get("YAWLAB_BINARY", os.path.join(SOURCE_DIR, "build", "cli", "yawlab")))

# The children (examples, Ctrl-C tests) find the package wherever they run.
os.environ["PYTHONPATH"] = os.pathsep.join(
    os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)

JTURN = os.path.join(DATA, "scenarios", "jturn_slippery.json")
MSMC = os.path.join(DATA, "controllers", "msmc_default.json")


def run_yawlab(*args, cwd=None):
    """The command line, as a user runs it: (exit code, stdout, stderr)."""
    env = dict(os.environ)
    env.pop("YAWLAB_DATA_DIR", None)
    p = subprocess.run([BINARY, *args], cwd=cwd, env=env, capture_output=True, text=True,
                       timeout=120)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """A fresh working folder: whatever a call writes with a relative path lands here."""
    monkeypatch.chdir(tmp_path)
    return tmp_path
