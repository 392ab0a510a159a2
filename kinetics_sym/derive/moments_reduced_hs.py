"""Reduced HS route of the collisional-moment engine: centre-of-mass velocities averaged out first.

Without weights and mean spin, particle 1 is c1 = G + g/2, w1 = W + H with the centre of mass
G = (c1+c2)/2 ~ N(0, I/4) and H = (w1-w2)/2 ~ rho N(0, I/4) independent of g and W = (w1+w2)/2,
and G, H do not enter the collision rule: c1' = G + v, w1' = H + y with v = g/2 - q and
y = W - t sigma x q. So E_{G,H}[psi] is a small polynomial Q(v^2, y^2, v.y) (computed once in
explicit coordinates) and only g and W are left: three transverse scalar products, one planar
cross product and the uncoupled spin component, instead of 10 + 6 + 2 variables. Same result
(the same rational coefficient of every parameter monomial), far fewer terms.

Used for unweighted, spinless HS integrals: e.g. mu_66^(2) takes ~15 s and ~150 MB instead of
> 6 GB through the fully expanded general route.
"""
from __future__ import annotations

from collections import defaultdict
from fractions import Fraction
from functools import lru_cache
from math import comb

from sympy.polys.domains import QQ
from sympy.polys.rings import ring

from kinetics_sym.derive.gaussian import (IsotropicWick, full_line_moment, half_line_moment,
                                          poly_add, poly_scale)
from kinetics_sym.derive.moments_common import PARAMS, assemble, eps_reduction, lin_combine
from kinetics_sym.derive.moments_general import GeneralSpace

__all__ = ["centre_average", "ReducedHSSpace", "reduced_hs_space", "reduced_hs_integral"]

