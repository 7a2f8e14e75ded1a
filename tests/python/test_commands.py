# yawlab.fit, tune, verify and suite: the keyword arguments become the command's options, the
# JSON returned is the one the command writes with the same options, bad input raises InputError
# and writes nothing.
import json
import os
import re

import pytest

import yawlab
from conftest import DATA, JTURN, MSMC, SOURCE_DIR, run_yawlab

MALFORMED = os.path.join(SOURCE_DIR, "tests", "data", "malformed")


def load(path):
    with open(path) as f:
        return json.load(f)


def test_command_line_maps_keywords_to_options():
    argv = yawlab.command_line(
        "tune", out="t.json", max_evals=20, time_budget_s=1.5, seed=0,
        scenarios=["a.json", "b.json"], weights={"yaw_rate_rms": 1.0, "brake_effort": 0.5},
        quiet=True, require_verified=False, vehicle=None)
    assert argv == ["--out", "t.json", "--max-evals", "20", "--time-budget-s", "1.5",
                    "--seed", "0", "--scenarios", "a.json,b.json",
                    "--weights", "yaw_rate_rms=1.0,brake_effort=0.5", "--quiet"]
    assert yawlab.command_line("verify", no_trajectories=True, fhat_beta="truth",
                               margin=0.1) == ["--no-trajectories", "--fhat-beta", "truth",
                                               "--margin", "0.1"]
    assert yawlab.command_line("fit", map={"YawRate": "yaw_rate_radps"}, free=("mass_kg",)) == [
        "--map", "YawRate=yaw_rate_radps", "--free", "mass_kg"]


def test_option_errors_are_input_errors(in_tmp):
    with pytest.raises(yawlab.InputError, match=r"--quiet is a flag: pass True or False"):
        yawlab.command_line("tune", quiet="yes")
    with pytest.raises(yawlab.InputError, match=r"option --out needs a value, got True"):
        yawlab.command_line("suite", out=True)
    # An option the command does not have: its own message, with the valid ones.
    with pytest.raises(yawlab.InputError,
                       match=r"^yawlab verify: unknown option '--bogus' \(valid: .*--samples"):
        yawlab.verify(controller=MSMC, bogus=3)
    with pytest.raises(yawlab.InputError, match=r"^yawlab tune: --out FILE is required"):
        yawlab.tune(controller=MSMC)
    with pytest.raises(TypeError, match=r"help\(yawlab.fit\)"):
        yawlab.fit(help=True)
    assert os.listdir(in_tmp) == []


VERIFY = dict(controller=MSMC, scenarios=[JTURN], uncertainty="none", samples=40, seed=3,
              margin=0.1, no_trajectories=True)


def test_verify_returns_the_json_the_command_writes(tmp_path):
    code, stdout, stderr = run_yawlab(
        "verify", "--controller", MSMC, "--scenarios", JTURN, "--uncertainty", "none",
        "--samples", "40", "--seed", "3", "--margin", "0.1", "--no-trajectories",
        "--out", str(tmp_path / "cli.json"))
    assert code in (0, 1), stderr
    expected = load(tmp_path / "cli.json")

    r = yawlab.verify(**VERIFY)  # no out=: a temporary file, removed
    assert isinstance(r, dict) and dict(r) == expected
    assert r.exit_code == code and r.path is None
    assert r["pass"] == (code == 0)
    # What the command printed, the same but for the last line ("wrote FILE") and the time the
    # verdict line gives ("verdict: PASS   [0.00 s]").
    def printed(text):
        return [re.sub(r"\[[0-9.]+ s\]", "[time]", line) for line in text.splitlines()[:-1]]
    assert printed(r.output) == printed(stdout)
    assert r.output.splitlines()[-1].startswith("wrote ")

    kept = tmp_path / "py.json"
    r = yawlab.verify(**VERIFY, out=kept)
    assert r.path == str(kept) and load(kept) == expected


def test_verify_options_reach_the_command():
    # Each option changes what the command computes, so each must have arrived.
    base = yawlab.verify(**VERIFY)
    other = yawlab.verify(**{**VERIFY, "samples": 10, "margin": 0.2, "fhat_beta": "truth"})
    assert dict(other) != dict(base)
    with pytest.raises(yawlab.InputError, match=r"--margin: expected a number in \[0.000000, "
                                                r"0.490000\], got '0.7'"):
        yawlab.verify(**{**VERIFY, "margin": 0.7})


