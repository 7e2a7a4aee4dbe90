#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plots docs/results/*.csv made by vorton-bench into PNGs next to them (Debian's python3-matplotlib).

  speed_error.csv -> pareto_<scene>_<N>.png : rms velocity error against ms per step (log-log), per method
  jerk.csv        -> jerk_methods.png       : jerk over time per method (the seed's Figure 9)
                     jerk_mollify.png       : jerk over time for L = 1, 2, 5 (the seed's Figure 10)
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "docs", "results")
machine = open(os.path.join(here, "machine.txt")).readline().strip() if os.path.exists(os.path.join(here, "machine.txt")) else ""

def label(method, params):
    return method + (" " + params.replace(";", " ") if params else "")

se = os.path.join(here, "speed_error.csv")
if os.path.exists(se):
    rows = list(csv.DictReader(open(se)))
    groups = defaultdict(list)
    for r in rows:
        groups[(r["scene"], r["vortons"])].append(r)
    for (scene, n), rs in groups.items():
        fig, ax = plt.subplots(figsize=(8, 5.5))
        by_method = defaultdict(list)
        for r in rs:
            by_method[r["method"]].append(r)
        markers = {"direct-vortons": "o", "direct-grid": "s", "tree-grid": "^", "tree-vortons": "v", "poisson": "D"}
        for m, mr in by_method.items():
            xs = [float(r["ms_step"]) for r in mr]
            ys = [max(float(r["rms_rel_error"]), 1e-7) for r in mr]
            ax.scatter(xs, ys, marker=markers.get(m, "x"), label=m, s=40)
            for r, x, y in zip(mr, xs, ys):
                ax.annotate(r["params"].replace("mollify=", "L=").replace(";", " "), (x, y), fontsize=6,
                            xytext=(3, 2), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("ms per step (2 threads)")
        ax.set_ylabel("rms relative velocity error vs direct (double)")
        ax.set_title(f"speed against error: {scene}, {n} vortons\n{machine}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(here, f"pareto_{scene}_{n}.png"), dpi=90)
        plt.close(fig)

jk = os.path.join(here, "jerk.csv")
if os.path.exists(jk):
    rows = list(csv.DictReader(open(jk)))
    series = defaultdict(lambda: ([], []))
    for r in rows:
        s = series[label(r["method"], r["params"])]
        s[0].append(float(r["time"]))
        s[1].append(float(r["jerk_mean"]))
    for name, keys, title in [
        ("jerk_methods.png", None, "jerk over time per method (seed Figure 9)"),
        ("jerk_mollify.png", ["tree-grid mollify=1 theta=0.5", "tree-grid mollify=2 theta=0.5",
                              "tree-grid mollify=5 theta=0.5", "direct-vortons mollify=off"],
         "jerk over time for L = 1, 2, 5 (seed Figure 10)"),
    ]:
        fig, ax = plt.subplots(figsize=(8, 5))
        for lab, (t, j) in series.items():
            if keys is not None and lab not in keys:
                continue
            if keys is None and ("mollify=1" in lab or "mollify=5" in lab):
                continue
            ax.plot(t, j, label=lab, lw=1.2)
        ax.set_yscale("log")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("ensemble mean |jerk| (m/s^3)")
        ax.set_title(title + "\n" + machine, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(here, name), dpi=90)
        plt.close(fig)
print("plots written to", here)
