"""Sonine HCS evaluation benchmark (not a test): scalar and array calls vs the old scalar solver.

Run ``python benchmarks/bench_sonine.py [--repeats 7] [--n-array 1000]``; prints a Markdown table
for the "Sonine HCS evaluation" section of docs/benchmarks.md. Measured (medians of ``--repeats``
runs, after one warm-up call):

(a) one scalar ``theta_hcs(..., approx sonine)`` call (linear variant, the default) for HD and HS;
(b) one array call over ``--n-array`` points (alpha in [0.6, 1], beta in [-0.3, 1], seeded);
(b') of (a), the one call of each generated right-hand side on the 5 theta nodes x (1 + n)
     cumulant columns (:func:`kinetics_sym.numeric.sonine_root.laurent_coefficients`): the floor;
(c) the scalar solver the package used before (kept here only, as :func:`_old_theta_root`:
    121 grid points of the theta balance, each from (n + 1) scalar calls of every generated
    right-hand side, then ``brentq``), at the same scalar point, for the speed-up ratio.

The old and new thetas are printed next to each other (they agree to ~1e-12 relative).
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
import warnings
from functools import partial

import numpy as np

from kinetics_sym.numeric import theta_hcs as theta_ma
from kinetics_sym.numeric.sonine import SonineBreakdownWarning, cumulant_names, theta_hcs
from kinetics_sym.numeric.sonine_root import laurent_coefficients, rhs_functions

__all__ = ["main", "median_time"]

POINTS = {"HD": (0.9, 0.0, 0.5), "HS": (0.9, 0.0, 0.4)}


# ------------------------------------------------------------------ the old scalar solver
def _old_rhs(d, state, a, b, k):
    return np.array([float(f(a, b, k, *[float(x) for x in state]))
                     for f in rhs_functions(d, "linear")])


def _old_cumulants_at(d, theta, a, b, k):
    n = len(cumulant_names(d))
    base = _old_rhs(d, [theta] + [0.0] * n, a, b, k)[1:]
    cols = []
    for j in range(n):
        e = [0.0] * n
        e[j] = 1.0
        cols.append(_old_rhs(d, [theta] + e, a, b, k)[1:] - base)
    return np.linalg.solve(np.array(cols).T, -base)


def _old_balance(d, theta, a, b, k):
    cums = _old_cumulants_at(d, theta, a, b, k)
    return _old_rhs(d, [theta, *cums], a, b, k)[0] / theta


def _old_theta_root(d, a, b, k):
    """The package's scalar solver before vectorisation (121-point scan + brentq per bracket)."""
    from scipy.optimize import brentq

    th_ma = float(theta_ma(d, alpha=a, beta=b, kappa=k))
    grid = th_ma * np.logspace(-1.5, 1.5, 121)
    vals = np.array([_old_balance(d, t, a, b, k) for t in grid])
    roots = []
    for i in range(len(grid) - 1):
        if np.isfinite(vals[i]) and np.isfinite(vals[i + 1]) and vals[i] * vals[i + 1] <= 0:
            t = brentq(lambda x: _old_balance(d, x, a, b, k), grid[i], grid[i + 1], xtol=1e-14,
                       rtol=1e-13)
            scale = max(abs(vals[i]), abs(vals[i + 1]), 1e-300)
            if abs(_old_balance(d, t, a, b, k)) <= 1e-6 * scale + 1e-12:
                roots.append(t)
    if not roots:
        raise ValueError(f"no root for alpha={a}, beta={b}, kappa={k}")
    return min(roots, key=lambda t: abs(np.log(t / th_ma)))


# ------------------------------------------------------------------ measurement
def median_time(fn, repeats):
    """(value of the warm-up call, median wall time in s of ``repeats`` further calls)."""
    value = fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return value, statistics.median(times)


def _ms(t):
    return f"{1e3 * t:.3g}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--n-array", type=int, default=1000)
    ap.add_argument("--old-repeats", type=int, default=5, help="runs of the old solver")
    args = ap.parse_args(argv)
    repeats = max(args.repeats, 5)
    rng = np.random.default_rng(1)
    alpha = rng.uniform(0.6, 1.0, args.n_array)
    beta = rng.uniform(-0.3, 1.0, args.n_array)
    warnings.simplefilter("ignore", SonineBreakdownWarning)   # some array points break down
    load0 = os.getloadavg()
    rows = []
    for d, (a, b, k) in POINTS.items():
        th, t_new = median_time(partial(theta_hcs, d, alpha=a, beta=b, kappa=k), repeats)
        th_ma = [float(theta_ma(d, alpha=a, beta=b, kappa=k))]
        _, t_gen = median_time(partial(laurent_coefficients, d, [a], [b], [k], th_ma), repeats)
        _, t_arr = median_time(partial(theta_hcs, d, alpha=alpha, beta=beta, kappa=k), repeats)
        th_old, t_old = median_time(partial(_old_theta_root, d, a, b, k),
                                    max(args.old_repeats, 5))
        rows.append((d, a, b, k, t_new, t_gen, t_arr, t_old, th, th_old))
    load1 = os.getloadavg()
    print(f"Machine: {platform.platform()}, {platform.machine()}, os.cpu_count() = "
          f"{os.cpu_count()}, Python {platform.python_version()}, NumPy {np.__version__}; "
          f"load average (1, 5, 15 min) before {tuple(round(x, 2) for x in load0)}, after "
          f"{tuple(round(x, 2) for x in load1)}. Medians of {repeats} runs after one warm-up "
          f"call (old solver: {max(args.old_repeats, 5)} runs).\n")
    print(f"| dims | point (alpha, beta, kappa) | scalar call [ms] | of which generated RHS "
          f"[ms] | {args.n_array}-point array call [ms] | per point in the array [ms] | old "
          "scalar solver [ms] | speed-up, scalar | theta (new) | theta (old) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for d, a, b, k, t_new, t_gen, t_arr, t_old, th, th_old in rows:
        print(f"| {d} | ({a}, {b}, {k}) | {_ms(t_new)} | {_ms(t_gen)} | {_ms(t_arr)} | "
              f"{_ms(t_arr / args.n_array)} | {_ms(t_old)} | {t_old / t_new:.0f}x | "
              f"{th:.15g} | {th_old:.15g} |")


if __name__ == "__main__":
    main()
