"""Exact collisional integrals of one-particle polynomials psi(c^2, w^2, c.w), several routes.

The reduced collisional integral (thesis Eq. coll_integral_I_cal)
    I[psi] = int dcw1 dcw2 int_+ dsigma (c12.sigma) phi1 phi2 (B_12 - 1) psi(cw1)
and the collisional moments mu_pq^(r) = -I[c^p w^q (c.w)^r] (Eq. coll_mom_IRHS_def) are computed
for a two-temperature Maxwellian phi_M(c) phi_M(w), optionally with a mean spin (X-tilde) or with
polynomial (Sonine) factors on particle 1 and particle 2.

Isotropy fixes sigma = e_1: int_+ dsigma -> Omega_{d_t} E[Theta(g_1) g_1 ...] with g = c12.
This module is the driver: it splits psi and the weights into monomials, picks the route and
caches every monomial integral on disk. The routes live in their own modules:

* ``general`` route, symbolic (d_t, d_r) (:mod:`.moments_general`): translational space = sigma
  direction + (d_t-1) transverse directions; rotational space = (d_t-1) components coupled by
  the cross product to the transverse directions plus d_r-d_t+1 uncoupled components, averaged
  as isotropic Gaussian moments in symbolic dimension.
* ``HD`` / ``HS`` routes: the same decomposition specialised to disks / spheres (``HS`` also
  gives c.w through planar cross products). Unweighted, spinless ``HS`` integrals first average
  out the centre-of-mass velocity G = (c1+c2)/2 and H = (w1-w2)/2, which the collision rule does
  not touch (:mod:`.moments_reduced_hs`): the integrand is then a polynomial in g and
  W = (w1+w2)/2 only, and e.g. mu_66^(2) takes ~15 s and ~150 MB instead of > 6 GB.
* ``HD-explicit`` / ``HS-explicit`` routes (:mod:`.moments_explicit`): explicit Cartesian
  components and explicit cross products, with only one-dimensional Gaussian moments (the
  independent check). All routes must agree when the general one is specialised.

Shared pieces (parameter ring, mean-spin weights, assembly into SymPy) are in
:mod:`.moments_common`. The disk-cache key of :func:`_basic_integral` covers all of these
modules (:func:`kinetics_sym.cache.dependency_closure`).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from kinetics_sym.cache import disk_cached, is_cached
from kinetics_sym.derive.moments_explicit import (ExplicitSpace, explicit_expectation,
                                                  explicit_state)
from kinetics_sym.derive.moments_general import (GeneralSpace, general_expectation,
                                                 general_state)
from kinetics_sym.derive.moments_reduced_hs import reduced_hs_integral
from kinetics_sym.symbols import X, c_dot_w, c_sq, d_r, d_t, w_sq

__all__ = ["ROUTES", "collisional_integral", "collisional_moment", "is_moment_cached",
           "mean_spin_integral"]

ROUTES = ("general", "HD", "HS", "HD-explicit", "HS-explicit")


@lru_cache(maxsize=None)
def _space(route: str, mean_spin: bool):
    if route.endswith("-explicit"):
        space = ExplicitSpace(route.split("-")[0], mean_spin)
        return space, explicit_state(space), explicit_expectation, space.gens["gx"]
    space = GeneralSpace(mean_spin, hs=(route == "HS"))
    return space, general_state(space), general_expectation, space.gens["g1"]


_SPECIALISE = {"HD": {d_t: 2, d_r: 1}}


def _monomial_value(state, particle: int, mono: tuple, which: str):
    c2, w2 = state[particle][0], state[particle][1]
    out = c2 ** mono[0] * w2 ** mono[1]
    if mono[2]:
        if len(state[particle]) < 3:
            raise ValueError("c.w moments (r > 0) are defined for dims='HS' (and vanish for "
                             f"'HD'); got dims={which!r}")
        out *= state[particle][2] ** mono[2]
    return out


@disk_cached
def _basic_integral(route: str, psi_mono: tuple, w1_mono: tuple, w2_mono: tuple,
                    mean_spin: bool):
    """I[c^2i w^2j (c.w)^k] with weight monomials on particles 1 and 2 (exponent triples)."""
    if route.startswith("HD") and (psi_mono[2] or w1_mono[2] or w2_mono[2]):
        return sp.Integer(0)  # disks: c lies in the plane, omega is normal to it
    if route == "HS" and not mean_spin and w1_mono == w2_mono == (0, 0, 0):
        return reduced_hs_integral(tuple(psi_mono))
    return _expanded_integral(route, psi_mono, w1_mono, w2_mono, mean_spin)


def _expanded_integral(route: str, psi_mono: tuple, w1_mono: tuple, w2_mono: tuple,
                       mean_spin: bool):
    """Expand the whole integrand in the route's variables, then average term by term.

    Used for every route and case except the unweighted, spinless HS integrals, which go through
    :func:`~kinetics_sym.derive.moments_reduced_hs.reduced_hs_integral` (same result, far cheaper for high orders).
    """
    space, (pre, post, _), expect, g1 = _space(route, mean_spin)
    weight = (_monomial_value(pre, 0, w1_mono, route) * _monomial_value(pre, 1, w2_mono, route))
    delta = (_monomial_value(post, 0, psi_mono, route)
             - _monomial_value(pre, 0, psi_mono, route))
    return expect(space, g1 * delta * weight).subs(_SPECIALISE.get(route, {}))


def _monomials(poly_expr):
    poly = sp.Poly(sp.sympify(poly_expr), c_sq, w_sq, c_dot_w)
    return poly.terms()


def _check_route(dims: str) -> str:
    if dims not in ROUTES:
        raise ValueError(f"dims={dims!r} is not allowed; allowed values: {', '.join(ROUTES)}")
    return dims


def collisional_integral(psi, dims: str = "general", weight1=1, weight2=1,
                         mean_spin: bool = False):
    """Reduced collisional integral I[psi] of thesis Eq. (coll_integral_I_cal).

    Parameters
    ----------
    psi : sympy expression
        Polynomial in ``c_sq`` (c^2), ``w_sq`` (w^2) and ``c_dot_w`` (c.w) of particle 1
        (symbols from :mod:`kinetics_sym.symbols`); coefficients may depend on d_t, d_r.
    dims : {"general", "HD", "HS", "HD-explicit", "HS-explicit"}
        Route: symbolic (d_t, d_r); the general decomposition specialised to disks or spheres
        (fast; "HS" also handles c.w); or explicit Cartesian coordinates (the independent check).
    weight1, weight2 : sympy expression
        Polynomial factors multiplying phi_M on particles 1 and 2 (same placeholders), e.g.
        1 + a20 S_2(c^2). The distribution is phi_M(c1) phi_M(w1) weight1 x (same for 2).
    mean_spin : bool
        If True the rotational Maxwellian carries a mean spin with X-tilde = ``X``.

    Returns
    -------
    sympy.Expr
        In alpha, beta, kappa, theta (and X, d_t, d_r as applicable).
    """
    route = _check_route(dims)
    total = sp.Integer(0)
    for pm, pc in _monomials(psi):
        for am, ac in _monomials(weight1):
            for bm, bc in _monomials(weight2):
                total += pc * ac * bc * _basic_integral(route, pm, am, bm, mean_spin)
    return total


def collisional_moment(p: int, q: int, r: int = 0, dims: str = "general", weight1=1,
                       weight2=1):
    """mu_pq^(r) = -I[c^p w^q (c.w)^r], thesis Eq. (coll_mom_IRHS_def), p and q even.

    >>> from kinetics_sym.symbols import alpha, beta, kappa, theta
    >>> mu = collisional_moment(2, 0, 0, "HD").subs(beta, -1)   # smooth disks
    >>> sp.simplify(mu - sp.sqrt(2*sp.pi)*(1 - alpha**2)/2)
    0
    """
    for name, v in (("p", p), ("q", q)):
        if v < 0 or v % 2:
            raise ValueError(f"{name}={v!r} is not allowed; allowed: even integers >= 0")
    if r < 0:
        raise ValueError(f"r={r!r} is out of range; allowed: integers >= 0")
    psi = c_sq ** (p // 2) * w_sq ** (q // 2) * c_dot_w**r
    if dims.startswith("HD") and r > 0:
        return sp.Integer(0)  # c lies in the plane, omega is normal to it
    if (r + _cw_degree(weight1) + _cw_degree(weight2)) % 2:
        return sp.Integer(0)  # c.w is a pseudoscalar: odd total degree averages to zero
    return -collisional_integral(psi, dims, weight1, weight2)


def is_moment_cached(p: int, q: int, r: int = 0, dims: str = "general") -> bool:
    """True if :func:`collisional_moment` ``(p, q, r, dims)`` (no weights) needs no derivation:
    its monomial integral is in the disk cache, or it vanishes by symmetry."""
    if (dims.startswith("HD") and r > 0) or r % 2:
        return True
    return is_cached(_basic_integral, _check_route(dims), (p // 2, q // 2, r), (0, 0, 0),
                     (0, 0, 0), False)


def _cw_degree(weight) -> int:
    """Parity of the c.w degree of a weight polynomial (0 if it has both parities)."""
    degrees = {m[2] % 2 for m, _ in _monomials(weight)}
    return degrees.pop() if len(degrees) == 1 else 0


@disk_cached
def mean_spin_integral(dims: str = "general"):
    """I[w . w0] / |w0|^2 with a mean spin w0 (direction-averaged), used for zeta_Omega*."""
    route = _check_route(dims)
    space, (pre, post, spin), expect, g1 = _space(route, True)
    value = expect(space, g1 * (spin[1] - spin[0])).subs(_SPECIALISE.get(route, {}))
    dr_val = {"general": d_r}.get(route, 1 if route.startswith("HD") else 3)
    return sp.expand(value / (dr_val * X / 2))
