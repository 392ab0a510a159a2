"""Pair update of the DSMC kernel: collision constants, sigma from the kernel, the IRHS rule.

Collision rule (thesis Sec. IRHS, Eqs. ``coll_rules_IRHS`` and ``red_coef_rest``), in units
m = sigma = 1 so that I = kappa/4::

    Q/m   = abar (sigma.v12) sigma + bbar [v12 - (sigma.v12) sigma - sigma x S12]
    v1,2' = v1,2 -/+ Q/m,     w1,2' = w1,2 - (2/kappa) sigma x Q
    abar  = (1+alpha)/2,      bbar = kappa/(1+kappa) (1+beta)/2,  S12 = (w1+w2)/2

Sigma given g = v1 - v2 is sampled from the kernel's law Theta(g.sigma)(g.sigma)/(beta_1 |g|)
(see :mod:`kinetics_sym.dsmc.collisions` for the acceptance that goes with it).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["SIGMA_NORM", "CollisionModel", "collide_block", "sigma_from_uniform"]

#: beta_1 = int_{sigma.g_hat>0} (sigma.g_hat) d sigma = pi^((d-1)/2)/Gamma((d+1)/2)
SIGMA_NORM = {2: 2.0, 3: math.pi}


class CollisionModel:
    """Constants of the IRHS collision rule for one (dims, alpha, beta, kappa).

    Parameters
    ----------
    d_t, d_r : int
        Translational and rotational degrees of freedom (2, 1) or (3, 3).
    alpha, beta, kappa : float
        Coefficients of normal and tangential restitution and reduced moment of inertia.
        ``beta = -1`` is the smooth model: no rotational arrays are carried.
    """

    def __init__(self, d_t: int, d_r: int, alpha: float, beta: float, kappa: float):
        self.d_t, self.d_r = int(d_t), int(d_r)
        self.alpha, self.beta, self.kappa = float(alpha), float(beta), float(kappa)
        self.smooth = self.beta == -1.0
        self.abar = 0.5 * (1.0 + self.alpha)
        self.bbar = self.kappa / (1.0 + self.kappa) * 0.5 * (1.0 + self.beta)
        self.inertia = 0.25 * self.kappa
        self.spin_factor = 2.0 / self.kappa  # sigma/(2I) with sigma = 1


_Z_LEVELS = float(2 ** 26)


def sigma_from_uniform(g: np.ndarray, gn: np.ndarray, a: np.ndarray, d_t: int):
    """Collision directions with law (g.sigma)/(beta_1 |g|) on g.sigma > 0, and g.sigma.

    Parameters
    ----------
    g : ndarray (d_t, n)
        Relative velocities v_i - v_j.
    gn : ndarray (n,)
        |g| (> 0).
    a : ndarray (n,)
        One uniform in [0, 1) per pair (see the module docstring for its use).

    Returns
    -------
    sigma : ndarray (d_t, n)
        Unit vectors with sigma.g > 0.
    vn : ndarray (n,)
        sigma.g (> 0).
    """
    n = a.shape[0]
    sig = np.empty((d_t, n))
    if d_t == 2:
        s = a * 2.0
        s -= 1.0
        c = s * s
        np.subtract(1.0, c, out=c)
        np.sqrt(c, out=c)
        cg, sg = c / gn, s / gn
        np.multiply(cg, g[0], out=sig[0])
        sig[0] -= sg * g[1]
        np.multiply(cg, g[1], out=sig[1])
        sig[1] += sg * g[0]
        c *= gn
        return sig, c
    t = a * _Z_LEVELS
    z = np.floor(t)
    t -= z  # 27-bit azimuth fraction, independent of the 26-bit z bin
    z *= 2.0 / _Z_LEVELS
    z += 1.0 / _Z_LEVELS - 1.0
    u = sig  # u uniform on the sphere, then h = g + |g| u = |g| (g_hat + u)
    np.multiply(t, 2.0 * math.pi, out=u[0])
    np.cos(u[0], out=u[0])
    np.multiply(u[0], u[0], out=u[1])
    np.subtract(1.0, u[1], out=u[1])
    np.sqrt(u[1], out=u[1])
    t -= 0.5
    np.copysign(u[1], -t, out=u[1])  # sin(2 pi f) >= 0 iff f <= 1/2
    np.multiply(z, z, out=u[2])
    np.subtract(1.0, u[2], out=u[2])
    np.sqrt(u[2], out=u[2])
    u[:2] *= u[2]
    u[2] = z
    u *= gn
    u += g
    hn = np.sqrt(np.einsum("ij,ij->j", u, u))
    bad = hn < 1e-8 * gn  # u = -g_hat (probability ~2^-50): use sigma = g_hat
    if bad.any():
        u[:, bad] = 2.0 * g[:, bad]
        hn[bad] = 2.0 * gn[bad]
    u /= hn
    hn *= 0.5
    return u, hn


def collide_block(model: CollisionModel, xi: np.ndarray, xj: np.ndarray, sig: np.ndarray,
                   vn: np.ndarray) -> None:
    """Apply the IRHS rule in place to gathered component blocks ``xi``, ``xj`` (k, n).

    Pairs must be disjoint; ``vn`` = sigma.v12 > 0.
    """
    d_t = model.d_t
    a, b = model.abar, model.bbar
    v1, v2 = xi[:d_t], xj[:d_t]
    if model.smooth:
        q = sig * (vn * a)
    else:
        g = v1 - v2
        w1, w2 = xi[d_t:], xj[d_t:]
        s12 = w1 + w2
        s12 *= 0.5
        # q = (a - b) vn sigma + b (v12 - sigma x S12)
        if d_t == 2:
            s = s12[0]
            g[0] -= sig[1] * s
            g[1] += sig[0] * s
        else:
            g[0] -= sig[1] * s12[2] - sig[2] * s12[1]
            g[1] -= sig[2] * s12[0] - sig[0] * s12[2]
            g[2] -= sig[0] * s12[1] - sig[1] * s12[0]
        g *= b
        q = sig * (vn * (a - b))
        q += g
        k = model.spin_factor
        if d_t == 2:
            sxq = sig[0] * q[1]
            sxq -= sig[1] * q[0]
            sxq *= k
            w1[0] -= sxq
            w2[0] -= sxq
        else:
            sxq = np.empty_like(q)
            np.multiply(sig[1], q[2], out=sxq[0])
            sxq[0] -= sig[2] * q[1]
            np.multiply(sig[2], q[0], out=sxq[1])
            sxq[1] -= sig[0] * q[2]
            np.multiply(sig[0], q[1], out=sxq[2])
            sxq[2] -= sig[1] * q[0]
            sxq *= k
            w1 -= sxq
            w2 -= sxq
    v1 -= q
    v2 += q
