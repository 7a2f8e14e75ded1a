# yawlab.simulate against `yawlab simulate`: the same trace to every printed digit, the same
# metrics.json, and the malformed-input corpus raising InputError with the command's message.
import csv
import json
import math
import os
import sys

import numpy as np
import pytest

import yawlab
from conftest import DATA, JTURN, MSMC, SOURCE_DIR, run_yawlab


def csv_cell(value):
    """A float64 as trace.csv prints it (model/io/csv.cc FormatCsvNumber: %.9g, NaN empty)."""
    return "" if math.isnan(value) else "%.9g" % value


def command_outputs(tmp_path, *args):
    out = tmp_path / "cli"
    code, stdout, stderr = run_yawlab("simulate", *args, "--out", str(out))
    assert code == 0, stderr
    with open(out / "trace.csv", newline="") as f:
        rows = list(csv.reader(f))
    with open(out / "metrics.json") as f:
        metrics = json.load(f)
    return rows, metrics


CASES = {
    "msmc_default": dict(scenario=JTURN, controller=MSMC),
    "uncontrolled": dict(scenario=JTURN, controller=None),
    "mac_dlc_van": dict(scenario=os.path.join(DATA, "scenarios", "dlc_gravel.json"),
                        controller=os.path.join(DATA, "controllers", "mac_default.json"),
                        vehicle=os.path.join(DATA, "vehicles", "van_high_cg.json")),
}


def cli_args(case):
    args = ["--scenario", case["scenario"]]
    if case.get("controller"):
        args += ["--controller", case["controller"]]
    if case.get("vehicle"):
        args += ["--vehicle", case["vehicle"]]
    return args


@pytest.mark.parametrize("name", sorted(CASES))
def test_trace_and_metrics_equal_the_commands(name, tmp_path):
    case = CASES[name]
    rows, metrics = command_outputs(tmp_path, *cli_args(case))
    r = yawlab.simulate(**case)

    header, body = rows[0], rows[1:]
    assert list(r.trace) == header  # the CSV's exact column names, in its order
    for column in r.trace.values():
        assert isinstance(column, np.ndarray) and column.dtype == np.float64
        assert column.shape == (len(body),)
    for j, name_ in enumerate(header):
        printed = [csv_cell(v) for v in r.trace[name_]]
        expected = [row[j] for row in body]
        assert printed == expected, f"column {name_} differs from trace.csv"

    assert r.metrics == metrics  # every key and value of metrics.json, numbers to the last bit
    assert r.metrics["metrics"]["peak_abs_beta_rad"] == metrics["metrics"]["peak_abs_beta_rad"]
    assert r.status == metrics["status"]


def test_defaults_are_the_commands(tmp_path):
    # No scenario: the command's default (DATA/scenarios/jturn_slippery.json); no controller:
    # the uncontrolled car ("none", as the command).
    _, metrics = command_outputs(tmp_path)
    r = yawlab.simulate()
    assert r.metrics == metrics
    assert yawlab.simulate(scenario=JTURN, controller="none").metrics == metrics
    assert metrics["controller"] == "none"


def test_paths_may_be_pathlike(tmp_path):
    import pathlib
    r = yawlab.simulate(scenario=pathlib.Path(JTURN), controller=pathlib.Path(MSMC))
    assert r.metrics["controller"] == "msmc_default"
    with pytest.raises(TypeError, match="scenario: expected a path"):
        yawlab.simulate(scenario=3)


def test_to_pandas():
    pandas = pytest.importorskip("pandas")
    r = yawlab.simulate(scenario=JTURN, controller=MSMC)
    frame = r.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == list(r.trace)
    np.testing.assert_array_equal(frame["beta_rad"].to_numpy(), r.trace["beta_rad"])


def test_to_pandas_without_pandas_says_so(monkeypatch):
    r = yawlab.simulate(scenario=JTURN)
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` now fails
    with pytest.raises(ImportError, match=r"to_pandas\(\) needs pandas, .*python3-pandas"):
        r.to_pandas()


def malformed_corpus():
    """(file, substrings) of tests/data/malformed/expect.txt for the scenario and vehicle files."""
    folder = os.path.join(SOURCE_DIR, "tests", "data", "malformed")
    cases = []
    with open(os.path.join(folder, "expect.txt")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            file, *substrings = line.rstrip("\n").split("\t")
            if file.startswith(("scenario_", "vehicle_")):
                cases.append(pytest.param(os.path.join(folder, file), substrings, id=file))
    assert len(cases) > 40
    return cases


@pytest.mark.parametrize("path,substrings", malformed_corpus())
def test_malformed_input_raises_input_error_and_writes_nothing(path, substrings, in_tmp):
    if os.path.basename(path).startswith("scenario_"):
        call = dict(scenario=path, controller=MSMC)
    else:
        call = dict(scenario=JTURN, controller=MSMC, vehicle=path)
    with pytest.raises(yawlab.InputError) as raised:
        yawlab.simulate(**call)
    message = str(raised.value)
    assert isinstance(raised.value, ValueError)
    assert message.startswith("yawlab simulate: ")
    assert path in message  # the file ...
    for s in substrings:
        assert s in message  # ... and the key and what was wrong
    assert os.listdir(in_tmp) == []


def test_input_error_is_the_command_lines_message(in_tmp):
    bad = os.path.join(SOURCE_DIR, "tests", "data", "malformed", "scenario_typo_top_key.json")
    code, stdout, stderr = run_yawlab("simulate", "--scenario", bad, "--out", "out")
    assert code == 2
    with pytest.raises(yawlab.InputError) as raised:
        yawlab.simulate(scenario=bad)
    assert str(raised.value) == stderr.rstrip("\n")
    assert "unknown key 'duraton_s'" in str(raised.value)
    assert os.listdir(in_tmp) == []  # neither wrote anything


def test_a_wrongly_typed_key_names_the_key(tmp_path):
    with open(JTURN) as f:
        scenario = json.load(f)
    scenario["duration_s"] = "eight"
    # Relative references in the scenario are relative to its folder: keep it beside the original.
    bad = tmp_path / "typed.json"
    text = json.dumps(scenario).replace('"../vehicles/', '"' + DATA + '/vehicles/')
    bad.write_text(text)
    with pytest.raises(yawlab.InputError, match=r"typed\.json: key 'duration_s': expected a number"):
        yawlab.simulate(scenario=bad)
    assert sorted(os.listdir(tmp_path)) == ["typed.json"]


def test_a_missing_file_is_an_input_error(in_tmp):
    with pytest.raises(yawlab.InputError, match="nowhere.json"):
        yawlab.simulate(scenario="nowhere.json")
    with pytest.raises(yawlab.InputError, match="nowhere_controller.json"):
        yawlab.simulate(controller="nowhere_controller.json")
