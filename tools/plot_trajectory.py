#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plots `vorton-bench trajectory` results (Debian's python3-matplotlib), in the style of plot_results.py.

  plot_trajectory.py [CSV] [OUT.png]
    CSV     default docs/results/trajectory_before.csv
    OUT.png default docs/results/trajectory_pareto.png: one panel per measure (ring speed error, thin-ring
            speed error, ring energy drift, leapfrog period error), |error| against ms per step (log-log),
            marker = velocity method, colour = integrator, the Pareto front (no other run is both cheaper
            and more accurate) drawn as a step line. Runs without a value (non-finite before the window
            ended, fewer than two pass-throughs) are counted in the panel title; runs that stopped early
            (Diverged, NonFinite) but have a value are drawn hollow and kept off the front.
"""
import csv
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.join(os.path.dirname(__file__), "..", "docs", "results")
src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "trajectory_before.csv")
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "trajectory_pareto.png")
machine_path = os.path.join(here, "machine.txt")
machine = open(machine_path).readline().strip() if os.path.exists(machine_path) else ""
rows = [r for r in csv.DictReader(open(src)) if "role=reference" not in r["params"]]

markers = {"direct-vortons": "o", "direct-grid": "s", "tree-grid": "^", "tree-vortons": "v", "poisson": "D"}
colours = {}


def settings(r):
    """The params' settings without the measured annotations after ' | '."""
    return r["params"].split(" | ")[0]


def integrator(r):
    for kv in settings(r).split(";"):
        if kv.startswith("integrator="):
            return kv.split("=", 1)[1]
    return "?"


def failed(r):
    """Diverged(...) / NonFinite(...) after the settings: the value is plotted hollow, off the front."""
    return any(p.split("(")[0] in ("Diverged", "NonFinite", "Invalid", "CapacityReached") for p in r["params"].split(" | ")[1:])


def dt_label(dt):
    inv = 1.0 / float(dt)
    return "1/%d" % round(inv) if abs(inv - round(inv)) < 0.01 * inv else dt


def value(r, key):
    try:
        v = float(r[key])
    except ValueError:
        return None
    return None if math.isnan(v) else v


panels = [
    ("ring", "speed_error", "ring (delta/R = 0.2): |speed error| vs Saffman"),
    ("thin-ring", "speed_error", "thin ring (delta/R = 0.15, 8000): |speed error| vs Saffman"),
    ("ring", "energy_drift", "ring: max |E/E0 - 1| over the window"),
    ("leapfrog", "period_error", "leapfrog: |period error| vs converged reference"),
]
fig, axes = plt.subplots(2, 2, figsize=(12, 9))
for ax, (scene, key, title) in zip(axes.flat, panels):
    pts = []
    missing = 0
    for r in rows:
        if r["scene"] != scene:
            continue
        v = value(r, key)
        ms = value(r, "ms_step")
        if v is None or ms is None:
            missing += 1
            continue
        pts.append((ms, max(abs(v), 1e-5), r))
    by = defaultdict(list)
    for p in pts:
        by[(p[2]["method"], integrator(p[2]))].append(p)
    for (method, integ), ps in sorted(by.items()):
        if integ not in colours:
            colours[integ] = "C%d" % len(colours)
        ok = [p for p in ps if not failed(p[2])]
        bad = [p for p in ps if failed(p[2])]
        ax.scatter([p[0] for p in ok], [p[1] for p in ok], marker=markers.get(method, "x"), color=colours[integ],
                   s=40, label=f"{method} {integ}")
        if bad:
            ax.scatter([p[0] for p in bad], [p[1] for p in bad], marker=markers.get(method, "x"), s=40,
                       facecolors="none", edgecolors=colours[integ])
        for ms, err, r in ps:
            note = "dt=%s" % dt_label(r["dt"]) + ("" if scene == "leapfrog" else " N=%s" % r["vortons"])
            if failed(r):
                note += " (diverged)"
            extra = settings(r).split(";")[1:]
            if extra:
                note += " " + " ".join(extra)
            ax.annotate(note, (ms, err), fontsize=5.5, xytext=(3, 2), textcoords="offset points")
    # Pareto front: sorted by cost, keep each run more accurate than every cheaper one.
    front, best = [], float("inf")
    for ms, err, _ in sorted((p for p in pts if not failed(p[2])), key=lambda p: (p[0], p[1])):
        if err < best:
            front.append((ms, err))
            best = err
    if front:
        ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="k", lw=1.0, alpha=0.6,
                label="Pareto front")
    ax.axhline(0.03, color="grey", lw=0.8, ls="--", label="3 % target" if key != "period_error" else "3 %")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("ms per step (threads and machine load: docs/results/README.md)")
    ax.set_ylabel("|error|")
    ax.set_title(title + (f"\n({missing} runs without a value: non-finite or < 2 pass-throughs)" if missing else ""),
                 fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6.5)
fig.suptitle("trajectory: end-to-end error against cost\n" + machine, fontsize=10)
fig.tight_layout()
fig.savefig(out, dpi=90)
print("wrote", out)
