#!/usr/bin/env python3
"""Fits the calibrated estimator's constants to the measured runs, honestly.

Runs `slosh validate --json` over a small grid of physically meaningful
constants (see host_tools/lib/calibration.cpp for their meaning) on one
structure without constants:
  pmd3-axes-viscous-static  PMD N=3 with viscous dragging (t99 = R^2/nu), the height at the
                       cameras' wall points (the liquid frame's x/y axes) and the static
                       correction of the modes above N; eq. 17's damping unscaled (K = 1)
The four constants:
  B  spin damping      zeta_n + B |w_z| / omega_n (the container's wall spinning under the liquid)
  D  drag damping      zeta_n + D |d eta_n/dt| / (omega_n R) (quadratic drag of the waves)
  G  height gain       the height map times G (wall run-up against the modal height)
  c  height floor      eta -> sqrt(eta^2 + c^2) (the records' residual level at rest)
Earlier grids also tried PEN-tan-xy, heights around the whole wall, a damping
scale K (1 or 2: 2 was chosen before the floor and the drag existed), a
forced-vortex gain (fitted to 0) and D up to 1.6 (which fits the 24 runs
better and holds out worse); none is in this grid.
Objective on a set of runs: mean |eps| + 0.5 mean |lambda| + 5 x (points of the
conservative fraction below 90 %), i.e. the goal's three figures together.
Cross-validation: leave one motion family out (LE / RD / TRD x SCARA / tilt),
fit on the other five, evaluate on the held-out one; the held-out figures are
pooled over the six folds. Prints the all-data fit, the six folds and the
pooled held-out figures; --json FILE writes them.

usage: scripts/fit_calibration.py --slosh build/host/bin/slosh --data DIR [--json FILE] [--quick]
"""
import argparse
import itertools
import json
import os
import re
import subprocess
import sys
import tempfile


def family(name):
    m = re.match(r"(Tilt_)?(LE|RD|TRD)_", name)
    if not m:
        raise SystemExit(f"run {name}: no family in its name")
    return ("tilt " if m.group(1) else "scara ") + m.group(2)


def run_point(slosh, data, point, tmp):
    structure, K, B, D, G, c = point
    args = [slosh, "validate", "--data", data, "--json", tmp, "--damping-scale", str(K), "--height-gain", str(G),
            "--spin-damping", str(B), "--drag-damping", str(D), "--height-floor", str(1e3 * c)] + structure["args"]
    r = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise SystemExit(" ".join(args) + ": " + r.stderr)
    with open(tmp) as f:
        js = json.load(f)
    return {run["name"]: (run["eps"], run["lambda"]) for run in js["configs"][0]["runs"]}


def figures(table, names):
    eps = [table[n][0] for n in names]
    lam = [table[n][1] for n in names]
    k = len(names)
    return {
        "runs": k,
        "mean_abs_eps": sum(abs(e) for e in eps) / k,
        "mean_abs_lambda": sum(abs(x) for x in lam) / k,
        "conservative_fraction": sum(1 for e in eps if e >= -2.0) / k,
        "min_eps": min(eps),
        "max_eps": max(eps),
    }


def objective(f):
    return f["mean_abs_eps"] + 0.5 * f["mean_abs_lambda"] + 5.0 * max(0.0, 90.0 - 100.0 * f["conservative_fraction"])


def describe(point):
    s, K, B, D, G, c = point
    return {"structure": s["name"], "damping_scale": K, "height_gain": G, "spin_damping": B, "drag_damping": D,
            "height_floor": c}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--slosh", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--json")
    ap.add_argument("--quick", action="store_true", help="a coarser grid (for a smoke run)")
    a = ap.parse_args()
    structures = [
        {"name": "pmd3-axes-viscous-static",
         "args": ["--model", "pmd", "--modes", "3", "--liquid-rotation", "viscous", "--axis-heights",
                  "--static-correction"]},
    ]
    Ks = [1.0]
    Bs = [3.0] if a.quick else [2.0, 3.0, 4.0]
    Ds = [0.0, 0.8] if a.quick else [0.0, 0.1, 0.2, 0.4, 0.8]
    Gs = [1.05] if a.quick else [1.0, 1.05, 1.1]
    cs = [2e-3] if a.quick else [1e-3, 1.5e-3, 2e-3]
    grid = list(itertools.product(structures, Ks, Bs, Ds, Gs, cs))
    fd, tmp = tempfile.mkstemp(suffix=".json")
    os.close(fd)
    try:
        tables = []
        for i, p in enumerate(grid):
            tables.append(run_point(a.slosh, a.data, p, tmp))
            print(f"\r{i + 1}/{len(grid)} grid points", end="", file=sys.stderr)
        print(file=sys.stderr)
    finally:
        os.unlink(tmp)
    names = sorted(tables[0])
    fams = sorted({family(n) for n in names})

    def best(train):
        scored = [(objective(figures(t, train)), i) for i, t in enumerate(tables)]
        return min(scored)[1]

    i_all = best(names)
    all_fit = {"constants": describe(grid[i_all]), "figures": figures(tables[i_all], names)}
    folds, held = [], {}
    for fam in fams:
        train = [n for n in names if family(n) != fam]
        test = [n for n in names if family(n) == fam]
        i = best(train)
        folds.append({"held_out": fam, "constants": describe(grid[i]), "held_out_figures": figures(tables[i], test)})
        for n in test:
            held[n] = tables[i][n]
    pooled = figures(held, names)
    out = {"grid_points": len(grid), "all_data": all_fit, "folds": folds, "held_out_pooled": pooled}
    print(json.dumps(out, indent=1))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
