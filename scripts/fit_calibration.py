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
  c  residual height   eta -> G eta + c (the records' residual surface motion, at rest and on
                       top of every response: robot vibration, meniscus, camera noise)
Earlier grids also tried PEN-tan-xy, heights around the whole wall, a damping
scale K (1 or 2: 2 was chosen before the residual and the drag existed), a
forced-vortex gain (fitted to 0), the residual in quadrature, sqrt(eta^2 + c^2)
(holds out worse on eps and the conservative fraction), and D up to 1.6
(fits the 24 runs better and holds out worse); none is in this grid.
G and c act on the finished height trace (eta -> G eta + c), so the tool runs
once per (B, D) with --trace-dir and this script applies G and c to the traces
and computes the indices the way `slosh validate` does (eqs. 63-64, trapezoid
rule on the measured samples, the model interpolated linearly at them);
test_calibration recomputes the selected figures with the tool itself.
Objective on a set of runs: mean |eps| + 0.5 mean |lambda| + 5 x (points of the
conservative fraction below 90 %), i.e. the goal's three figures together.
Cross-validation: leave one motion family out (LE / RD / TRD x SCARA / tilt),
fit on the other five, evaluate on the held-out one; the held-out figures are
pooled over the six folds. Prints the all-data fit, the six folds and the
pooled held-out figures; --json FILE writes them.

usage: scripts/fit_calibration.py --slosh build/host/bin/slosh --data DIR [--json FILE] [--quick]
"""
import argparse
import csv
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


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    cols = [[float(r[i]) for r in rows[1:]] for i in range(len(head))]
    return dict(zip(head, cols))


def load_measured(data, names):
    meas = {}
    for n in names:
        with open(os.path.join(data, n, "meta.json")) as f:
            T = float(json.load(f)["duration"])
        m = read_csv(os.path.join(data, n, "measured.csv"))
        meas[n] = (T, m["t"], [abs(e) for e in m["eta"]])
    return meas


def run_traces(slosh, data, dyn, tmp):
    """The model traces of every run at G = 1, c = 0: {run: (t, eta)}."""
    structure, K, B, D = dyn
    out = os.path.join(tmp, "traces")
    args = [slosh, "validate", "--data", data, "--trace-dir", out, "--damping-scale", str(K), "--spin-damping", str(B),
            "--drag-damping", str(D)] + structure["args"]
    r = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise SystemExit(" ".join(args) + ": " + r.stderr)
    names = sorted(n for n in os.listdir(data) if os.path.isfile(os.path.join(data, n, "meta.json")))
    traces = {}
    for f in os.listdir(out):
        run = max((n for n in names if f.startswith(n + "_")), key=len, default=None)
        if run is None:
            raise SystemExit(f"{f}: no run of {data} names this trace")
        tr = read_csv(os.path.join(out, f))
        traces[run] = (tr["t"], tr["eta"])
        os.unlink(os.path.join(out, f))
    if sorted(traces) != names:
        raise SystemExit("the traces do not cover the runs of " + data)
    return traces


def indices(meas, trace, G, c):
    """eps and lambda of one run with eta -> G eta + c (as slosh validate computes them)."""
    T, mt, me = meas
    tt, te = trace
    dt = tt[1] - tt[0]

    def model(x):
        if x <= tt[0]:
            return G * te[0] + c if tt[0] - x < 1e-12 else 0.0
        if x >= tt[-1]:
            return G * te[-1] + c
        i = min(int((x - tt[0]) / dt), len(tt) - 2)
        while tt[i + 1] < x:
            i += 1
        while tt[i] > x:
            i -= 1
        s = (x - tt[i]) / (tt[i + 1] - tt[i])
        return G * (te[i] + s * (te[i + 1] - te[i])) + c

    peak_model = max(G * e + c for x, e in zip(tt, te) if 0 <= x <= T)
    peak = max(e for x, e in zip(mt, me) if 0 <= x <= T)

    def integrate(f, a, b):
        total = 0.0
        for k in range(len(mt) - 1):
            t0, t1 = max(a, mt[k]), min(b, mt[k + 1])
            if t1 > t0:
                total += 0.5 * (f(t0, k) + f(t1, k)) * (t1 - t0)
        return total

    def m_at(x, k):
        return me[k] + (x - mt[k]) / (mt[k + 1] - mt[k]) * (me[k + 1] - me[k])

    den = integrate(m_at, 0.0, T)
    num = integrate(lambda x, k: model(x) - m_at(x, k), T, 1.5 * T)
    return ((peak_model - peak) / peak * 100.0, num / den * 2.0 * 100.0)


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
            "residual_height": c}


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
    Gs = [1.0] if a.quick else [0.95, 1.0, 1.05]
    cs = [1.5e-3] if a.quick else [0.5e-3, 1e-3, 1.5e-3, 2e-3]
    dyn = list(itertools.product(structures, Ks, Bs, Ds))
    grid, tables = [], []
    with tempfile.TemporaryDirectory() as tmp:
        meas = None
        for i, d in enumerate(dyn):
            traces = run_traces(a.slosh, a.data, d, tmp)
            if meas is None:
                meas = load_measured(a.data, sorted(traces))
            for G, c in itertools.product(Gs, cs):
                grid.append(d + (G, c))
                tables.append({n: indices(meas[n], traces[n], G, c) for n in traces})
            print(f"\r{i + 1}/{len(dyn)} model runs ({len(grid)} grid points)", end="", file=sys.stderr)
        print(file=sys.stderr)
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
