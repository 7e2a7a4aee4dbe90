#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plots the per-scene time series of `vorton-bench soak --series DIR` (Debian's python3-matplotlib).

  plot_soak.py [SERIES_DIR] [OUT.png] [SUMMARY.csv]
    SERIES_DIR  default docs/results/soak_before (one <scene>.csv per scene: step,time,energy,enstrophy,...)
    OUT.png     default SERIES_DIR + ".png": one panel per scene, energy E/|E0| (left, linear, clipped
                to [-2.5, 3.5]) and enstrophy / its initial value (right, log) over the simulated minutes; a red x marks the
                last finite state of a run that stopped (status from SUMMARY.csv, default SERIES_DIR + ".csv").
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

results = os.path.join(os.path.dirname(__file__), "..", "docs", "results")
series_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(results, "soak_before")
series_dir = series_dir.rstrip("/")
out = sys.argv[2] if len(sys.argv) > 2 else series_dir + ".png"
summary_path = sys.argv[3] if len(sys.argv) > 3 else series_dir + ".csv"
status = {}
if os.path.exists(summary_path):
    for r in csv.DictReader(open(summary_path)):
        status[r["scene"]] = r["status"]
machine_path = os.path.join(results, "machine.txt")
machine = open(machine_path).readline().strip() if os.path.exists(machine_path) else ""

scenes = sorted(f[:-4] for f in os.listdir(series_dir) if f.endswith(".csv"))
cols = 4
rows = max(1, math.ceil(len(scenes) / cols))
fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.6 * rows), squeeze=False)
for ax in axes.flat[len(scenes):]:
    ax.axis("off")
for ax, scene in zip(axes.flat, scenes):
    data = list(csv.DictReader(open(os.path.join(series_dir, scene + ".csv"))))
    if not data:
        ax.set_title(scene + " (no data)", fontsize=9)
        continue
    t = [float(r["time"]) / 60.0 for r in data]
    # Normalised by the initial value; emitter scenes start (almost) empty, so there the scale is the
    # largest magnitude over the first 10 s.
    def scale(key):
        first = abs(float(data[0][key]))
        early = max(abs(float(r[key])) for r in data if float(r["time"]) <= 10.0)
        return first if first >= 1e-3 * early else early

    e0, z0 = scale("energy"), scale("enstrophy")
    e = [float(r["energy"]) / e0 if e0 > 0 else 0.0 for r in data]
    z = [float(r["enstrophy"]) / z0 if z0 > 0 else 0.0 for r in data]
    ax.plot(t, e, color="tab:blue", lw=1.1, label="E / |E0|")
    ax.axhline(e[0] + 0.1, color="tab:blue", lw=0.6, ls=":")
    ax.set_ylim(-2.5, 3.5)
    ax.set_xlim(0, max(10.0, t[-1]))
    ax.set_xlabel("simulated minutes", fontsize=7)
    ax.tick_params(labelsize=7)
    ax2 = ax.twinx()
    ax2.plot(t, z, color="tab:red", lw=1.1, label="enstrophy/initial" if z0 > 0 else "enstrophy")
    ax2.set_yscale("log")
    ax2.set_ylim(1e-2, 1e6)
    ax2.tick_params(labelsize=7, colors="tab:red")
    st = status.get(scene, "")
    if st and st != "ok":
        ax2.plot([t[-1]], [min(max(z[-1], 1e-2), 1e6)], "x", color="red", ms=8, mew=2, clip_on=False)
    ax.set_title(f"{scene}  {st}", fontsize=9)
    if ax is axes.flat[0]:
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left")
fig.suptitle("soak: energy E/|E0| (blue, linear, clipped; dotted: the bound E0 + 0.1 |E0|) and enstrophy / initial (red, log), x = run stopped\n" + machine,
             fontsize=10)
fig.tight_layout()
fig.savefig(out, dpi=80)
print("wrote", out)
