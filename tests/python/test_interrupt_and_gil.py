# The GIL is released while C++ runs, and Ctrl-C stops a tune or a fit as on the command line:
# the command writes its best result so far, KeyboardInterrupt is raised afterwards, and the
# interpreter's own SIGINT handler is back.
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import yawlab
from conftest import DATA, JTURN, MSMC

# Runs yawlab.VERB(**OPTIONS) until SIGINT; prints what happened, then checks that a second
# SIGINT is an ordinary KeyboardInterrupt (the interpreter's handler restored, at C level too).
CHILD = r"""
import json, os, signal, sys, time
import yawlab
verb, options = sys.argv[1], json.loads(sys.argv[2])
print("child: start", flush=True)
try:
    getattr(yawlab, verb)(**options)
    print("child: finished")
except KeyboardInterrupt as e:
    print("child: KeyboardInterrupt:", e)
print("child: python handler:", signal.getsignal(signal.SIGINT) is signal.default_int_handler)
try:
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(5)
    print("child: second SIGINT lost")
except KeyboardInterrupt:
    print("child: second SIGINT: KeyboardInterrupt")
"""


def interrupt(verb, options, after_s, tmp_path):
    """Runs CHILD; `after_s` after it starts the call, SIGINT. (seconds from the signal to the
    child's end, exit code, the child's own lines, everything it printed)"""
    with open(tmp_path / "child_stderr.txt", "w+") as stderr:
        child = subprocess.Popen([sys.executable, "-c", CHILD, verb, json.dumps(options)],
                                 stdout=subprocess.PIPE, stderr=stderr, text=True)
        before = []
        for line in child.stdout:  # the interpreter and the module loaded, the call begins
            before.append(line)
            if line.startswith("child: start"):
                break
        time.sleep(after_s)
        assert child.poll() is None, "".join(before)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        stdout, _ = child.communicate(timeout=120)
        took = time.monotonic() - sent
        stderr.seek(0)
        output = "".join(before) + stdout + stderr.read()
    # The command's own output is on stdout too; the child's lines are marked.
    lines = [l[len("child: "):] for l in stdout.splitlines() if l.startswith("child: ")]
    return took, child.returncode, lines, output


def test_ctrl_c_stops_a_tune_and_keeps_the_best_so_far(tmp_path):
    out = str(tmp_path / "tuned.json")
    options = dict(out=out, controller=MSMC, scenarios=[JTURN], uncertainty="none",
                   max_evals=1000000, jobs=1, quiet=True)
    took, code, lines, output = interrupt("tune", options, after_s=1.5, tmp_path=tmp_path)
    assert code == 0, output
    assert lines == ["KeyboardInterrupt: yawlab tune interrupted", "python handler: True",
                     "second SIGINT: KeyboardInterrupt"], output
    assert took < 10
    with open(out) as f:
        provenance = json.load(f)["provenance"]
    assert provenance["stop_reason"] == "interrupted"
    assert 0 < provenance["evaluations"] < 1000000


def test_ctrl_c_stops_a_fit_and_writes_the_best_iterate(tmp_path):
    report = str(tmp_path / "report")
    # Two traces, four free parameters, a 0.25 ms RK4 step: about 1.2 s an iteration, 9 s in all on
    # the 2-core machine, so the SIGINT at 2 s comes mid-solve (at the default 1 ms step the whole
    # fit took 2.3 s and sometimes ended before it).
    traces = [os.path.join(DATA, "traces", t) for t in ("chirp_20mps_limit.csv",
                                                         "chirp_20mps_linear.csv")]
    options = dict(trace=traces, report=report, max_step_s=0.00025,
                   free=["cornering_stiffness_N_per_rad", "yaw_inertia_kgm2", "mass_kg",
                         "friction_coefficient"])
    took, code, lines, output = interrupt("fit", options, after_s=2.0, tmp_path=tmp_path)
    assert code == 0, output
    assert lines == ["KeyboardInterrupt: yawlab fit interrupted", "python handler: True",
                     "second SIGINT: KeyboardInterrupt"], output
    assert took < 20
    with open(os.path.join(report, "fit.json")) as f:
        assert json.load(f)["interrupted"] is True


def long_scenario(tmp_path):
    with open(JTURN) as f:
        text = f.read().replace('"../vehicles/', '"' + DATA + '/vehicles/')
    scenario = json.loads(text)
    scenario["duration_s"] = 400.0  # about a second
    path = tmp_path / "long.json"
    path.write_text(json.dumps(scenario))
    return str(path)


@pytest.mark.parametrize("what", ["simulate", "tune"])
def test_the_gil_is_released_while_cpp_runs(what, tmp_path):
    # One C++ call of about a second in a thread; this thread wakes every 2 ms meanwhile. Were
    # the GIL held, it could not run until the call returned.
    if what == "simulate":
        scenario = long_scenario(tmp_path)
        call = lambda: yawlab.simulate(scenario=scenario, controller=MSMC)  # noqa: E731
    else:
        call = lambda: yawlab.tune(  # noqa: E731
            out=tmp_path / "t.json", controller=MSMC, scenarios=[JTURN], uncertainty="none",
            max_evals=1000000, time_budget_s=1.0, jobs=1, quiet=True)
    done = threading.Event()
    worker = threading.Thread(target=lambda: (call(), done.set()))
    gaps = []
    start = last = time.monotonic()  # before start(): a held GIL may block start() itself
    worker.start()
    while not done.is_set() and worker.is_alive():
        time.sleep(0.002)
        now = time.monotonic()
        gaps.append(now - last)
        last = now
    gaps.append(time.monotonic() - last)  # a wait that ends with the call is a gap too
    worker.join()
    assert done.is_set()
    elapsed = time.monotonic() - start
    assert elapsed > 0.3, "the call was too short to tell"
    # Held, the longest wait would be the whole call (checked with a call that holds the GIL,
    # sum(range(30_000_000)): one gap of the call's length).
    assert max(gaps) < elapsed / 2, f"the longest wait was {max(gaps):.3f} s of {elapsed:.3f} s"
