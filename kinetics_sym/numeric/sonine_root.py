"""Vectorised HCS fixed point of the linear rough Sonine scheme (Article 5 truncation).

The first-order Sonine truncation of Article 5 (phi = phi_M [1 + a20 Psi_20 + a02 Psi_02 +
a11 Psi_11 (+ a00_1 Psi_00^(1), spheres)]) gives, in the consistent ``"linear"`` scheme
(:func:`kinetics_sym.derive.rough_sonine.rough_evolution`), right-hand sides that at fixed
(alpha, beta, kappa) are

* affine in the cumulants a = (a20, a02, a11[, a00_1]), and
* Laurent polynomials in theta with powers -2..2 (numerators quadratic in theta over theta^0,
  theta^1 or theta^2; ``tests/test_sonine_vectorised.py`` checks the generated code against it).

So one call of each generated function ``rhs_linear_{HD,HS}_*`` on 5 theta nodes x (1 + n)
cumulant columns (a = 0 and the unit vectors e_c) gives, per parameter point, the coefficient
tensor C[f, c, j] (exact up to rounding) with, for u = theta / theta_MA,

    rhs_f(theta, a) = sum_j u^j (C[f, 0, j] + sum_c C[f, c, j] a_c).

The cumulant system M(theta) a = -b(theta) and the theta balance
B(theta) = rhs_theta(theta, a(theta)) / theta (d ln theta/ds, zero at the HCS) then cost a few
array operations for any number of theta values and parameter points.

Root selection (as the former scalar scan + ``brentq``): B on the grid
theta_MA * logspace(-1.5, 1.5, 121); each sign change is a bracket. B = N / det M with N smooth,
so a bracket across which det M also changes sign holds a pole of a(theta), not a root, and is
dropped (the scalar solver converged to the pole there and rejected it by its residual). The
other brackets are refined together by ``scipy.optimize.elementwise.find_root`` (vectorised
Chandrupatla: inverse quadratic interpolation or bisection) to a relative width of 1e-14; a
refined point with |B| > 1e-6 max(|B| at the bracket ends) + 1e-12 is rejected. Per point the
root closest to theta_MA in log theta is returned.

>>> from kinetics_sym.numeric import theta_hcs
>>> th_ma = theta_hcs("HD", alpha=0.9, beta=0.0, kappa=0.5)
>>> th, a = linear_fixed_point("HD", [0.9], [0.0], [0.5], [th_ma])
>>> round(float(th[0]), 6), a.shape
(0.446146, (1, 3))
"""
from __future__ import annotations

import functools
import importlib

import numpy as np

__all__ = [
    "GRID",
    "NODES",
    "POWERS",
    "XTOL",
    "balance",
    "laurent_coefficients",
    "linear_fixed_point",
    "rhs_functions",
]

#: theta / theta_MA scanned for sign changes of the balance
GRID = np.logspace(-1.5, 1.5, 121)
#: powers of theta in the linear-scheme right-hand sides
POWERS = np.arange(-2, 3)
#: theta / theta_MA nodes of the coefficient fit: the grid ends and quartiles (no extrapolation)
NODES = np.logspace(-1.5, 1.5, POWERS.size)
_FROM_NODES = np.linalg.inv(NODES[:, None] ** POWERS[None, :])
#: relative bracket width at which the root refinement stops
XTOL = 1e-14
MAX_ITER = 200


@functools.cache
def rhs_functions(d: str, variant: str = "linear") -> tuple:
    """Generated ``rhs_{variant}_{d}_{theta, a20, a02, a11[, a00_1]}`` functions, in that order."""
    g = importlib.import_module("kinetics_sym.generated.sonine_hcs")
    names = ("theta", "a20", "a02", "a11") + (("a00_1",) if d == "HS" else ())
    return tuple(getattr(g, f"rhs_{variant}_{d}_{n}") for n in names)


def laurent_coefficients(d, alpha, beta, kappa, theta_ma):
    """Coefficients C, shape (P, 1 + n, 1 + n, 5), of the linear-scheme right-hand sides.

    Axis 1: function (theta, then the n cumulant equations); axis 2: column (0: a = 0, c: the
    coefficient of the c-th cumulant); axis 3: power u^j, j = -2..2, u = theta / theta_MA.
    One call per generated function, on arrays of shape (P, 5, 1 + n).
    """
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


def _solve(m, rhs):
    """Batched m x = rhs; NaN where a matrix is singular or not finite."""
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


def _system(coef, u):
    """g (P, K, 1 + n, 1 + n): coefficient of column c in rhs_f at u; coef (P, ...), u (P, K)."""
    if u.shape[1] == 1:
        return np.einsum("pfcj,pkj->pkfc", coef, u[..., None] ** POWERS)
    P, F, C, J = coef.shape
    g = coef.reshape(P, F * C, J) @ (u[:, None, :] ** POWERS[None, :, None])
    return np.moveaxis(g.reshape(P, F, C, -1), 3, 1)


def _balance(g, u, theta_ma, checked=True):
    m, rhs = g[..., 1:, 1:], -g[..., 1:, 0]
    if checked:
        a = _solve(m, rhs)
    else:   # finite coefficients at finite u: the plain batched solve, unless one is singular
        try:
            a = np.linalg.solve(m, rhs[..., None])[..., 0]
        except np.linalg.LinAlgError:
            a = _solve(m, rhs)
    rate = g[..., 0, 0] + np.einsum("pkc,pkc->pk", g[..., 0, 1:], a)
    return rate / (theta_ma * u), a


def balance(coef, u, theta_ma):
    """Theta balance B = rhs_theta(theta, a(theta)) / theta and the cumulants a(theta).

    coef: (P, 1 + n, 1 + n, 5) from :func:`laurent_coefficients`; u: (P, K) values of
    theta / theta_MA; theta_ma: (P, 1). Returns B (P, K) and a (P, K, n).
    """
    return _balance(_system(coef, u), u, theta_ma)


def linear_fixed_point(d, alpha, beta, kappa, theta_ma):
    """HCS (theta, a) of the linear scheme for 1-D parameter arrays of length P.

    Returns theta (P,) and the cumulants a (P, n) in :func:`rhs_functions` order. Raises
    ValueError naming the first point where no root is found. Pidduck points (alpha = beta = 1)
    are not special-cased here.
    """
    alpha, beta, kappa, theta_ma = (np.asarray(x, dtype=float).ravel()
                                    for x in (alpha, beta, kappa, theta_ma))
    coef = laurent_coefficients(d, alpha, beta, kappa, theta_ma)
    tm = theta_ma[:, None]
    grid = np.broadcast_to(GRID, (tm.shape[0], GRID.size))
    g = _system(coef, grid)
    vals, _ = _balance(g, grid, tm)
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
        return _balance(_system(coef[q], x[:, None]), x[:, None], tm[q], False)[0][:, 0]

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
    missing = np.nonzero(~np.isfinite(dist[rows, best]))[0]
    if missing.size:
        j = missing[0]
        raise ValueError(f"no Sonine HCS theta found near theta_MA={theta_ma[j]:.6g} for "
                         f"alpha={float(alpha[j])}, beta={float(beta[j])}, "
                         f"kappa={float(kappa[j])}")
    u = ur[rows, best][:, None]
    return theta_ma * u[:, 0], _balance(_system(coef, u), u, tm, False)[1][:, 0, :]
