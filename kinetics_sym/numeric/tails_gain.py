"""Gain-corrected rotational tail exponent: numeric solution of the implicit balance.

Thesis Article 5 (high-velocity tails). Derivation: :mod:`kinetics_sym.derive.tails_gain`. With
R = K d_r/mu02 (the loss-only gamma_w - 1, generated ``gamma_w_loss_ratio_<dims>``) and the
large-spin ratio r (r = lambda for HD; r^2 = 1 - z u, u = 1 - x^2, x uniform on [0, 1], z =
1 - lambda^2 for HS), gamma_w = 1 + p solves

    p = R (1 - G(p)),   G(p) = E[r^p]   (HD: lambda^p; HS: 2F1(-p/2, 1; 3/2; z)).

p = 0 is always a root. With Lambda_1 = E[-ln r] and delta = R Lambda_1 - 1 the balance is
rewritten exactly as

    H(p) = E[phi(p ln r)] - delta (1 - G(p)) = 0,   phi(t) = e^t - 1 - t >= 0,

which has no cancellation when delta -> 0 (beta -> -1, where both sides of the original form
vanish like 1 + beta). H is convex with H(0) = 0 and H'(0) = -delta Lambda_1, so a root in
(0, R] exists iff delta > 0, and Newton's method started at p = R (where H >= 0) decreases
monotonically to it; a bisection step is taken whenever a Newton step leaves the bracket.

The HS averages are Gauss-Legendre sums on panels graded geometrically towards x = 1 (scale
1/(1 + p z), the boundary layer of r^p) and towards x = 0 (scale lambda); against mpmath they
agree to < 1e-12 (relative) for 1e-8 <= lambda < 1 and 0 <= p <= 1e11 (tests/test_tails_gain.py).
NumPy only.
"""
from __future__ import annotations

import numpy as np

__all__ = ["DELTA_MIN", "QUASI_SMOOTH_Z", "solve_gain_balance", "spin_averages"]

#: delta = R E[-ln r] - 1 below which the root is not resolved in double precision ...
DELTA_MIN = 1e-9
#: ... and z = 1 - lambda^2 below which that is the quasi-smooth limit (root -> its limit)
QUASI_SMOOTH_Z = 1e-8
_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)
_PANELS = 10


def _phi(t):
    """e^t - 1 - t without cancellation (Taylor series for |t| < 0.05)."""
    t = np.asarray(t, dtype=float)
    series = t * t * (1 / 2 + t * (1 / 6 + t * (1 / 24 + t * (1 / 120 + t * (
        1 / 720 + t * (1 / 5040 + t * (1 / 40320 + t / 362880)))))))
    with np.errstate(over="ignore", invalid="ignore"):
        direct = np.expm1(t) - t
    return np.where(np.abs(t) < 0.05, series, direct)


def _hs_ln_r(pz, z, lam):
    """ln r at the quadrature nodes in x in [0, 1] and their weights, shape (..., 352).

    Half x >= 1/2 in s = 1 - x: ln r = log1p(-z s (2 - s))/2; half x <= 1/2: the same, or
    log(lambda^2 + z x^2)/2 where r^2 < 1/2 (no cancellation, also for lambda -> 0).
    """
    k = np.arange(_PANELS + 1) / _PANELS
    b = np.minimum(0.5, 1.0 / (1.0 + pz))[..., None]      # boundary layer at x = 1 (s = 0)
    c = np.minimum(0.5, 0.25 * lam)[..., None]            # feature at x = 0 of width lambda
    s_edges = np.concatenate([np.zeros_like(b), b * (0.5 / b) ** k], axis=-1)   # 0, b .. 1/2
    x_edges = np.concatenate([np.zeros_like(c), c * (0.5 / c) ** k], axis=-1)   # 0, c .. 1/2

    def panels(edges):
        a0, a1 = edges[..., :-1, None], edges[..., 1:, None]
        nodes = 0.5 * (a0 + a1) + 0.5 * (a1 - a0) * _GL_X
        weights = 0.5 * (a1 - a0) * _GL_W
        shape = nodes.shape[:-2] + (-1,)
        return nodes.reshape(shape), weights.reshape(shape)

    s_hi, w_hi = panels(s_edges)
    x_lo, w_lo = panels(x_edges)
    z, lam = z[..., None], lam[..., None]
    ln_hi = 0.5 * np.log1p(-z * s_hi * (2.0 - s_hi))
    q_lo = lam * lam + z * x_lo * x_lo      # r^2, small only if lambda is
    with np.errstate(divide="ignore"):
        ln_lo = 0.5 * np.where(q_lo < 0.5, np.log(q_lo), np.log1p(-z * (1 - x_lo) * (1 + x_lo)))
    return np.concatenate([ln_hi, ln_lo], -1), np.concatenate([w_hi, w_lo], -1)


