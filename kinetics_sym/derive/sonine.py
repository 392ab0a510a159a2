"""Sonine bases, their normalisation, and cumulants <-> moments (smooth and rough particles).

Stage "Sonine linear system" of the pipeline, part 1: the one-particle polynomials.

* Smooth (IHS): S_k(c^2) = L_k^(d_t/2-1)(c^2) (thesis Eq. Sk_sonine_def), phi = phi_M [1 +
  sum_k a_k S_k] (Eq. sonine_expansion_c). :func:`smooth_moment_from_cumulants` derives
  <c^2k> = <c^2k>_M [1 + sum_j (-1)^j C(k, j) a_j] (Eq. comp_moments_ck_Max) from the averages
  <c^2k S_j>_M, it is not typed in.
* Rough (IRHS): Psi_pq^(r) = L_p^(2r+d_t/2-1)(c^2) L_q^(2r+d_r/2-1)(w^2) (c^2 w^2)^r
  P_2r(|c.w|/(c w)) (Eq. Sonine_expansion_IRHS). Since P_2r is even, (c^2 w^2)^r P_2r is a
  polynomial in c^2, w^2 and (c.w)^2, so every Psi is a polynomial in the placeholders
  ``c_sq``, ``w_sq``, ``c_dot_w`` accepted by the collisional-moment engine. r > 0 needs c.w,
  i.e. spheres (d_t = d_r = 3, c and w in the same space).

Averages over phi_M(c) phi_M(w) = pi^-(d_t+d_r)/2 e^(-c^2-w^2) are exact Gaussian moments:
<c^2i> = (d_t/2)_i, <w^2j> = (d_r/2)_j and, for c, w in the same 3-space, the angular average
<cos^2k> = (1/2)_k/(3/2)_k. The normalisation N_pq^(r) = <Psi^2>_M and the orthogonality of the
basis are computed from these (see tests), and a_pq^(r) = <Psi_pq^(r)> / N_pq^(r).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from kinetics_sym.symbols import (a00_1, a02, a11, a20, c_dot_w, c_sq, d_r, d_t, w_sq)

__all__ = ["laguerre", "sonine_S", "sonine_psi", "maxwell_average", "sonine_norm",
           "smooth_moment_from_cumulants", "rough_cumulants",
           "sonine_weight", "moment_from_cumulants", "cumulant_from_moments", "dims_dt_dr"]


def dims_dt_dr(dims: str):
    """(d_t, d_r) for "general" (symbols), "HD"/"HD-explicit" (2, 1), "HS"/"HS-explicit" (3, 3)."""
    if dims == "general":
        return d_t, d_r
    if dims.startswith("HD"):
        return sp.Integer(2), sp.Integer(1)
    if dims.startswith("HS"):
        return sp.Integer(3), sp.Integer(3)
    raise ValueError(f"dims={dims!r} is not allowed; allowed values: general, HD, HS, "
                     "HD-explicit, HS-explicit")


def laguerre(k: int, a, x):
    """Associated Laguerre polynomial L_k^(a)(x) = sum_j (-1)^j Gamma(a+k+1) x^j /
    (Gamma(a+j+1) (k-j)! j!), written with rising factorials (exact in symbolic a)."""
    return sp.Add(*[(-1) ** j * sp.rf(a + 1 + j, k - j) / (sp.factorial(k - j) * sp.factorial(j))
                    * x**j for j in range(k + 1)])


def sonine_S(k: int, dt=d_t):
    """Smooth Sonine polynomial S_k(c^2) = L_k^(d_t/2-1)(c^2), thesis Eq. (Sk_sonine_def)."""
    return sp.expand(laguerre(k, dt / 2 - 1, c_sq))


def _angular(r: int):
    """(c^2 w^2)^r P_2r(c.w/(c w)) as a polynomial in c_sq, w_sq, c_dot_w."""
    x = sp.Symbol("x")
    poly = sp.Poly(sp.legendre(2 * r, x), x)
    return sp.expand(sp.Add(*[coef * c_dot_w**m * (c_sq * w_sq) ** (r - m // 2)
                              for (m,), coef in poly.terms()]))


def sonine_psi(p: int, q: int, r: int = 0, dims: str = "general"):
    """Psi_pq^(r)(c^2, w^2, c.w) of thesis Eq. (Sonine_expansion_IRHS), as a polynomial.

    >>> sonine_psi(0, 0, 1, "HS")
    3*c_dot_w**2/2 - c_sq*w_sq/2
    """
    dt, dr = dims_dt_dr(dims)
    if r and not dims.startswith("HS"):
        raise ValueError(f"r={r} needs c.w, defined for dims='HS' only; got dims={dims!r}")
    return sp.expand(laguerre(p, 2 * r + dt / 2 - 1, c_sq) * laguerre(q, 2 * r + dr / 2 - 1, w_sq)
                     * _angular(r))


@lru_cache(maxsize=None)
def _monomial_average(i: int, j: int, k: int, dims: str):
    dt, dr = dims_dt_dr(dims)
    if k % 2:
        return sp.Integer(0)
    if k and not dims.startswith("HS"):
        return sp.Integer(0)  # disks: c.w = 0
    m = k // 2
    ang = sp.rf(sp.Rational(1, 2), m) / sp.rf(sp.Rational(3, 2), m)
    return sp.rf(dt / 2, i + m) * sp.rf(dr / 2, j + m) * ang


def maxwell_average(poly, dims: str = "general"):
    """<poly>_M over phi_M(c) phi_M(w), exact (Gaussian moments; see module notes)."""
    poly = sp.Poly(sp.expand(poly), c_sq, w_sq, c_dot_w)
    return sp.expand(sp.Add(*[coef * _monomial_average(i, j, k, dims)
                              for (i, j, k), coef in poly.terms()]))


def sonine_norm(p: int, q: int, r: int = 0, dims: str = "general"):
    """N_pq^(r) = <Psi_pq^(r) Psi_pq^(r)>_M, computed from the Gaussian moments."""
    return sp.factor(sp.gammasimp(maxwell_average(sonine_psi(p, q, r, dims) ** 2, dims)))


def smooth_moment_from_cumulants(k: int, kmax: int, dt=d_t, symbols=None):
    """<c^2k> for phi = phi_M [1 + sum_{j=2}^{kmax} a_j S_j], derived from <c^2k S_j>_M.

    Returns (<c^2k>_M, {j: <c^2k S_j>_M / <c^2k>_M}). Thesis Eq. (comp_moments_ck_Max) states
    the ratio is (-1)^j C(k, j) (zero for j > k); the tests check this.
    """
    m_k = sp.rf(dt / 2, k)
    ratios = {}
    for j in range(2, kmax + 1):
        poly = sp.Poly(sp.expand(c_sq**k * sonine_S(j, dt)), c_sq)
        avg = sp.Add(*[coef * sp.rf(dt / 2, e) for (e,), coef in poly.terms()])
        ratios[j] = sp.factor(sp.gammasimp(avg / m_k))
    return m_k, ratios


#: name -> (p, q, r) of the rough truncation (Article 5): first non-trivial cumulants.
_ROUGH = {"a20": (2, 0, 0), "a02": (0, 2, 0), "a11": (1, 1, 0), "a00_1": (0, 0, 1)}
_ROUGH_SYMBOLS = {"a20": a20, "a02": a02, "a11": a11, "a00_1": a00_1}


def rough_cumulants(dims: str):
    """{name: (symbol, (p, q, r))} of the truncation: a20, a02, a11 (+ a00_1 for spheres)."""
    names = ("a20", "a02", "a11") + (("a00_1",) if dims.startswith("HS") else ())
    return {n: (_ROUGH_SYMBOLS[n], _ROUGH[n]) for n in names}


def sonine_weight(dims: str):
    """1 + sum_a a Psi_a: phi/phi_M in the rough truncation."""
    return 1 + sp.Add(*[sym * sonine_psi(*pqr, dims=dims)
                        for sym, pqr in rough_cumulants(dims).values()])


def moment_from_cumulants(psi, dims: str):
    """<psi> for the truncated phi, exactly linear in the cumulants: <psi>_M + sum a <psi Psi>_M.

    >>> from kinetics_sym.symbols import c_sq
    >>> sp.factor(moment_from_cumulants(c_sq**2, "HD"))
    2*(a20 + 1)
    """
    out = maxwell_average(psi, dims)
    for sym, pqr in rough_cumulants(dims).values():
        out += sym * maxwell_average(psi * sonine_psi(*pqr, dims=dims), dims)
    return sp.expand(out)


def cumulant_from_moments(p: int, q: int, r: int, dims: str, moment):
    """a_pq^(r) = <Psi_pq^(r)> / N_pq^(r), with ``moment(i, j, k)`` = <c^2i w^2j (c.w)^k>.

    ``moment`` maps an exponent triple to an expression (a symbol, a number, ...); the
    normalisation <1> = 1, <c^2> = d_t/2, <w^2> = d_r/2 is applied.
    """
    dt, dr = dims_dt_dr(dims)
    fixed = {(0, 0, 0): 1, (1, 0, 0): dt / 2, (0, 1, 0): dr / 2}
    poly = sp.Poly(sonine_psi(p, q, r, dims), c_sq, w_sq, c_dot_w)
    total = sp.Add(*[coef * fixed.get(m, None) if m in fixed else coef * moment(*m)
                     for m, coef in poly.terms()])
    return total / sonine_norm(p, q, r, dims)
