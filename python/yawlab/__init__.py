"""yawlab from Python: the command's verbs in-process (docs/python.md).

    simulate(scenario=None, controller=None, vehicle=None) -> SimulationResult
    fit(**options), tune(**options), verify(**options), suite(**options) -> CommandResult

simulate runs what `yawlab simulate` runs and returns its trace and metrics instead of writing
trace.csv and metrics.json. The other four run the command itself with the keyword arguments as
its options (max_evals=20 is --max-evals 20) and return the JSON file it wrote, as a dict (with
what it printed as .output).
Bad input raises InputError (a ValueError) with the message the command prints; nothing is
written then.
"""

import json
import os
import shutil
import tempfile

from . import _core
from ._core import InputError, data_dir

__all__ = [
    "CommandResult",
    "InputError",
    "SimulationResult",
    "command_line",
    "data_dir",
    "fit",
    "simulate",
    "suite",
    "tune",
    "verify",
]
__version__ = _core.__version__
InputError.__module__ = __name__
InputError.__doc__ = (
    "Bad usage or bad input (exit code 2 on the command line): the message is the one the "
    "command prints, naming the file and the key."
)


def _path(value, what):
    if value is None:
        return None
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    raise TypeError(f"{what}: expected a path (str or os.PathLike) or None, got {value!r}")