def test_verify_malformed_scenario_raises_and_writes_nothing(tmp_path):
    bad = os.path.join(MALFORMED, "scenario_amplitude_string.json")
    out = tmp_path / "verify.json"
    with pytest.raises(yawlab.InputError) as raised:
        yawlab.verify(**{**VERIFY, "scenarios": [bad]}, out=out)
    message = str(raised.value)
    assert message.startswith("yawlab verify: " + bad)
    assert "key 'steering.amplitude_sw_deg': expected a number" in message
    assert os.listdir(tmp_path) == []


def test_tune_returns_the_controller_file_it_writes(tmp_path):
    out = tmp_path / "tuned.json"
    r = yawlab.tune(out=out, controller=MSMC, scenarios=[JTURN], uncertainty="none",
                    max_evals=3, seed=2, jobs=1, quiet=True)
    assert dict(r) == load(out) and r.path == str(out)
    assert r["provenance"]["evaluations"] == 3
    # The command line in the provenance is the one the keywords made (without --jobs, --quiet).
    assert r["provenance"]["command"] == (
        f"yawlab tune --out {out} --controller {MSMC} --scenarios {JTURN} --uncertainty none "
        "--max-evals 3 --seed 2")


def test_fit_returns_fit_json(tmp_path):
    trace = os.path.join(DATA, "traces", "chirp_20mps_linear.csv")
    cli, py = tmp_path / "cli", tmp_path / "py"
    code, _, stderr = run_yawlab("fit", "--trace", trace, "--free", "yaw_inertia_kgm2",
                                 "--loss", "huber", "--mu", "0.9", "--report", str(cli),
                                 "--out", str(cli / "fitted.json"))
    assert code == 0, stderr
    r = yawlab.fit(trace=[trace], free=["yaw_inertia_kgm2"], loss="huber", mu=0.9, report=py,
                   out=py / "fitted.json")
    assert r.exit_code == 0 and r.path == str(py / "fit.json")
    assert dict(r) == load(cli / "fit.json")  # fit.json holds no timings
    assert r["solved"] and r["parameters"][0]["name"] == "yaw_inertia_kgm2"
    assert load(py / "fitted.json")["params"] == load(cli / "fitted.json")["params"]
    assert yawlab.fit(trace=trace).path is None  # no report=: a temporary folder, removed


def test_fit_malformed_trace_raises_and_writes_nothing(tmp_path):
    bad = os.path.join(MALFORMED, "trace_time_decreasing.csv")
    with pytest.raises(yawlab.InputError) as raised:
        yawlab.fit(trace=bad, report=tmp_path / "report", free=["mass_kg"],
                   out=tmp_path / "fitted.json")
    assert str(raised.value) == (
        f"yawlab fit: {bad}:6: column 't_s': time 0.03 does not increase (the line before has "
        "0.04; time must be strictly increasing)")
    assert os.listdir(tmp_path) == []


def test_suite_returns_suite_summary_json(tmp_path):
    # The uncontrolled car alone (the fastest suite, ~3 s of CPU), on another vehicle, no plots.
    vehicle = os.path.join(DATA, "vehicles", "compact_rwd.json")
    code, _, stderr = run_yawlab("suite", "--controller", "none", "--vehicle", vehicle,
                                 "--jobs", "1", "--no-plots", "--out", str(tmp_path / "cli"))
    assert code == 0, stderr
    out = tmp_path / "py"
    r = yawlab.suite(controller="none", vehicle=vehicle, jobs=1, no_plots=True, out=out)
    assert r.exit_code == 0 and r.path == str(out / "suite_summary.json")
    assert dict(r) == load(tmp_path / "cli" / "suite_summary.json")
    report = (out / "report.md").read_text()
    assert f"--vehicle {vehicle} --no-plots" in report  # the command that reproduces it
    assert not any(name.endswith(".png") for _, _, files in os.walk(out) for name in files)


def test_suite_bad_input_raises_and_writes_nothing(tmp_path):
    controller = load(MSMC)
    controller["gainz"] = 1
    bad = tmp_path / "bad_controller.json"
    bad.write_text(json.dumps(controller))
    with pytest.raises(yawlab.InputError, match=r"^yawlab suite: .*bad_controller.json.*'gainz'"):
        yawlab.suite(controller=bad, out=tmp_path / "suite", jobs=1, no_plots=True)
    with pytest.raises(yawlab.InputError,
                       match=r"^yawlab suite: --jobs needs a whole number in \[1, 256\], got '0'"):
        yawlab.suite(controller="none", out=tmp_path / "suite", jobs=0)
    assert os.listdir(tmp_path) == ["bad_controller.json"]
