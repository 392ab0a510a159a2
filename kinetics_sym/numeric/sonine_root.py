"""Vectorised HCS fixed point of the linear rough Sonine scheme (Article 5 truncation).

The first-order Sonine truncation of Article 5 (phi = phi_M [1 + a20 Psi_20 + a02 Psi_02 +
a11 Psi_11 (+ a00_1 Psi_00^(1), spheres)]) gives, in the consistent ``"linear"`` scheme
(:func:`kinetics_sym.derive.rough_sonine.rough_evolution`), right-hand sides that at fixed
(alpha, beta, kappa) are

* affine in the cumulants a = (a20, a02, a11[, a00_1]), and
* Laurent polynomials in theta with powers -2..2 (numerators quadratic in theta over theta^0,
  theta^1 or theta^2; ``tests/test_sonine_vectorised.py`` checks the generated code against it).

So one call of each generated function ``rhs_linear_{HD,HS}_*`` on 3 theta nodes (the 3 powers
of its numerator over its power of theta, :func:`power_windows`; 5 nodes otherwise) x (1 + n)
cumulant columns (a = 0 and the unit vectors e_c) gives, per parameter point, the coefficient
tensor C[f, c, j] (exact up to rounding) with, for u = theta / theta_MA,

    rhs_f(theta, a) = sum_j u^j (C[f, 0, j] + sum_c C[f, c, j] a_c).

The cumulant system M(theta) a = -b(theta) and the theta balance
B(theta) = rhs_theta(theta, a(theta)) / theta (d ln theta/ds, zero at the HCS) then cost a few
array operations for any number of theta values and parameter points.

Root selection. By the Schur complement, det g(theta) = det M(theta) * theta * B(theta) for the
full (1 + n) x (1 + n) system g; each entry is a Laurent polynomial, so det g u^(2 (1 + n)) is a
polynomial of degree 4 (1 + n) whose coefficients :func:`determinant_polynomial` computes once
per point (Laplace expansion, exact up to rounding). Its signs on the grid
theta_MA * logspace(-1.5, 1.5, 121) (Horner: no linear solve per grid point) give the brackets
(for fewer than :data:`POLYNOMIAL_SCAN_MIN` points, det g is LAPACK's on the grid: same signs).
A bracket that holds a root of det M as well (a pole of a(theta), where B need not vanish)
fails the residual test below, as in the former scalar scan + ``brentq``. The brackets are
refined together on B itself by ``scipy.optimize.elementwise.find_root`` (vectorised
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
import itertools

import numpy as np

__all__ = [
    "GRID",
    "NODES",
    "POWERS",
    "XTOL",
    "balance",
    "determinant_polynomial",
    "laurent_coefficients",
    "power_windows",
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
#: theta / theta_MA nodes of a 3-power window (the grid ends and its middle)
NODES_3 = np.logspace(-1.5, 1.5, 3)
_FROM_NODES_3 = [np.linalg.inv(NODES_3[:, None] ** POWERS[None, j:j + 3]) for j in range(3)]
#: relative bracket width at which the root refinement stops
XTOL = 1e-14
MAX_ITER = 200
#: from this many points on, the brackets come from :func:`determinant_polynomial`
POLYNOMIAL_SCAN_MIN = 64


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
    One call per generated function, on arrays of shape (P, K, 1 + n): K = 3 theta nodes for
    a function whose powers lie in a window of 3 (:func:`power_windows`), else the 5 of
    :data:`NODES`.
    """
    funcs = rhs_functions(d)
    windows = power_windows(d)
    out = np.zeros((np.asarray(theta_ma).size, len(funcs), len(funcs), POWERS.size))
    for i, (f, j0) in enumerate(zip(funcs, windows)):
        if j0 is None:
            out[:, i] = _node_fit(f, len(funcs), alpha, beta, kappa, theta_ma, NODES, _FROM_NODES)
        else:
            out[:, i, :, j0:j0 + 3] = _node_fit(f, len(funcs), alpha, beta, kappa, theta_ma,
                                                NODES_3, _FROM_NODES_3[j0])
    return out


def _node_fit(f, m, alpha, beta, kappa, theta_ma, nodes, from_nodes):
    """Coefficients (P, m, len(nodes)) of ``f`` per column (a = 0, e_1, ...) from its values at
    theta_MA * nodes."""
    t = np.asarray(theta_ma, dtype=float).reshape(-1, 1, 1)
    # parameters (P, 1, 1), theta (P, K, 1), cumulants (1, 1, m): the sub-expressions of the
    # parameters alone are computed once per point, not once per node and column
    if t.size == 1:   # one point: scalar parameters, the cheapest generated-code path
        args = [float(np.asarray(x, dtype=float).ravel()[0]) for x in (alpha, beta, kappa)]
    else:
        args = [np.asarray(x, dtype=float).reshape(-1, 1, 1) for x in (alpha, beta, kappa)]
    args.append(t * nodes[:, None])
    args += [c.reshape(1, 1, -1) for c in np.eye(m)[1:]]
    vals = np.array(np.broadcast_to(f(*args), (t.shape[0], nodes.size, m)))
    vals[..., 1:] -= vals[..., :1]
    return np.einsum("jk,pkc->pcj", from_nodes, vals)


