"""Sonine HCS fixed point on the 201 x 201 (alpha, beta) grid (not a test).

Run ``python benchmarks/bench_sonine_grid.py [--repeats 3] [--n 201]``; prints a Markdown table
for docs/benchmarks.md: the median wall time of one ``linear_fixed_point`` call on the grid
(beta in (-1, 1], the Pidduck point left out; kappa = 1/2 disks, 2/5 spheres) with the package's
root scan (Laplace-expanded determinant polynomial, broadcast generated calls) and with the
former scan (one batched linear solve per grid point, flat generated calls on 5 theta nodes),
copied below as ``_former_*``; both run in the same process, interleaved, and must fail at the
same points and agree on theta to rounding. Then
the Sonine ``theta_hcs``, ``eta`` and ``k_par`` grid calls through the registry.
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
import warnings

import numpy as np

from kinetics_sym import numeric
from kinetics_sym.numeric.sonine_root import (GRID, MAX_ITER, NODES, POWERS, XTOL, _FROM_NODES,
                                              linear_fixed_point, rhs_functions)

__all__ = ["main"]

KAPPA = {"HD": 0.5, "HS": 0.4}


# ---------------------------------------------------------------- the former scan (baseline)
def _former_laurent_coefficients(d, alpha, beta, kappa, theta_ma):
    funcs = rhs_functions(d)
    n = len(funcs) - 1
    t = np.asarray(theta_ma, dtype=float).reshape(-1, 1, 1)
    shape = (t.shape[0], NODES.size, n + 1)
    # contiguous inputs of one shape (broadcasting in every operation costs far more)
    if t.size == 1:   # one point: scalar parameters, the cheapest generated-code path
        args = [float(np.asarray(x, dtype=float).ravel()[0]) for x in (alpha, beta, kappa)]
    else:
        args = [np.broadcast_to(np.asarray(x, dtype=float).reshape(-1, 1, 1), shape).ravel()
                for x in (alpha, beta, kappa)]
    args.append((t * NODES[:, None] + np.zeros(shape)).ravel())
    args += [np.broadcast_to(c, shape).ravel() for c in np.eye(n + 1)[1:]]   # a = 0, e_1, ...
    vals = np.stack([f(*args).reshape(shape) for f in funcs], axis=1)      # (P, 1+n, 5, 1+n)
    vals[..., 1:] -= vals[..., :1]
    return np.einsum("jm,pfmc->pfcj", _FROM_NODES, vals)


def _former_solve(m, rhs):
    bad = ~(np.isfinite(m).all(axis=(-2, -1)) & np.isfinite(rhs).all(axis=-1))
    if bad.any():
        m = np.where(bad[..., None, None], np.eye(m.shape[-1]), m)
        rhs = np.where(bad[..., None], 0.0, rhs)
    try:
        x = np.linalg.solve(m, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:   # an exactly singular matrix: solve one by one
        flat_m, flat_r = m.reshape(-1, *m.shape[-2:]), rhs.reshape(-1, rhs.shape[-1])
        x = np.full(flat_r.shape, np.nan)
        for i, (mi, ri) in enumerate(zip(flat_m, flat_r)):
            try:
                x[i] = np.linalg.solve(mi, ri)
            except np.linalg.LinAlgError:
                pass
        x = x.reshape(rhs.shape)
    x[bad] = np.nan
    return x


def _former_system(coef, u):
    if u.shape[1] == 1:
        return np.einsum("pfcj,pkj->pkfc", coef, u[..., None] ** POWERS)
    P, F, C, J = coef.shape
    g = coef.reshape(P, F * C, J) @ (u[:, None, :] ** POWERS[None, :, None])
    return np.moveaxis(g.reshape(P, F, C, -1), 3, 1)


def _former_balance(g, u, theta_ma, checked=True):
    m, rhs = g[..., 1:, 1:], -g[..., 1:, 0]
    if checked:
        a = _former_solve(m, rhs)
    else:   # finite coefficients at finite u: the plain batched solve, unless one is singular
        try:
            a = np.linalg.solve(m, rhs[..., None])[..., 0]
        except np.linalg.LinAlgError:
            a = _former_solve(m, rhs)
    rate = g[..., 0, 0] + np.einsum("pkc,pkc->pk", g[..., 0, 1:], a)
    return rate / (theta_ma * u), a


def _former_linear_fixed_point(d, alpha, beta, kappa, theta_ma):
    alpha, beta, kappa, theta_ma = (np.asarray(x, dtype=float).ravel()
                                    for x in (alpha, beta, kappa, theta_ma))
    coef = _former_laurent_coefficients(d, alpha, beta, kappa, theta_ma)
    tm = theta_ma[:, None]
    grid = np.broadcast_to(GRID, (tm.shape[0], GRID.size))
    g = _former_system(coef, grid)
    vals, _ = _former_balance(g, grid, tm)
    with np.errstate(invalid="ignore"):
        p, i = np.nonzero(np.isfinite(vals[:, :-1]) & np.isfinite(vals[:, 1:])
                          & (vals[:, :-1] * vals[:, 1:] <= 0))
    # B = N / det M with N smooth in theta: a sign change of B across which det M changes sign
    # is a pole of a(theta), not a root (refined, it would converge to the pole and fail the
    # residual test below, as in brentq + residual); drop those brackets up front
    m = g[p[:, None], np.stack([i, i + 1], axis=1), 1:, 1:]
    det = np.linalg.det(np.where(np.isfinite(m), m, 0.0))
    root = det[:, 0] * det[:, 1] > 0
    p, i = p[root], i[root]
    v0, v1 = vals[p, i], vals[p, i + 1]

    def f(x, idx):
        q = p[idx]
        return _former_balance(_former_system(coef[q], x[:, None]), x[:, None], tm[q], False)[0][:, 0]

    from scipy.optimize.elementwise import find_root  # lazy: scipy.optimize costs 0.5 s to import

    with np.errstate(divide="ignore", invalid="ignore"):
        sol = find_root(f, (GRID[i], GRID[i + 1]), args=(np.arange(p.size),),
                        tolerances={"xatol": 0.0, "xrtol": XTOL, "fatol": 0.0, "frtol": 0.0},
                        maxiter=MAX_ITER)
    u, res = sol.x, np.abs(sol.f_x)
    ok = res <= 1e-6 * np.maximum(np.maximum(np.abs(v0), np.abs(v1)), 1e-300) + 1e-12
    dist = np.full(vals.shape, np.inf)
    dist[p[ok], i[ok]] = np.abs(np.log(u[ok]))
    ur = np.full(vals.shape, np.nan)
    ur[p, i] = u
    best = np.argmin(dist, axis=1)
    rows = np.arange(dist.shape[0])
    found = np.isfinite(dist[rows, best])
    u = np.where(found, ur[rows, best], 1.0)[:, None]
    cums = _former_balance(_former_system(coef, u), u, tm, False)[1][:, 0, :]
    cums[~found] = np.nan
    return np.where(found, theta_ma * u[:, 0], np.nan), cums


# ---------------------------------------------------------------- timing
def _grid(n, d):
    a, b = np.meshgrid(np.linspace(0, 1, n), np.linspace(-1, 1, n)[1:], indexing="ij")
    a, b = a.ravel(), b.ravel()
    keep = ~((a == 1) & (b == 1))
    a, b = a[keep], b[keep]
    k = np.full(a.shape, KAPPA[d])
    return a, b, k, numeric.theta_hcs(d, alpha=a, beta=b, kappa=k)


def _time(func, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--n", type=int, default=201)
    args = parser.parse_args(argv)
    print(f"{platform.platform()}, {os.cpu_count()} CPUs, numpy {np.__version__}, load "
          f"{os.getloadavg()}; grid {args.n} x {args.n}, median of {args.repeats}")
    print("\n| dims | points | package [s] | former [s] | speed-up | same failures | "
          "max rel. difference of theta | NaN |")
    print("|---|---:|---:|---:|---:|---|---:|---:|")
    for d in ("HD", "HS"):
        a, b, k, tm = _grid(args.n, d)
        new = linear_fixed_point(d, a, b, k, tm)
        old = _former_linear_fixed_point(d, a, b, k, tm)
        same = np.array_equal(np.isnan(new[0]), np.isnan(old[0]))
        ok = ~np.isnan(new[0])
        diff = np.max(np.abs(new[0][ok] - old[0][ok]) / old[0][ok])
        t_new, t_old = [], []
        for _ in range(args.repeats):   # interleaved
            t_new.append(_time(lambda: linear_fixed_point(d, a, b, k, tm), 1))
            t_old.append(_time(lambda: _former_linear_fixed_point(d, a, b, k, tm), 1))
        tn, to = statistics.median(t_new), statistics.median(t_old)
        print(f"| {d} | {a.size} | {tn:.2f} | {to:.2f} | {to / tn:.1f}x | {same} | "
              f"{diff:.1e} | {int(np.isnan(new[0]).sum())} |")
    a = np.linspace(0, 1, args.n)[:, None]
    b = np.linspace(-1, 1, args.n)[None, :]
    print("\n| registry call, full grid | HD [s] | HS [s] |\n|---|---:|---:|")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in ("theta_hcs", "eta", "k_par"):
            cells = [_time(lambda d=d: numeric.evaluate(name, d, alpha=a, beta=b,
                                                       kappa=KAPPA[d], approx="sonine"),
                           args.repeats) for d in ("HD", "HS")]
            print(f"| `{name}` (sonine) | {cells[0]:.2f} | {cells[1]:.2f} |")


if __name__ == "__main__":
    main()
