"""General-(d_t, d_r) route of the collisional-moment engine (and its HS specialisation).

Isotropy fixes sigma = e_1: int_+ dsigma -> Omega_{d_t} E[Theta(g_1) g_1 ...] with g = c12.
Translational space = sigma direction + (d_t-1) transverse directions; rotational space =
(d_t-1) components coupled by the cross product to the transverse directions (identified with
them by the orthogonal map W -> sigma x W) plus d_r-d_t+1 uncoupled components. Transverse and
uncoupled averages are isotropic Gaussian moments in symbolic dimension
(:class:`~kinetics_sym.derive.gaussian.IsotropicWick`), so the result is a function of d_t and
d_r. With ``hs=True`` the same decomposition is specialised to spheres, which also gives c.w
through planar cross products.
"""
from __future__ import annotations

from collections import defaultdict
from fractions import Fraction

from sympy.polys.domains import QQ
from sympy.polys.rings import ring

from kinetics_sym.derive.gaussian import (IsotropicWick, full_line_moment, half_line_moment,
                                          poly_add, poly_scale)
from kinetics_sym.derive.moments_common import (HALF, PARAMS, assemble, eps_reduction,
                                                lin_combine)

__all__ = ["GeneralSpace", "general_state", "general_expectation"]

class GeneralSpace:
    """Ring and variables of the general-(d_t, d_r) route.

    With ``hs=True`` the same decomposition is specialised to spheres (d_t - 1 = 2 transverse
    directions, one uncoupled spin component along sigma), which also gives c.w: its transverse
    part is the planar cross product eps(c_perp, sigma x w), and products of two such cross
    products reduce to scalar products, eps(a,b) eps(c,d) = (a.c)(b.d) - (a.d)(b.c).
    """

    def __init__(self, mean_spin: bool, hs: bool = False):
        self.mean_spin, self.hs = mean_spin, hs
        tvar = [1, Fraction(1, 4), HALF, HALF] + ([HALF] if mean_spin else [])
        self.wick_t = IsotropicWick(tvar)
        n_vec = len(tvar)
        self.eps_pairs = [(a, b) for a in range(n_vec) for b in range(a + 1, n_vec)] if hs else []
        uvars = ["u1", "u2"] + (["z"] if mean_spin else [])
        self.wick_u = IsotropicWick([HALF] * len(uvars))
        upart = uvars if hs else [f"U_{a}_{b}" for a, b in self.wick_u.pairs]
        names = (["g1", "G1"] + [f"T_{a}_{b}" for a, b in self.wick_t.pairs] + upart
                 + [f"E_{a}_{b}" for a, b in self.eps_pairs] + list(PARAMS))
        self.ring, *gens = ring(",".join(names), QQ)
        self.gens = dict(zip(names, gens))
        self.uvars = uvars
        self.n_t, self.n_u, self.n_e = len(self.wick_t.pairs), len(upart), len(self.eps_pairs)

    def tdot(self, x: dict, y: dict):
        """Scalar product of transverse vectors given as {index: ring coefficient}."""
        out = self.ring.zero
        for a, ca in x.items():
            for b, cb in y.items():
                i, j = min(a, b), max(a, b)
                out += ca * cb * self.gens[f"T_{i}_{j}"]
        return out

    def teps(self, x: dict, y: dict):
        """Planar cross product eps(x, y) of transverse vectors (spheres only)."""
        out = self.ring.zero
        for a, ca in x.items():
            for b, cb in y.items():
                if a != b:
                    sign = 1 if a < b else -1
                    out += sign * ca * cb * self.gens[f"E_{min(a, b)}_{max(a, b)}"]
        return out

    def udot(self, x: dict, y: dict):
        out = self.ring.zero
        for a, ca in x.items():
            for b, cb in y.items():
                if self.hs:
                    out += ca * cb * self.gens[self.uvars[a]] * self.gens[self.uvars[b]]
                else:
                    i, j = min(a, b), max(a, b)
                    out += ca * cb * self.gens[f"U_{i}_{j}"]
        return out

    def ulin(self, x: dict):
        """The single uncoupled component of a spin vector (spheres only)."""
        return sum((c * self.gens[self.uvars[a]] for a, c in x.items()), self.ring.zero)