@lru_cache(maxsize=None)
def centre_average(i: int, j: int, k: int) -> tuple:
    """E_{G,H}[|G+v|^2i |H+y|^2j ((G+v).(H+y))^k], G ~ N(0, I/4), H ~ rho N(0, I/4) in 3D.

    Returns ((x, y, z, e), coefficient) pairs: the average is the sum of
    coefficient (v^2)^x (y^2)^y (v.y)^z rho^e.
    """
    _, G1, G2, G3, H1, H2, H3, a, b, c, rho = ring("G1,G2,G3,H1,H2,H3,a,b,c,rho", QQ)
    gv = [G1 + a, G2, G3]           # v = (a, 0, 0), y = (b, c, 0)
    hy = [rho * H1 + b, rho * H2 + c, rho * H3]
    poly = (sum(x * x for x in gv) ** i * sum(x * x for x in hy) ** j
            * sum(x * y for x, y in zip(gv, hy)) ** k)
    quarter = Fraction(1, 4)
    avg: dict = defaultdict(Fraction)
    for mono, coeff in poly.terms():
        value = Fraction(int(coeff.numerator), int(coeff.denominator))
        for e in mono[:6]:
            value *= full_line_moment(e, quarter)
            if not value:
                break
        if value:
            avg[mono[6:]] += value
    # c^2 = y^2 - b^2, then a^m b^n = (v^2)^((m-n)/2) (v.y)^n (rotation invariance)
    sub: dict = defaultdict(Fraction)
    for (m, n, cc, e), value in avg.items():
        if cc % 2:
            raise AssertionError("odd power of y_2 in an isotropic average")
        h = cc // 2
        for r in range(h + 1):
            sub[(m, n + 2 * r, h - r, e)] += value * comb(h, r) * (-1) ** r
    out = []
    for (m, n, l, e), value in sorted(sub.items()):
        if value:
            if m < n or (m - n) % 2:
                raise AssertionError("centre-of-mass average is not rotation invariant")
            out.append((((m - n) // 2, l, n, e), value))
    return tuple(out)


class ReducedHSSpace:
    """Ring of the HS route after integrating G and H out: g_1, the transverse scalar products of
    g_perp (index 0, variance 1) and V (index 1, variance 1/4; sigma x W = rho V), the uncoupled
    component z (W . sigma = rho z, variance 1/4), the planar cross product E_0_1 = eps(g_perp, V)
    and the parameters."""

    def __init__(self):
        self.wick_t = IsotropicWick([1, Fraction(1, 4)])
        names = (["g1"] + [f"T_{a}_{b}" for a, b in self.wick_t.pairs] + ["z", "E_0_1"]
                 + list(PARAMS))
        self.ring, *gens = ring(",".join(names), QQ)
        self.gens = dict(zip(names, gens))
        g = self.gens
        one = self.ring.one
        ab, bb, s, t, rho = (g[p] for p in PARAMS[:5])
        g1, z = g["g1"], g["z"]
        qt = {0: bb * one, 1: -2 * bb * s * rho}   # q_perp = bb (g_perp - 2 s sigma x W)
        v_pre, y_pre = (g1 / 2, {0: one / 2}), (rho * z, {1: rho * one})
        v_post = (g1 / 2 - ab * g1, lin_combine({0: one / 2}, qt, -1))
        y_post = (rho * z, lin_combine({1: rho * one}, qt, t))
        self.pre = self._invariants(v_pre, y_pre)
        self.post = self._invariants(v_post, y_post)

    _tdot = GeneralSpace.tdot  # the same transverse scalar products T_i_j

    def _teps(self, x: dict, y: dict):
        out = self.ring.zero
        for a, ca in x.items():
            for b, cb in y.items():
                if a != b:
                    out += (1 if a < b else -1) * ca * cb * self.gens["E_0_1"]
        return out

    def _invariants(self, v, y):
        (vl, vt), (yu, yt) = v, y
        return (vl**2 + self._tdot(vt, vt), self._tdot(yt, yt) + yu**2,
                vl * yu + self._teps(vt, yt))

    def value(self, invariants, q_terms):
        """Q(v^2, y^2, v.y) of :func:`centre_average` as a ring element."""
        v2, y2, vy = invariants
        rho = self.gens["rho"]
        powers: dict = {}

        def power(idx, base, e):
            if (idx, e) not in powers:
                powers[(idx, e)] = base**e
            return powers[(idx, e)]

        out = self.ring.zero
        for (x, y, z, e), c in q_terms:
            out += (power(0, v2, x) * power(1, y2, y) * power(2, vy, z) * power(3, rho, e)
                    * QQ(c.numerator, c.denominator))
        return out


@lru_cache(maxsize=None)
def reduced_hs_space() -> ReducedHSSpace:
    return ReducedHSSpace()


def reduced_hs_integral(psi_mono: tuple):
    """I[c^2i w^2j (c.w)^k] for HS without weights or mean spin (same value as the HS route)."""
    space = reduced_hs_space()
    q_terms = centre_average(*psi_mono)
    element = space.gens["g1"] * (space.value(space.post, q_terms)
                                  - space.value(space.pre, q_terms))
    pairs = tuple(space.wick_t.pairs)
    quarter = Fraction(1, 4)
    acc: dict = defaultdict(dict)
    for mono, coeff in element.terms():
        half, has_rt = half_line_moment(mono[0])
        scalar = (Fraction(int(coeff.numerator), int(coeff.denominator)) * half
                  * full_line_moment(mono[4], quarter))
        if not scalar:
            continue
        tmono = mono[1:4]
        if mono[5]:
            pt: tuple = (Fraction(0),)
            for delta, c in eps_reduction((mono[5],), ((0, 1),), pairs):
                shifted = tuple(x + y for x, y in zip(tmono, delta))
                pt = poly_add(pt, poly_scale(space.wick_t.moment(shifted), c))
        else:
            pt = space.wick_t.moment(tmono)
        bucket = acc[(mono[6:], has_rt)]
        for i, x in enumerate(pt):
            if x:
                bucket[(i, 0)] = bucket.get((i, 0), 0) + scalar * x
    return assemble(acc, False, True)
