"""Collision rules of the inelastic rough hard-sphere (IRHS) model, thesis Sec. "Collisional models".

Direct rules, thesis Eq. (coll_rules_IRHS):
    v_{1,2}' = v_{1,2} -+ Q/m,   omega_{1,2}' = omega_{1,2} - (sigma/(2I)) sigma_hat x Q,
    Q/m = abar (s.v12) s + bbar [v12 - (s.v12) s - s x S12],   S12 = sigma (omega_1 + omega_2)/2,
with abar = (1+alpha)/2 and bbar = kappa/(1+kappa) (1+beta)/2 (Eq. red_coef_rest). Restituting
rules replace (abar, bbar) by (abar/alpha, bbar/beta) (Eq. coll_rules_IRHS_rest). EHS
(alpha=1, beta=-1), IHS (beta=-1) and Pidduck (alpha=beta=1) are parameter values, not code.

Units: m = sigma = 1, so I = kappa/4. Hard disks are embedded in 3D with v = (v_x, v_y, 0) and
omega = (0, 0, omega_z), so that the same cross products serve both models.

Reduced variables c = v/v_th, w = omega/omega_th (v_th^2 = 2T_t/m, omega_th^2 = 2T_r/I) turn the
rules into c1' = c1 - q, w_{1,2}' = w_{1,2} - (kappa theta)^(-1/2) s x q with
q = abar (s.c12) s + bbar [c12 - (s.c12) s - 2 (theta/kappa)^(1/2) s x W12], W12 = (w1+w2)/2.
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.symbols import alpha, beta, kappa

__all__ = ["cross", "dot", "direct_collision", "restituting_collision", "reduced_collision",
           "energy_change", "coefficient_pair"]


def cross(a, b):
    """Cross product of two 3-sequences (works for sympy objects and ring elements)."""
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    """Scalar product of two equal-length sequences."""
    out = 0
    for x, y in zip(a, b):
        out = out + x * y
    return out


def coefficient_pair(restituting: bool = False):
    """(abar, bbar) of the direct rules, or (abar/alpha, bbar/beta) of the restituting ones."""
    abar = (1 + alpha) / 2
    bbar = kappa / (1 + kappa) * (1 + beta) / 2
    if restituting:
        return abar / alpha, bbar / beta
    return abar, bbar


def _impulse(v1, v2, w1, w2, s, abar, bbar):
    v12 = [a - b for a, b in zip(v1, v2)]
    s12 = [(a + b) / 2 for a, b in zip(w1, w2)]  # sigma = 1
    sv = dot(s, v12)
    sxs = cross(s, s12)
    return [abar * sv * si + bbar * (vi - sv * si - xi) for vi, si, xi in zip(v12, s, sxs)]


def _apply(v1, v2, w1, w2, s, abar, bbar):
    q = _impulse(v1, v2, w1, w2, s, abar, bbar)
    i_mom = kappa / 4
    sxq = cross(s, q)
    v1p = [a - b for a, b in zip(v1, q)]
    v2p = [a + b for a, b in zip(v2, q)]
    w1p = [a - b / (2 * i_mom) for a, b in zip(w1, sxq)]
    w2p = [a - b / (2 * i_mom) for a, b in zip(w2, sxq)]
    return v1p, v2p, w1p, w2p


def direct_collision(v1, v2, w1, w2, s):
    """Post-collisional (v1', v2', w1', w2') of the direct rules, thesis Eq. (coll_rules_IRHS).

    All arguments are 3-sequences (disks: v_z = 0, omega_x = omega_y = 0); ``s`` is sigma-hat,
    pointing from particle 1 to particle 2.
    """
    return _apply(v1, v2, w1, w2, s, *coefficient_pair())


def restituting_collision(v1, v2, w1, w2, s):
    """Pre-collisional (v1'', ...) of the restituting rules, thesis Eq. (coll_rules_IRHS_rest)."""
    return _apply(v1, v2, w1, w2, s, *coefficient_pair(restituting=True))


def reduced_collision(c1, c2, w1, w2, s, abar, bbar, sqrt_theta_over_kappa, inv_sqrt_kappa_theta):
    """Direct rules in reduced variables (c, w); returns (c1', c2', w1', w2').

    The coefficients are passed explicitly so that the moment engine can keep them as polynomial
    generators (``sqrt_theta_over_kappa`` = (theta/kappa)^(1/2), ``inv_sqrt_kappa_theta`` =
    (kappa theta)^(-1/2)).
    """
    c12 = [a - b for a, b in zip(c1, c2)]
    w12 = [(a + b) / 2 for a, b in zip(w1, w2)]
    sc = dot(s, c12)
    sxw = cross(s, w12)
    q = [abar * sc * si + bbar * (ci - sc * si - 2 * sqrt_theta_over_kappa * xi)
         for ci, si, xi in zip(c12, s, sxw)]
    sxq = cross(s, q)
    c1p = [a - b for a, b in zip(c1, q)]
    c2p = [a + b for a, b in zip(c2, q)]
    w1p = [a - inv_sqrt_kappa_theta * b for a, b in zip(w1, sxq)]
    w2p = [a - inv_sqrt_kappa_theta * b for a, b in zip(w2, sxq)]
    return c1p, c2p, w1p, w2p


def energy_change(v1, v2, w1, w2, s):
    """Energy change E' - E of one collision (m = sigma = 1), derived form.

    E' - E = -(1-alpha^2)/4 (s.v12)^2 - kappa/(1+kappa) (1-beta^2)/4 |g_t|^2, where
    g_t = s x (s x v12 + S12) is the tangential contact velocity (up to sign) and
    S12 = (omega_1 + omega_2)/2. Thesis Eq. (conservation_energy_IRHS) prints 2 S12 in place of
    S12: a misprint (see docs/discrepancies.md and tests/test_collision_rules.py).
    """
    v12 = [a - b for a, b in zip(v1, v2)]
    s12 = [(a + b) / 2 for a, b in zip(w1, w2)]
    inner = [a + b for a, b in zip(cross(s, v12), s12)]
    outer = cross(s, inner)
    return (-(1 - alpha**2) / 4 * dot(s, v12) ** 2
            - kappa / (1 + kappa) * (1 - beta**2) / 4 * dot(outer, outer))