def spin_averages(dims: str, p, eps):
    """(E[phi(p ln r)], 1 - G(p), E[-ln r r^p]) for p >= 0 and eps = 1 - lambda in [0, 1).

    Broadcasts over ``p`` and ``eps``; E[-ln r] = Lambda_1 is the last entry at p = 0.
    """
    p, eps = np.broadcast_arrays(np.asarray(p, dtype=float), np.asarray(eps, dtype=float))
    if dims == "HD":
        ln_r = np.log1p(-eps)
        t = p * ln_r
        return _phi(t), -np.expm1(t), -ln_r * np.exp(t)
    z = eps * (2.0 - eps)
    ln_r, w = _hs_ln_r(p * z, z, 1.0 - eps)
    t = p[..., None] * ln_r
    return (np.sum(w * _phi(t), -1), np.sum(w * -np.expm1(t), -1),
            np.sum(w * -ln_r * np.exp(t), -1))


def solve_gain_balance(dims: str, R, eps, limit: float, max_iter: int = 200):
    """gamma_w solving gamma - 1 = R (1 - G(gamma - 1)), in (1, 1 + R]; arrays broadcast.

    Parameters
    ----------
    dims : {"HD", "HS"}
    R : array_like
        K d_r/mu02 > 0 (finite; callers map R = inf, no rotational dissipation, to inf).
    eps : array_like
        1 - lambda = bbar/kappa, in (0, 1).
    limit : float
        The quasi-smooth limit 3 + (d_r+2)/(d_t+1), returned where z < QUASI_SMOOTH_Z and
        delta is not resolved.

    Returns
    -------
    gamma : ndarray
        The non-trivial root (thesis Article 5 tails, gain-corrected).

    Raises
    ------
    ValueError
        Where delta <= DELTA_MIN away from the quasi-smooth limit (no root above 1).
    """
    R, eps = np.broadcast_arrays(np.asarray(R, dtype=float), np.asarray(eps, dtype=float))
    lam1 = spin_averages(dims, np.zeros_like(eps), eps)[2]
    delta = R * lam1 - 1.0
    quasi_smooth = (delta <= DELTA_MIN) & (eps * (2.0 - eps) < QUASI_SMOOTH_Z)
    if np.any((delta <= DELTA_MIN) & ~quasi_smooth):
        i = np.flatnonzero((delta <= DELTA_MIN) & ~quasi_smooth)[0]
        raise ValueError(f"the gain-corrected balance has no root above gamma = 1 at R = "
                         f"{R.flat[i]:.6g}, lambda = {1 - eps.flat[i]:.6g} (R E[-ln r] - 1 = "
                         f"{delta.flat[i]:.3g}); use tail_model='loss'")
    ok = ~quasi_smooth
    lo, hi = np.zeros_like(R), R.copy()
    p = R.copy()
    active = ok.copy()
    for _ in range(max_iter):
        if not active.any():
            break
        idx = np.flatnonzero(active)
        pa, da, la = p.flat[idx], delta.flat[idx], lam1.flat[idx]
        phi_m, loss, dloss = spin_averages(dims, pa, eps.flat[idx])
        H = phi_m - da * loss
        dH = la - (1.0 + da) * dloss
        pos = H >= 0
        hi.flat[idx[pos]] = np.minimum(hi.flat[idx[pos]], pa[pos])
        lo.flat[idx[~pos]] = np.maximum(lo.flat[idx[~pos]], pa[~pos])
        with np.errstate(divide="ignore", invalid="ignore"):
            new = pa - H / dH
        l_a, h_a = lo.flat[idx], hi.flat[idx]
        bad = ~np.isfinite(new) | (new <= l_a) | (new >= h_a)
        new = np.where(bad, 0.5 * (l_a + h_a), new)
        new = np.where(H == 0, pa, new)
        done = (np.abs(new - pa) <= 4e-15 * np.maximum(new, 1.0)) | (h_a - l_a <= 4e-15 * h_a)
        p.flat[idx] = new
        active.flat[idx[done]] = False
    return np.where(quasi_smooth, limit, 1.0 + p)
