#!/usr/bin/env python3
"""The uncontrolled car and a controller on one scenario: yaw rate and sideslip, compared.

    PYTHONPATH=build/python python3 examples/python/compare.py \
        [--scenario FILE] [--controller FILE] [--out compare.png]

Defaults: the shipped jturn_slippery.json and msmc_default.json. Prints each run's peak |beta|
and yaw-rate RMS error (from the metrics `yawlab simulate` writes to metrics.json) and plots the
yaw rate (with the controller's reference) and the sideslip (with the sideslip bound, both signs)
of both runs to one PNG. Without matplotlib it prints the figures and says why there is no plot.
"""
import argparse
import os
import sys

import yawlab


def main():
    data = yawlab.data_dir()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=os.path.join(data, "scenarios", "jturn_slippery.json"))
    parser.add_argument("--controller",
                        default=os.path.join(data, "controllers", "msmc_default.json"))
    parser.add_argument("--out", default="compare.png", help="the PNG to write")
    args = parser.parse_args()

    try:
        runs = [yawlab.simulate(scenario=args.scenario, controller=c)
                for c in (None, args.controller)]
    except yawlab.InputError as e:
        print(e, file=sys.stderr)
        return 2
    for r in runs:
        m = r.metrics["metrics"]
        print(f"{r.metrics['controller']:>14}: {r.status}, {r.metrics['verdict']}, "
              f"peak |beta| {m['peak_abs_beta_rad']:.4f} rad, "
              f"yaw-rate RMS error {m['yaw_rate_rms_error_radps']:.4f} rad/s")

    try:
        import matplotlib
        matplotlib.use("Agg")  # a file, no window
        import matplotlib.pyplot as plt
    except ImportError:
        print("no plot: matplotlib is not installed for this Python "
              "(Debian: apt-get install python3-matplotlib)")
        return 0
    fig, (yaw, beta) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for r, style in zip(runs, ("--", "-")):
        t, label = r.trace["t_s"], r.metrics["controller"]
        yaw.plot(t, r.trace["yaw_rate_radps"], style, label=label)
        beta.plot(t, r.trace["beta_rad"], style, label=label)
    yaw.plot(runs[1].trace["t_s"], runs[1].trace["yaw_rate_ref_radps"], ":", color="gray",
             label="reference")
    bound = runs[1].trace["beta_bound_rad"]
    beta.plot(runs[1].trace["t_s"], bound, ":", color="gray", label="sideslip bound (+/-)")
    beta.plot(runs[1].trace["t_s"], -bound, ":", color="gray")
    yaw.set_ylabel("yaw rate (rad/s)")
    beta.set_ylabel("sideslip beta (rad)")
    beta.set_xlabel("t (s)")
    yaw.set_title(runs[0].metrics["scenario"])
    for axes in (yaw, beta):
        axes.grid(True, alpha=0.3)
        axes.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
