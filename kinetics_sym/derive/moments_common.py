"""Pieces shared by the routes of the collisional-moment engine (:mod:`.moments`).

Every route expands the integrand of the reduced collisional integral in a polynomial ring over
QQ whose last generators are the collision parameters :data:`PARAMS`: abar, bbar,
s = (theta/kappa)^(1/2), t = (kappa theta)^(-1/2), rho = (1 - X)^(1/2) (thermal part of the spin
with a mean spin) and lam (the mean-spin amplitude). After the Gaussian averages each parameter
monomial is mapped back to SymPy (:func:`param_values`, :func:`lam_weight`, :func:`assemble`).

Mean spin: the direction of Omega_bar is averaged over the sphere (equivalent to averaging sigma
for rotationally invariant psi) by replacing w0 with lam*z, z ~ N(0, 1/2), and mapping lam^(2k) to
|w0|^(2k) Gamma(d_r/2)/Gamma(d_r/2+k), |w0|^2 = d_r X/2, so that <w^2> = d_r/2 still holds.
"""
from __future__ import annotations

from collections import defaultdict
from fractions import Fraction
from functools import lru_cache

import sympy as sp

from kinetics_sym.symbols import X, alpha_bar, beta_bar, d_r, d_t, kappa, theta

__all__ = ["PARAMS", "HALF", "param_values", "lam_weight", "lin_combine", "eps_reduction",
           "assemble"]

PARAMS = ("ab", "bb", "s", "t", "rho", "lam")
HALF = Fraction(1, 2)


def param_values(mean_spin: bool):
    """Values of the parameter generators :data:`PARAMS` (``lam`` is replaced by
    :func:`lam_weight` when the expectation is assembled)."""
    return {"ab": alpha_bar, "bb": beta_bar, "s": sp.sqrt(theta / kappa),
            "t": 1 / sp.sqrt(kappa * theta), "rho": sp.sqrt(1 - X) if mean_spin else 1,
            "lam": sp.Integer(1)}


def lam_weight(k2: int):
    """Factor replacing lam**k2 (direction average of the mean spin, see module notes)."""
    if k2 % 2:
        return sp.Integer(0)
    k = k2 // 2
    return (d_r * X / 2) ** k / sp.rf(d_r / 2, k)


def lin_combine(x: dict, y: dict, c):
    """x + c y for vectors given as {index: ring coefficient}."""
    out = dict(x)
    for k, v in y.items():
        out[k] = out.get(k, 0) + c * v
    return out


@lru_cache(maxsize=None)
def eps_reduction(eps_mono: tuple, eps_pairs: tuple, wick_pairs: tuple) -> tuple:
    """Replace a product of planar cross products by scalar products.

    Returns ((delta exponents over ``wick_pairs``, coefficient), ...); an odd number of cross
    products averages to zero (parity).
    """
    factors = [eps_pairs[i] for i, e in enumerate(eps_mono) for _ in range(e)]
    if len(factors) % 2:
        return ()
    index = {p: i for i, p in enumerate(wick_pairs)}
    terms = {(0,) * len(wick_pairs): 1}
    for (a, b), (c, d) in zip(factors[0::2], factors[1::2]):
        new: dict = defaultdict(int)
        for mono, coeff in terms.items():
            for (x, y), (u, v), sign in (((a, c), (b, d), 1), ((a, d), (b, c), -1)):
                m = list(mono)
                m[index[(min(x, y), max(x, y))]] += 1
                m[index[(min(u, v), max(u, v))]] += 1
                new[tuple(m)] += sign * coeff
        terms = {k: v for k, v in new.items() if v}
    return tuple(terms.items())


def assemble(acc: dict, mean_spin: bool, hs: bool):
    """SymPy expression of Omega_{d_t} E[...] from buckets {(param monomial, has_rt): {(i, j): c}}
    (coefficient c of n_t**i n_u**j)."""
    if hs:
        n_t, n_u, dt_val, dr_val = 2, 1, sp.Integer(3), sp.Integer(3)
    else:
        n_t, n_u, dt_val, dr_val = d_t - 1, d_r - d_t + 1, d_t, d_r
    vals = param_values(mean_spin)
    rt = 1 / sp.sqrt(2 * sp.pi)
    terms = []
    for (pmono, has_rt), bucket in acc.items():
        poly_n = sp.Add(*[sp.Rational(c.numerator, c.denominator) * n_t**i * n_u**j
                          for (i, j), c in bucket.items() if c])
        factor = sp.Mul(*[vals[p] ** e for p, e in zip(PARAMS[:-1], pmono[:-1])])
        factor *= lam_weight(pmono[-1]).subs(d_r, dr_val)
        terms.append(poly_n * factor * (rt if has_rt else 1))
    total = sp.Add(*terms)
    omega = 2 * sp.pi ** (dt_val / 2) / sp.gamma(dt_val / 2)
    return omega * total