def general_state(space: GeneralSpace):
    """Pre- and post-collisional (c^2, w^2[, c.w]) of particles 1 and 2 in the general route."""
    g = space.gens
    one = space.ring.one
    ab, bb, s, t, rho, lam = (g[p] for p in PARAMS)
    gT, GT, U1, U2 = 0, 1, 2, 3
    # longitudinal components and transverse / uncoupled vectors as {index: coefficient}
    c1l, c2l = g["G1"] + g["g1"] / 2, g["G1"] - g["g1"] / 2
    c1t = {GT: one, gT: one / 2}
    c2t = {GT: one, gT: -one / 2}
    w1t, w2t = {U1: rho}, {U2: rho}
    w1u, w2u = {0: rho}, {1: rho}
    if space.mean_spin:
        w1t[4] = w2t[4] = lam
        w1u[2] = w2u[2] = lam
    # q = abar g1 e1 + bbar (gT - s (W1 + W2)) in the transverse space
    qt = defaultdict(lambda: space.ring.zero)
    qt[gT] += bb
    for vec in (w1t, w2t):
        for k, v in vec.items():
            qt[k] += -bb * s * v
    ql = ab * g["g1"]
    c1pl, c2pl = c1l - ql, c2l + ql
    c1pt = lin_combine(c1t, qt, -1)
    c2pt = lin_combine(c2t, qt, 1)
    w1pt = lin_combine(w1t, qt, t)
    w2pt = lin_combine(w2t, qt, t)

    def state(cl, ct, wt, wu):
        out = (cl**2 + space.tdot(ct, ct), space.tdot(wt, wt) + space.udot(wu, wu))
        if space.hs:
            out += (cl * space.ulin(wu) + space.teps(ct, wt),)
        return out

    pre = [state(c1l, c1t, w1t, w1u), state(c2l, c2t, w2t, w2u)]
    post = [state(c1pl, c1pt, w1pt, w1u), state(c2pl, c2pt, w2pt, w2u)]
    w0 = {4: lam} if space.mean_spin else {}
    w0u = {2: lam} if space.mean_spin else {}
    spin = (space.tdot(w1t, w0) + space.udot(w1u, w0u),
            space.tdot(w1pt, w0) + space.udot(w1u, w0u))
    return pre, post, spin


def general_expectation(space: GeneralSpace, element):
    """Omega_{d_t} E[Theta(g1) ...] of a ring element, as a SymPy expression."""
    nt, nu, ne = space.n_t, space.n_u, space.n_e
    pairs = tuple(space.wick_t.pairs)
    eps_pairs = tuple(space.eps_pairs)
    acc: dict = defaultdict(dict)
    for mono, coeff in element.terms():
        a, b = mono[0], mono[1]
        if b % 2:
            continue
        half, has_rt = half_line_moment(a)
        scalar = (Fraction(int(coeff.numerator), int(coeff.denominator)) * half
                  * full_line_moment(b, Fraction(1, 4)))
        umono = mono[2 + nt:2 + nt + nu]
        if space.hs:
            for e in umono:
                scalar *= full_line_moment(e, HALF)
            pu = (Fraction(1),)
        else:
            pu = space.wick_u.moment(umono)
        if not scalar:
            continue
        tmono = mono[2:2 + nt]
        emono = mono[2 + nt + nu:2 + nt + nu + ne]
        if any(emono):
            pt: tuple = (Fraction(0),)
            for delta, c in eps_reduction(emono, eps_pairs, pairs):
                shifted = tuple(x + y for x, y in zip(tmono, delta))
                pt = poly_add(pt, poly_scale(space.wick_t.moment(shifted), c))
        else:
            pt = space.wick_t.moment(tmono)
        key = (mono[2 + nt + nu + ne:], has_rt)
        bucket = acc[key]
        for i, x in enumerate(pt):
            for j, y in enumerate(pu):
                if x and y:
                    bucket[(i, j)] = bucket.get((i, j), 0) + scalar * x * y
    return assemble(acc, space.mean_spin, space.hs)
