#!/usr/bin/env python3
"""The cost of yawlab.simulate against the C++ in-process run (issue #11: at most 1.2x).

    PYTHONPATH=build/python python3 bench/python_simulate_bench.py \
        [--rounds 10] [--runs 3] [--bench build/bench/yawlab_bench] [--max-ratio 1.2]

`make bench` runs it after the Google Benchmark programs. The closed-loop jturn_slippery with
msmc_paper_tuned, measured three ways:

  python     yawlab.simulate(scenario=..., controller=...): the files read, the run, the trace
             converted to numpy arrays and metrics.json's content to a dict
  cpp        Google Benchmark (the --bench binary, same build, --benchmark_format=json):
             BM_ClosedLoopJTurnSlipperyMsmcPaperTuned (files read once, the run alone: the
             in-process run) and BM_SimulateFilesJTurnSlipperyMsmcPaperTuned (the files read
             every run, as `yawlab simulate` and yawlab.simulate do)
  cpp part   the module's C++ part alone (_core.run_simulation_only), timed from Python,
             interleaved with the python calls: what the conversion to Python costs

Each round runs the C++ benchmarks (--runs repetitions of 0.1 s each) and then 3 x --runs
Python calls of each kind, so that a change in the machine's load hits both sides alike. Times
are wall and CPU time (Google Benchmark's cpu_time; time.thread_time() of the calling thread,
which runs the C++ with the GIL released). The limit is checked on CPU time, what a run costs
(on a shared machine the wall time of both sides grows with the other load): the median over
the rounds of python / BM_ClosedLoopJTurnSlipperyMsmcPaperTuned, each the round's medians. Prints
the medians of all samples and the ratios; exits 1 when that ratio exceeds --max-ratio.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import yawlab
from yawlab import _core

CLOSED_LOOP = "BM_ClosedLoopJTurnSlipperyMsmcPaperTuned"
FROM_FILES = "BM_SimulateFilesJTurnSlipperyMsmcPaperTuned"


def cpp_round(binary, repetitions):
    """{benchmark name: [(wall, CPU) s per repetition]} from one run of the Google Benchmark
    binary (each repetition the mean of the iterations of 0.1 s)."""
    out = subprocess.run(
        [binary, f"--benchmark_filter=^({CLOSED_LOOP}|{FROM_FILES})$",
         f"--benchmark_repetitions={repetitions}", "--benchmark_min_time=0.1",
         "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    times = {CLOSED_LOOP: [], FROM_FILES: []}
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") == "iteration" and b["run_name"] in times:
            unit = scale[b["time_unit"]]
            times[b["run_name"]].append((b["real_time"] * unit, b["cpu_time"] * unit))
    for name, t in times.items():
        if not t:
            sys.exit(f"{binary} reported no {name}")
    return times


def timed(call):
    """(wall, CPU) seconds of one call; the CPU time is this thread's, where the C++ runs."""
    wall, cpu = time.perf_counter(), time.thread_time()
    call()
    return time.perf_counter() - wall, time.thread_time() - cpu


def median_pair(times):
    return tuple(statistics.median(t[k] for t in times) for k in (0, 1))


def main():
    root = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=10)
    parser.add_argument("--runs", type=int, default=3,
                        help="C++ repetitions and Python calls per round (each way)")
    parser.add_argument("--bench", default=os.path.join(root, "build", "bench", "yawlab_bench"))
    parser.add_argument("--max-ratio", type=float, default=1.2)
    args = parser.parse_args()
    data = yawlab.data_dir()
    scenario = os.path.join(data, "scenarios", "jturn_slippery.json")
    controller = os.path.join(data, "controllers", "msmc_paper_tuned.json")

    def python_call():
        return yawlab.simulate(scenario=scenario, controller=controller)

    def cpp_part_call():
        return _core.run_simulation_only(scenario, controller, None)

    for _ in range(3):  # warm-up: numpy imported, files in the page cache
        python_call()
        cpp_part_call()
    # Rounds of C++ then Python, so that a change in the machine's load hits both alike; the
    # ratio is taken per round, and its median reported.
    samples = {"python": [], "part": [], CLOSED_LOOP: [], FROM_FILES: []}
    ratios = []
    for _ in range(args.rounds):
        cpp = cpp_round(args.bench, args.runs)
        python = []
        for _ in range(args.runs * 3):
            python.append(timed(python_call))
            samples["part"].append(timed(cpp_part_call))
        samples["python"] += python
        for name, t in cpp.items():
            samples[name] += t
        ratios.append(median_pair(python)[1] / median_pair(cpp[CLOSED_LOOP])[1])
    rows = [("yawlab.simulate (Python)", median_pair(samples["python"])),
            (f"{CLOSED_LOOP} (C++)", median_pair(samples[CLOSED_LOOP])),
            (f"{FROM_FILES} (C++)", median_pair(samples[FROM_FILES])),
            ("_core.run_simulation_only (its C++ part)", median_pair(samples["part"]))]
    python = rows[0][1]

    print(f"closed-loop jturn_slippery with msmc_paper_tuned: medians over {args.rounds} rounds of "
          f"{args.runs} C++ repetitions and {args.runs * 3} Python calls")
    print(f"  {'':62} {'wall':>8} {'CPU':>8}")
    for name, (wall, cpu) in rows:
        print(f"  {name:62} {wall * 1e3:5.2f} ms {cpu * 1e3:5.2f} ms")
    for name, (wall, cpu) in rows[1:]:
        print(f"  {'Python / ' + name:62} {python[0] / wall:8.3f} {python[1] / cpu:8.3f}")
    ratio = statistics.median(ratios)
    verdict = "met" if ratio <= args.max_ratio else "NOT met"
    print(f"Python / C++ in-process run, CPU, median of the rounds' ratios: {ratio:.3f} "
          f"(rounds {min(ratios):.3f} .. {max(ratios):.3f}); limit {args.max_ratio}: {verdict}")
    return 0 if ratio <= args.max_ratio else 1


if __name__ == "__main__":
    sys.exit(main())
