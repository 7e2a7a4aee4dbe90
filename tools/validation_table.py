#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Turns the validation tests' output into docs/validation.md.

Every validation test prints lines (tests/util/test_util.h, test::ReportValidation)

    VALIDATION case=<name> expected=<x> measured=<y> error=<e> tolerance=<t>

This script runs the tests (``ctest -L validation -V`` in a build directory) or reads saved logs, collects
those lines (the last one wins for a repeated case) and writes a markdown table
(case, expected, measured, error, tolerance, status).

    tools/validation_table.py --build build            # run ctest -L validation -V, write docs/validation.md
    tools/validation_table.py --log out1.txt out2.txt  # parse saved outputs instead
    tools/validation_table.py --build build --output -  # print to stdout
"""
import argparse
import datetime
import os
import platform
import re
import subprocess
import sys

LINE = re.compile(r"VALIDATION case=(\S+) expected=(\S+) measured=(\S+) error=(\S+) tolerance=(\S+)")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_ctest(build, jobs):
    cmd = ["ctest", "--test-dir", build, "-L", "validation", "-V", "-j", str(jobs)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.stderr.write("warning: ctest returned %d (failing tests are marked in the table)\n" % proc.returncode)
    return proc.stdout + proc.stderr


def parse(text):
    rows = {}
    for line in text.splitlines():
        m = LINE.search(line)
        if m:
            rows[m.group(1)] = m.groups()
    return rows


# What a case checks and where its tolerance comes from (by case-name prefix; unknown cases get none).
NOTES = [
    ("pse_vorticity_blob", "PSE alone on a Gaussian vorticity blob (delta0 = 5.4 spacings, 60 steps of 1/30 s) "
     "against the analytic solution: core growth delta^2 - delta0^2 = 4 nu t, delta^2, peak; 3 % (issue 4)"),
    ("pse_heat_blob", "PSE alone on a Gaussian 100 K temperature blob with kappa, against the analytic "
     "solution: core growth, delta^2, peak; 3 % (issue 4)"),
    ("pse_blob_total_drift", "relative change of the diffused total (Sum omega V or Sum (T - T0) V) in the blob "
     "runs; 1e-6"),
    ("pse_circulation_drift", "full steps (velocity, advection, PSE of vorticity and heat), 2000 vortons, 200 "
     "steps: max relative drift of Sum alpha; 1e-6 (issue 4)"),
    ("pse_heat_drift", "full steps, 2000 vortons, 200 steps: max relative drift of rho0 c_p Sum (T - T0) V; "
     "1e-6 (issue 4)"),
    ("buoyancy_impulse_budget", "hot blob, first second: magnitude of I(1 s) - I(0) against the time integral "
     "of Int b dV (b = gain rho' g / rho0); error is the vector error; 5 % (issue 4)"),
    ("stretching_linear_strain", "stage on a prescribed linear flow u = A x: max relative error of d omega/dt "
     "against A^T omega; 1e-3 (issue 4)"),
    ("stretching_total_vorticity_rate", "analytic kernel gradient, 2000 random vortons: magnitude of "
     "Sum V (grad u)^T omega over Sum of magnitudes; 1e-5 (round-off of float sums)"),
    ("ring_linear_impulse_drift_2D_euler", "inviscid ring, forward Euler, two diameters: max relative drift of "
     "I; a first-order time error that halves with dt (6 %: measured margin)"),
    ("ring_linear_impulse_drift", "inviscid ring R = 1, 2000 vortons, midpoint, transpose stretching, while it "
     "travels two diameters: max relative drift of I = 1/2 Sum x cross alpha; 1 % (issue 4)"),
    ("ring_total_vorticity_drift_2D_tree_grid", "inviscid ring, two diameters, tree-grid: max drift of "
     "Sum alpha over Sum of magnitudes (the theta = 0.5 treecode error is not antisymmetric); 1e-3 (measured "
     "margin)"),
    ("ring_total_vorticity_drift", "inviscid ring, two diameters, transpose stretching: max drift of "
     "Sum alpha over Sum of magnitudes; 1e-4 (issue 4)"),
    ("combustion_heat_release", "fuel ball, 30 steps: gain of rho0 c_p Sum (T - T0) V against the released "
     "rho0 G Sum V dY_f; 1e-4 (heat PSE round-off); _g0 with gravity 0"),
    ("combustion_fraction_sum", "max over vortons and steps of the deviation of fuel + flame + smoke from 1 "
     "(smoke implicit); 2.5e-7 (float round-off)"),
    ("stretch_limit", "under-resolved ring (mollify off), 150 steps: enstrophy growth with stretchLimit 0.1 "
     "(without the cap the state overflows); error is growth - 1, bound growth < 20 (measured margin)"),
]


# Static notes on the physics choices behind the numbers (kept here so the generated file stays complete).
CHOICES = """
## Physics choices behind these numbers

