# examples/python/compare.py, with and without matplotlib.
import os
import subprocess
import sys

import pytest

import yawlab
from conftest import JTURN, MSMC, SOURCE_DIR

SCRIPT = os.path.join(SOURCE_DIR, "examples", "python", "compare.py")


def run(args, hide_matplotlib=False, cwd=None):
    if hide_matplotlib:  # the script as run by a Python that cannot import matplotlib
        code = ("import runpy, sys; sys.modules['matplotlib'] = None; "
                f"sys.argv = [{SCRIPT!r}] + sys.argv[1:]; "
                f"runpy.run_path({SCRIPT!r}, run_name='__main__')")
        command = [sys.executable, "-c", code, *args]
    else:
        command = [sys.executable, SCRIPT, *args]
    return subprocess.run(command, capture_output=True, text=True, cwd=cwd, timeout=120)


def expected_lines():
    lines = []
    for controller in (None, MSMC):
        r = yawlab.simulate(scenario=JTURN, controller=controller)
        m = r.metrics["metrics"]
        lines.append(f"{r.metrics['controller']:>14}: {r.status}, {r.metrics['verdict']}, "
                     f"peak |beta| {m['peak_abs_beta_rad']:.4f} rad, "
                     f"yaw-rate RMS error {m['yaw_rate_rms_error_radps']:.4f} rad/s")
    return lines


def test_compare_plots_both_runs(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "cmp.png"
    p = run(["--out", str(png)])
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == expected_lines() + [f"wrote {png}"]
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_compare_without_matplotlib_says_so(tmp_path):
    p = run([], hide_matplotlib=True, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == expected_lines() + [
        "no plot: matplotlib is not installed for this Python "
        "(Debian: apt-get install python3-matplotlib)"]
    assert os.listdir(tmp_path) == []


def test_compare_bad_scenario_exits_2():
    p = run(["--scenario", "nowhere.json"])
    assert p.returncode == 2 and "yawlab simulate: nowhere.json" in p.stderr