class SimulationResult:
    """One run, as `yawlab simulate` writes it.

    trace:   dict of numpy float64 arrays, one per column of trace.csv, keyed by the CSV's column
             names in the CSV's order (NaN where the CSV cell is empty)
    metrics: dict, the content of metrics.json
    status:  "completed", "stopped", "spun" or "diverged" (metrics["status"])
    """

    __slots__ = ("trace", "metrics", "status")

    def __init__(self, trace, metrics, status):
        self.trace = trace
        self.metrics = metrics
        self.status = status

    def to_pandas(self):
        """The trace as a pandas.DataFrame (columns in trace.csv's order). Needs pandas."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError(
                "SimulationResult.to_pandas() needs pandas, which this Python cannot import "
                "(Debian: apt-get install python3-pandas); result.trace is the same data as a "
                "dict of numpy arrays"
            ) from e
        return pandas.DataFrame(self.trace)

    def __repr__(self):
        rows = len(next(iter(self.trace.values()))) if self.trace else 0
        return (
            f"<yawlab.SimulationResult {self.metrics.get('scenario')!r} with "
            f"{self.metrics.get('controller')!r}: {self.status}, {rows} trace rows, "
            f"peak |beta| {self.metrics['metrics'].get('peak_abs_beta_rad')} rad>"
        )


def simulate(scenario=None, controller=None, vehicle=None):
    """Runs one scenario as `yawlab simulate --scenario S --controller C --vehicle V` does.

    scenario:   a scenario file (None: DATA/scenarios/jturn_slippery.json, as the command)
    controller: a controller file, or None / "none" for the uncontrolled car
    vehicle:    a vehicle file replacing the scenario's nominal vehicle (plant factors still
                apply), or None
    Returns a SimulationResult; writes nothing. Bad files raise InputError.
    """
    try:
        import numpy  # noqa: F401  (the trace's arrays are numpy's)
    except ImportError as e:
        raise ImportError(
            "yawlab.simulate returns numpy arrays, and this Python cannot import numpy "
            "(Debian: apt-get install python3-numpy, for /usr/bin/python3)"
        ) from e
    trace, metrics, status = _core.simulate(
        _path(scenario, "scenario"),
        "none" if controller is None else _path(controller, "controller"),
        _path(vehicle, "vehicle"),
    )
    return SimulationResult(trace, json.loads(metrics), status)


class CommandResult(dict):
    """The JSON a command wrote, as a dict, with three attributes:

    exit_code: the command's exit code, 0 or 1 (1: a check failed, a run diverged, a tune was
               infeasible; the JSON says which). Exit code 2 is never returned: it raises.
    path:      the JSON file read, or None when it was a temporary file (already removed)
    output:    what the command printed on stdout (its stderr is the process's, as usual)
    """

    def __init__(self, data, exit_code, path, output):
        super().__init__(data)
        self.exit_code = exit_code
        self.path = path
        self.output = output


def _text(value):
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if isinstance(value, float):
        return repr(value)  # the shortest text that reads back the same double
    if isinstance(value, int):
        return str(value)
    if isinstance(value, dict):
        return ",".join(f"{k}={_text(v)}" for k, v in value.items())
    if isinstance(value, (list, tuple)):
        return ",".join(_text(v) for v in value)
    raise TypeError(f"cannot pass {value!r} ({type(value).__name__}) as a command option")


def command_line(verb, **options):
    """The argv the keyword arguments make for `yawlab VERB` (what fit, tune, verify and suite
    run): name_with_underscores=VALUE is --name-with-underscores VALUE; True is a flag, False
    and None leave the option out; lists and tuples are joined with ',', dicts as K=V,K=V."""
    valued, flags = _core.verb_options(verb)
    argv = []
    for key, value in options.items():
        name = key.replace("_", "-")
        if name in ("help", "h"):
            raise TypeError(f"yawlab.{verb}: for the options, see help(yawlab.{verb})")
        if value is None:
            continue
        if name in flags:
            if not isinstance(value, bool):
                raise InputError(f"yawlab {verb}: --{name} is a flag: pass True or False, "
                                 f"got {value!r}")
            if value:
                argv.append("--" + name)
        elif name in valued:
            if isinstance(value, bool):
                raise InputError(f"yawlab {verb}: option --{name} needs a value, got {value!r}")
            argv += ["--" + name, _text(value)]
        else:
            argv.append("--" + name)  # the command rejects it, listing the valid options
    return argv


def _run(verb, options, json_option, file_in_folder=None, default=None, temporary=False):
    """Runs the verb and reads the JSON it wrote: the file option `json_option` names, or the
    file `file_in_folder` in the folder it names. When the option is not given: `default`, or
    with temporary=True a temporary file or folder, removed afterwards (also on error)."""
    options = dict(options)
    scratch = None
    if options.get(json_option) is None and temporary:
        scratch = tempfile.mkdtemp(prefix=f"yawlab_{verb}_")
        options[json_option] = scratch if file_in_folder else os.path.join(scratch, verb + ".json")
    try:
        argv = command_line(verb, **options)
        exit_code, output = _core.run_verb(verb, argv)
        where = _path(options.get(json_option) or default, json_option)
        path = os.path.join(where, file_in_folder) if file_in_folder else where
        try:
            with open(path, encoding="utf-8") as f:
                data = json.load(f)
        except FileNotFoundError:
            raise RuntimeError(f"yawlab {verb} exited {exit_code} without writing {path}") from None
        return CommandResult(data, exit_code, None if scratch else path, output)
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)


def fit(**options):
    """`yawlab fit` in-process; returns fit.json (the report folder's) as a CommandResult.

    report=DIR keeps the report folder (report.md, fit.json, curves, plots); without it the
    report goes to a temporary folder that is removed. out=FILE writes the fitted vehicle as the
    command does. Ctrl-C ends the solve at the next iteration, writes the best iterate (as the
    command) and raises KeyboardInterrupt.
    """
    return _run("fit", options, "report", file_in_folder="fit.json", temporary=True)


def tune(**options):
    """`yawlab tune` in-process; out=FILE is required, and the tuned controller file it writes
    is returned as a CommandResult. Ctrl-C stops the search at its next evaluation (the best
    point so far stays in out) and raises KeyboardInterrupt."""
    return _run("tune", options, "out")  # without out, the command's own message


def verify(**options):
    """`yawlab verify` in-process; returns the --out report as a CommandResult. out=FILE
    keeps it there; without it a temporary file is used and removed."""
    return _run("verify", options, "out", temporary=True)


def suite(**options):
    """`yawlab suite` in-process; returns OUT/suite_summary.json as a CommandResult (out
    defaults to results/suite, as the command's --out)."""
    return _run("suite", options, "out", file_in_folder="suite_summary.json",
                default="results/suite")


for _verb, _function in (("fit", fit), ("tune", tune), ("verify", verify), ("suite", suite)):
    _function.__doc__ += (
        "\nThe keyword arguments are the command's options (see command_line); its help:\n\n"
        + _core.verb_help(_verb)
    )
del _verb, _function
