#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Plots vorton-demo --stats files: energy, enstrophy, max speed, vorton count and ms/step over time.

    usage: tools/plot_stats.py RUN.jsonl [RUN2.jsonl ...] -o PLOT.png [--log] [--title TEXT]

Several runs are overlaid, labelled by file name, so a change (a flag, a branch) can be compared with the
run before it. A run that turned non-finite has null values in its last lines: they are left out of the
lines and the run's label says where it stopped. Needs matplotlib (Debian: python3-matplotlib).
"""
import argparse
import json
import math
import os
import sys

PANELS = [
    ("energy", "energy", "energy (m^5/s^2, rho = 1)"),
    ("enstrophy", "enstrophy", "enstrophy (m^3/s^2)"),
    ("max_speed", "max speed", "max |u| (m/s)"),
    ("vortons", "vortons", "vortons"),
    ("ms_step", "ms/step", "wall time per step (ms)"),
]
LOG_PANELS = {"energy", "enstrophy", "max_speed"}


def load(path):
    """Columns of one stats file: {key: [values]} with None for null or missing values."""
    cols = {key: [] for key, _, _ in PANELS}
    cols["time"] = []
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError as e:
                sys.exit(f"plot_stats: {path}:{n}: not a JSON line ({e.msg})")
            if not isinstance(rec, dict) or "time" not in rec:
                sys.exit(f"plot_stats: {path}:{n}: expected a vorton-demo --stats line with a \"time\" key")
            cols["time"].append(rec["time"])
            for key, _, _ in PANELS:
                v = rec.get(key)
                cols[key].append(v if isinstance(v, (int, float)) and math.isfinite(v) else None)
    if not cols["time"]:
        sys.exit(f"plot_stats: {path}: no lines")
    return cols


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN.jsonl", help="vorton-demo --stats files")
    ap.add_argument("-o", "--output", required=True, metavar="PLOT.png", help="image to write")
    ap.add_argument("--log", action="store_true", help="log scale for energy, enstrophy and max speed")
    ap.add_argument("--title", default=None, help="figure title (default: the file names)")
    args = ap.parse_intermixed_args(argv)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        # Debian's python3-matplotlib belongs to /usr/bin/python3; another python3 may come first on PATH.
        system = "/usr/bin/python3"
        if os.path.exists(system) and os.path.realpath(sys.executable) != os.path.realpath(system) \
                and not os.environ.get("PLOT_STATS_REEXEC"):
            os.environ["PLOT_STATS_REEXEC"] = "1"
            os.execv(system, [system, os.path.abspath(__file__)] + (sys.argv[1:] if argv is None else argv))
        sys.exit("plot_stats: needs matplotlib (Debian: apt-get install python3-matplotlib)")

    runs = []
    for path in args.runs:
        if not os.path.isfile(path):
            sys.exit(f"plot_stats: {path}: no such file")
        runs.append((path, load(path)))

    fig, axes = plt.subplots(len(PANELS), 1, figsize=(8, 2.0 * len(PANELS)), sharex=True, dpi=100)
    for path, cols in runs:
        label = os.path.basename(path)
        t = cols["time"]
        bad = [i for i, v in enumerate(cols["energy"]) if v is None]
        if bad:
            label += f" (non-finite from t = {t[bad[0]]:.2f} s)"
        for ax, (key, _, _) in zip(axes, PANELS):
            ys = [float("nan") if v is None else v for v in cols[key]]
            ax.plot(t, ys, label=label, linewidth=1.2)
    for ax, (key, short, ylabel) in zip(axes, PANELS):
        ax.set_ylabel(ylabel, fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelsize=8)
        if args.log and key in LOG_PANELS:
            ax.set_yscale("log")
    axes[-1].set_xlabel("simulated time (s)")
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle(args.title or ", ".join(os.path.basename(p) for p, _ in runs), fontsize=10)
    fig.tight_layout()
    fig.savefig(args.output)
    print(f"plot_stats: wrote {args.output} ({len(runs)} run{'s' if len(runs) != 1 else ''})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
