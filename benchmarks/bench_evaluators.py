"""Whole-grid numeric evaluation benchmark (not a test): smooth Sonine a2/a3 and Sonine maps.

Run ``python benchmarks/bench_evaluators.py [--repeats 7] [--n-smooth 100000] [--grid 201]
[--grid-repeats 3]``; prints Markdown tables for the "Whole-grid evaluation" section of
docs/benchmarks.md. Medians of the repeats, after one warm-up call, all in one run:

(a) smooth (IHS) ``a2_hcs`` / ``a3_hcs`` on ``--n-smooth`` alphas, per variant: the package call
    (vectorised generated closed forms and a vectorised stable quadratic root), against two
    baselines measured in the same run: the per-point ``np.vectorize`` route the package used
    before (copied here as :func:`_old_smooth`), and the MA closed form ``theta_hcs`` on as many
    (alpha, beta, kappa) points (what "closed-form speed" means here);
(b) ``theta_hcs`` and ``a20_hcs`` (``approx="sonine"``, linear variant) on a ``--grid`` x
    ``--grid`` (alpha, beta) grid over [0, 1] x [-1, 1], HD, kappa = 1/2, in one call each: wall
    time, the NaN points reported by the one ``MissingValueWarning`` (per reason), and the MA
    ``theta_hcs`` on the same grid as the baseline.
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

from kinetics_sym.numeric import MissingValueWarning, evaluate
from kinetics_sym.numeric import sonine as ns

__all__ = ["main", "median_time"]


def median_time(fn, repeats):
    """(value of the warm-up call, median wall time in s of ``repeats`` further calls)."""
    value = fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return value, statistics.median(times)


# ------------------------------------------------------------------ the former smooth route
def _old_smooth_scalar(d, alpha, variant, which):
    g = ns._gen()
    if which == "a3":
        return float(getattr(g, f"a3_hcs_linear_{d}")(alpha)) if variant == "linear" else 0.0
    if variant in ("linear", "linear_a2"):
        return float(getattr(g, f"a2_hcs_{variant}_{d}")(alpha))
    c0, c1, c2 = (float(getattr(g, f"a2_quad_c{i}_{d}")(alpha)) for i in range(3))
    if c2 == 0.0:
        return -c0 / c1 if c1 else 0.0
    disc = c1 * c1 - 4 * c0 * c2
    if disc < 0:
        return float("nan")
    return -2 * c0 / (c1 + np.copysign(np.sqrt(disc), c1))


def _old_smooth(d, alpha, variant, which):
    """The package's smooth a2/a3 before vectorisation: np.vectorize of a scalar function."""
    return np.vectorize(lambda x: _old_smooth_scalar(d, x, variant, which), otypes=[float])(alpha)


def _us(t, n):
    return f"{1e6 * t / n:.3g}"


def _grid_call(name, approx, a, b):
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always", MissingValueWarning)
        warnings.simplefilter("ignore", ns.SonineBreakdownWarning)
        out = evaluate(name, "HD", approx=approx, alpha=a, beta=b, kappa=0.5)
    found = [w.message for w in rec if isinstance(w.message, MissingValueWarning)]
    return out, found


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--n-smooth", type=int, default=100_000)
    ap.add_argument("--old-n", type=int, default=20_000,
                    help="points for the (slow) former smooth route")
    ap.add_argument("--grid", type=int, default=201)
    ap.add_argument("--grid-repeats", type=int, default=3)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(1)
    n = args.n_smooth
    alpha = rng.uniform(0.0, 1.0, n)
    old_alpha = alpha[: args.old_n]
    beta = rng.uniform(-1.0, 1.0, n)
    load0 = os.getloadavg()

    _, t_ma = median_time(partial(evaluate, "theta_hcs", "HD", alpha=alpha, beta=beta,
                                  kappa=0.5), args.repeats)
    smooth = []
    for d in ("HD", "HS"):
        for variant in ns.SMOOTH_VARIANTS:
            for which in ("a2", "a3"):
                if which == "a3" and variant != "linear":
                    continue
                fn = getattr(ns, f"{which}_hcs")
                new, t_new = median_time(partial(fn, d, alpha=alpha, variant=variant),
                                         args.repeats)
                old, t_old = median_time(partial(_old_smooth, d, old_alpha, variant, which),
                                         max(3, args.repeats // 2))
                diff = float(np.nanmax(np.abs(new[: args.old_n] - old)))
                smooth.append((d, which, variant, t_new, t_old, diff))

    g = np.linspace(0.0, 1.0, args.grid), np.linspace(-1.0, 1.0, args.grid)
    a, b = np.meshgrid(*g, indexing="ij")
    grid = []
    for name, approx in (("theta_hcs", "ma"), ("theta_hcs", "sonine"), ("a20_hcs", "sonine")):
        (out, found), t = median_time(partial(_grid_call, name, approx, a, b), args.grid_repeats)
        grid.append((name, approx, t, out, found))
    load1 = os.getloadavg()

    print(f"Machine: {platform.platform()}, {platform.machine()}, os.cpu_count() = "
          f"{os.cpu_count()}, Python {platform.python_version()}, NumPy {np.__version__}; "
          f"load average (1, 5, 15 min) before {tuple(round(x, 2) for x in load0)}, after "
          f"{tuple(round(x, 2) for x in load1)}.\n")
    print(f"Smooth Sonine, {n} alphas in [0, 1] (medians of {args.repeats} runs; former route: "
          f"{args.old_n} alphas, {max(3, args.repeats // 2)} runs). Baseline in the same run: MA "
          f"closed form theta_hcs on {n} (alpha, beta, kappa) points, "
          f"{_us(t_ma, n)} us/point.\n")
    print("| dims | quantity | variant | package [us/point] | former np.vectorize route "
          "[us/point] | speed-up | package / MA closed form | max abs difference |")
    print("|---|---|---|---:|---:|---:|---:|---:|")
    for d, which, variant, t_new, t_old, diff in smooth:
        print(f"| {d} | {which}_hcs | {variant} | {_us(t_new, n)} | {_us(t_old, args.old_n)} | "
              f"{(t_old / args.old_n) / (t_new / n):.0f}x | {t_new / t_ma:.2f} | {diff:.1e} |")
    print(f"\n{args.grid} x {args.grid} (alpha, beta) grid, HD, kappa = 1/2, one call each "
          f"(medians of {args.grid_repeats} runs):\n")
    print("| quantity | approx | wall time [s] | per point [us] | NaN points | reasons "
          "(count) |")
    print("|---|---|---:|---:|---:|---|")
    for name, approx, t, out, found in grid:
        reasons = "; ".join(f"{r.split(' (')[0]} ({c})" for w in found
                            for r, c in w.reasons.items()) or "-"
        nan = int(np.isnan(out).sum())
        print(f"| {name} | {approx} | {t:.3g} | {_us(t, out.size)} | {nan} "
              f"({100 * nan / out.size:.1f} %) | {reasons} |")


if __name__ == "__main__":
    main()