* **Stretching** (src/physics/stretching.cpp): transpose form (grad u)^T omega at the true rate. Direct-vortons
  sums the analytic gradient of the same mollified plug kernel the velocity uses (pair terms odd under p <-> q,
  so Sum alpha is conserved to round-off); grid methods and tree-vortons interpolate the central-difference
  Jacobian of the node velocity (the analytic at-vorton sum would be O(N^2) and defeat the treecode).
  Stability device `stretchLimit` (default 0.5, 0 = off): |Delta omega| <= stretchLimit |omega| per step; a
  healthy ring at dt = 1/30 changes |omega| by at most 5.4 % per step, so the cap only acts on under-resolved
  encounters.
* **Time integration**: with forward Euler the ring's linear impulse drifts 4.4 % over two diameters at
  dt = 1/30 (2.6 % at 1/60: first order in dt; 3e-8 without stretching). The midpoint integrator holds it to
  0.03 %, so the 1 % case uses midpoint.
* **PSE** (src/physics/pse.cpp): Gaussian kernel of width sigma = vorton spacing (V^(1/3) of the largest
  vorton), cut at 3 sigma with the C^1 taper (1 - r^2/9 sigma^2)^2 and renormalised to the exact second moment,
  so nu (kappa) is the true viscosity (diffusivity). A sharp cut made the lattice sum of the second moment
  5 % low. Gather formulation over a radix-sorted cell partition (cells of edge 3 sigma), bit-identical for any
  thread count; explicit sub-steps keep dt 2 nu / sigma^2 <= 0.5. The operator's O(sigma^2) error
  (nu (0.74 sigma)^2 / 4 Lap^2) shows as the 1.2 % peak error of a blob of 5.4 spacings.
* **Heat**: temperature is stored absolute in float (ulp 3e-5 K at 300 K); the heat PSE keeps each vorton's
  rounding residual and adds it back the next step (compensated summation), so small exchanges in the cold
  tails are not lost (without it a 60k-vorton blob lost 2e-5 of its heat in 60 steps).
* **Buoyancy** (src/physics/baroclinic.cpp): rho' V / V_cell splatted to this step's grid (even/odd z-slab
  phases), central differences, trilinear interpolation back, d omega = dt gain (grad rho x g) / rho0.
* **Combustion** (src/physics/combustion.cpp): exponential decay factors with rates frozen over the step
  (fuel e^(-k_c dt), flame Strang-split), so fractions stay in [0, 1] for any dt; heat G dY_f / c_p; no
  dependence on gravity.
"""


def note(name):
    for prefix, text in NOTES:
        if name.startswith(prefix):
            return text
    return ""


def status(error, tolerance):
    try:
        return "pass" if float(error) <= float(tolerance) else "**FAIL**"
    except ValueError:
        return "?"


def table(rows, source):
    out = [
        "<!-- SPDX-License-Identifier: MIT -->",
        "# Validation results",
        "",
        "Generated by `tools/validation_table.py` from the output of the validation tests (`ctest -L validation`),",
        "each of which prints `VALIDATION case=... expected=... measured=... error=... tolerance=...`",
        "(`test::ReportValidation`). Do not edit by hand: rerun the script.",
        "",
        "Error is |measured - expected| / |expected|, or |measured| when the expected value is 0 (drifts,",
        "residuals). Source: %s; %s, %s." % (source, platform.machine(), datetime.date.today().isoformat()),
        "",
        "| case | expected | measured | error | tolerance | status | what |",
        "|---|---:|---:|---:|---:|---|---|",
    ]
    for name in sorted(rows):
        _, expected, measured, error, tol = rows[name]
        out.append("| `%s` | %s | %s | %s | %s | %s | %s |" %
                   (name, expected, measured, error, tol, status(error, tol), note(name).replace("|", "\\|")))
    out.append("")
    out.append("The comment above each test in tests/validation/ gives the derivation of its expected value and")
    out.append("of its tolerance.")
    out.append(CHOICES)
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", help="build directory to run `ctest -L validation -V` in")
    ap.add_argument("--log", nargs="*", default=[], help="saved test outputs to parse instead of running")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--output", default=os.path.join(ROOT, "docs", "validation.md"), help="'-' for stdout")
    args = ap.parse_args()
    if not args.build and not args.log:
        ap.error("give --build DIR or --log FILE...")
    text, source = "", []
    if args.build:
        text += run_ctest(args.build, args.jobs)
        source.append("`ctest -L validation -V`")
    for path in args.log:
        with open(path) as f:
            text += f.read()
        source.append("log `%s`" % os.path.basename(path))
    rows = parse(text)
    if not rows:
        sys.stderr.write("no VALIDATION lines found\n")
        return 1
    md = table(rows, ", ".join(source))
    if args.output == "-":
        sys.stdout.write(md)
    else:
        with open(args.output, "w") as f:
            f.write(md)
        sys.stderr.write("wrote %d cases to %s\n" % (len(rows), args.output))
    return 0


if __name__ == "__main__":
    sys.exit(main())
