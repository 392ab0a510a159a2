"""Monte Carlo quadrature of the reduced collision integral (test utility, NumPy only).

An independent route to thesis Eq. (coll_integral_I_cal): sample c1, c2 from phi_M(c), w1, w2
from a (possibly spinning) phi_M(w), sigma uniformly on the unit sphere, apply the reduced
collision rules numerically and average Omega_{d_t} Theta(c12.sigma) (c12.sigma) Delta psi.
"""
import math

import numpy as np

DIMS = {"HD": (2, 1), "HS": (3, 3)}


def _embed(dims, c, w):
    """Return 3-vectors: disks live in the xy-plane and spin about z."""
    n = c.shape[0]
    if dims == "HD":
        c3 = np.zeros((n, 3))
        c3[:, :2] = c
        w3 = np.zeros((n, 3))
        w3[:, 2] = w[:, 0]
        return c3, w3
    return c, w


def _sample_collisions(dims, alpha, beta, kappa, theta, n, seed, X):
    """Random pairs and directions with the reduced collision rules applied (3-vectors)."""
    d_t, d_r = DIMS[dims]
    rng = np.random.default_rng(seed)
    c1 = rng.normal(scale=math.sqrt(0.5), size=(n, d_t))
    c2 = rng.normal(scale=math.sqrt(0.5), size=(n, d_t))
    w0 = np.zeros(d_r)
    w0[-1] = math.sqrt(d_r * X / 2)
    spread = math.sqrt(0.5 * (1 - X))
    w1 = w0 + rng.normal(scale=spread, size=(n, d_r))
    w2 = w0 + rng.normal(scale=spread, size=(n, d_r))
    s = rng.normal(size=(n, d_t))
    s /= np.linalg.norm(s, axis=1, keepdims=True)
    c1, w1 = _embed(dims, c1, w1)
    c2, w2 = _embed(dims, c2, w2)
    s, _ = _embed(dims, s, w1[:, :d_r])
    abar, bbar = (1 + alpha) / 2, kappa / (1 + kappa) * (1 + beta) / 2
    c12 = c1 - c2
    sc = np.einsum("ij,ij->i", s, c12)
    w12 = (w1 + w2) / 2
    q = (abar * sc)[:, None] * s + bbar * (c12 - sc[:, None] * s
                                           - 2 * math.sqrt(theta / kappa) * np.cross(s, w12))
    c1p = c1 - q
    w1p = w1 - np.cross(s, q) / math.sqrt(kappa * theta)
    omega = 2 * math.pi ** (d_t / 2) / math.gamma(d_t / 2)
    rate = omega * np.where(sc > 0, sc, 0.0)
    return (c1, c2, w1, w2, c1p, w1p), rate


def _invariants(c, w):
    return (np.einsum("ij,ij->i", c, c), np.einsum("ij,ij->i", w, w),
            np.einsum("ij,ij->i", c, w))


def sample_integrand(dims, psi, alpha, beta, kappa, theta, n=2_000_000, seed=0, X=0.0,
                     weight=None):
    """Samples of the integrand of I[psi]; returns (mean, standard error).

    psi(c_sq, w_sq, c_dot_w) acts on particle 1; weight(c_sq, w_sq, c_dot_w) multiplies both
    particles' Maxwellians (a Sonine factor), if given.
    """
    (c1, c2, w1, w2, c1p, w1p), rate = _sample_collisions(dims, alpha, beta, kappa, theta, n,
                                                          seed, X)
    values = rate * (psi(*_invariants(c1p, w1p)) - psi(*_invariants(c1, w1)))
    if weight is not None:
        values = values * weight(*_invariants(c1, w1)) * weight(*_invariants(c2, w2))
    return values.mean(), values.std(ddof=1) / math.sqrt(n)


def mean_spin_rate(dims, alpha, beta, kappa, theta, X, n=2_000_000, seed=0):
    """Monte Carlo of I[w . w0]/|w0|^2 (the zeta_Omega integral) with a mean spin w0."""
    d_r = DIMS[dims][1]
    w0_norm = math.sqrt(d_r * X / 2)
    (_, _, w1, _, _, w1p), rate = _sample_collisions(dims, alpha, beta, kappa, theta, n, seed, X)
    w0_3 = np.zeros(3)
    w0_3[2] = w0_norm   # the last spin component is z for disks and for spheres
    values = rate * ((w1p - w1) @ w0_3) / w0_norm**2
    return values.mean(), values.std(ddof=1) / math.sqrt(n)