@functools.cache
def power_windows(d: str) -> tuple:
    """Per generated function: the index j0 of its 3-power window POWERS[j0:j0 + 3], or None.

    Each right-hand side is a numerator quadratic in theta over theta^0, theta^1 or theta^2
    (module docstring), so 3 of the 5 Laurent coefficients carry it. Which 3 is read off, once
    per geometry, from the 5-node fit at 4 fixed random points: the powers whose coefficients
    exceed 1e-9 of the function's largest are kept. A function whose kept powers do not fit in
    3 consecutive ones keeps all 5 nodes (None).
    """
    funcs = rhs_functions(d)
    rng = np.random.default_rng(2024)
    a, b, k = rng.uniform(0.3, 1, 4), rng.uniform(-0.5, 1, 4), rng.uniform(0.1, 0.6, 4)
    tm = rng.uniform(0.3, 3, 4)
    out = []
    for f in funcs:
        c = np.abs(_node_fit(f, len(funcs), a, b, k, tm, NODES, _FROM_NODES))
        used = np.flatnonzero(c.max(axis=(0, 1)) > 1e-9 * c.max())
        j0 = min(int(used.min()), POWERS.size - 3) if used.size else 0
        out.append(j0 if used.size and used.max() < j0 + 3 else None)
    return tuple(out)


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


def determinant_polynomial(coef):
    """det of the full (1 + n) x (1 + n) system g(u) as a polynomial, for every point.

    coef: (P, 1 + n, 1 + n, 5) from :func:`laurent_coefficients`. Each entry of g is a Laurent
    polynomial in u of powers -2..2, so det g (u) u^(2 m), m = 1 + n, is a polynomial of degree
    4 m. Its coefficients, shape (4 m + 1, P), lowest power first, come from a Laplace expansion
    along the rows with every minor computed once (80 polynomial products for m = 5). By the
    Schur complement, det g = det M (g_00 + g_0 . a(u)) = det M * theta * B(u) (see
    :func:`balance`), so its positive-u roots are the HCS candidates, whatever the sign of
    det M.
    """
    P, m = coef.shape[:2]
    entries = np.ascontiguousarray(np.moveaxis(coef, 0, -1))   # (m, m, 5, P): points last
    minors = {(): np.ones((1, P))}          # minors of the last k rows, keyed by their columns
    for k in range(1, m + 1):
        row, new = m - k, {}
        for cols in itertools.combinations(range(m), k):
            acc = None
            for i, c in enumerate(cols):
                term = _times(entries[row, c], minors[cols[:i] + cols[i + 1:]])
                if acc is None:
                    acc = term
                elif i % 2:
                    acc -= term
                else:
                    acc += term
            new[cols] = acc
        minors = new
    return minors[tuple(range(m))]


def _times(entry, poly):
    """Product of polynomials with coefficients entry (J, P) and poly (L, P)."""
    out = np.zeros((poly.shape[0] + entry.shape[0] - 1, poly.shape[1]))
    for j in range(entry.shape[0]):
        out[j:j + poly.shape[0]] += entry[j] * poly
    return out


def _horner(c, u):
    """Polynomials with coefficients c (L, P) at u (K,): shape (P, K)."""
    val = np.repeat(c[-1][None, :], u.size, axis=0)
    for j in range(c.shape[0] - 2, -1, -1):
        val *= u[:, None]
        val += c[j]
    return val.T


def linear_fixed_point(d, alpha, beta, kappa, theta_ma):
    """HCS (theta, a) of the linear scheme for 1-D parameter arrays of length P.

    Returns theta (P,) and the cumulants a (P, n) in :func:`rhs_functions` order, NaN at the
    points where no root is found (the caller reports them). Pidduck points (alpha = beta = 1)
    are not special-cased here.
    """
    alpha, beta, kappa, theta_ma = (np.asarray(x, dtype=float).ravel()
                                    for x in (alpha, beta, kappa, theta_ma))
    coef = laurent_coefficients(d, alpha, beta, kappa, theta_ma)
    tm = theta_ma[:, None]
    on_grid = None                            # B on the grid, where it is computed anyway
    if coef.shape[0] < POLYNOMIAL_SCAN_MIN:   # a few points: LAPACK det on the grid is cheaper
        grid = np.broadcast_to(GRID, (coef.shape[0], GRID.size))
        g = _system(coef, grid)
        finite = np.isfinite(g).all(axis=(1, 2, 3))
        vals = np.linalg.det(np.where(finite[:, None, None, None], g, 0.0))
        on_grid = _balance(g, grid, tm)[0]
    else:
        poly = determinant_polynomial(coef)
        finite = np.isfinite(poly).all(axis=0)
        poly[:, ~finite] = 0.0
        vals = _horner(poly, GRID)      # det g (u) u^(2m): the sign of theta det M B
    vals[~finite] = np.nan
    with np.errstate(invalid="ignore"):
        p, i = np.nonzero(vals[:, :-1] * vals[:, 1:] <= 0)
    # a root of det g where det M = 0 too is a pole of a(theta) and B, not an HCS: refined on B
    # it fails the residual test below
    if p.size == 0:
        nan = np.full(theta_ma.shape, np.nan)
        return nan, np.full((nan.size, coef.shape[1] - 1), np.nan)
    if on_grid is None:
        ends = np.stack([GRID[i], GRID[i + 1]], axis=1)
        on_grid = np.full(vals.shape, np.nan)
        on_grid[p[:, None], np.stack([i, i + 1], axis=1)] = _balance(
            _system(coef[p], ends), ends, tm[p], True)[0]
    v0, v1 = on_grid[p, i], on_grid[p, i + 1]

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
    found = np.isfinite(dist[rows, best])
    u = np.where(found, ur[rows, best], 1.0)[:, None]
    cums = _balance(_system(coef, u), u, tm, False)[1][:, 0, :]
    cums[~found] = np.nan
    return np.where(found, theta_ma * u[:, 0], np.nan), cums
