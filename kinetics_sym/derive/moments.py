"""Exact collisional integrals of one-particle polynomials psi(c^2, w^2, c.w), two routes.

The reduced collisional integral (thesis Eq. coll_integral_I_cal)
    I[psi] = int dcw1 dcw2 int_+ dsigma (c12.sigma) phi1 phi2 (B_12 - 1) psi(cw1)
and the collisional moments mu_pq^(r) = -I[c^p w^q (c.w)^r] (Eq. coll_mom_IRHS_def) are computed
for a two-temperature Maxwellian phi_M(c) phi_M(w), optionally with a mean spin (X-tilde) or with
polynomial (Sonine) factors on particle 1 and particle 2.

Isotropy fixes sigma = e_1: int_+ dsigma -> Omega_{d_t} E[Theta(g_1) g_1 ...] with g = c12.

* ``general`` route, symbolic (d_t, d_r): translational space = sigma direction + (d_t-1)
  transverse directions; rotational space = (d_t-1) components coupled by the cross product to
  the transverse directions (identified with them by the orthogonal map W -> sigma x W) plus
  d_r-d_t+1 uncoupled components. Transverse and uncoupled averages are isotropic Gaussian
  moments in symbolic dimension (:class:`~kinetics_sym.derive.gaussian.IsotropicWick`).
* ``HD`` / ``HS`` routes: the same decomposition specialised to disks / spheres (``HS`` also
  gives c.w through planar cross products). Unweighted, spinless ``HS`` integrals first average
  out the centre-of-mass velocity G = (c1+c2)/2 and H = (w1-w2)/2, which the collision rule does
  not touch (:func:`_reduced_hs_integral`): the integrand is then a polynomial in g and
  W = (w1+w2)/2 only, and e.g. mu_66^(2) takes ~15 s and ~150 MB instead of > 6 GB.
* ``HD-explicit`` / ``HS-explicit`` routes: explicit Cartesian components and explicit cross
  products, with only one-dimensional Gaussian moments (the independent check). All routes must
  agree when the general one is specialised.

Mean spin: the direction of Omega_bar is averaged over the sphere (equivalent to averaging sigma
for rotationally invariant psi) by replacing w0 with lam*z, z ~ N(0, 1/2), and mapping lam^(2k) to
|w0|^(2k) Gamma(d_r/2)/Gamma(d_r/2+k), |w0|^2 = d_r X/2, so that <w^2> = d_r/2 still holds.
"""
from __future__ import annotations

from collections import defaultdict
from fractions import Fraction
from functools import lru_cache
from math import comb

import sympy as sp
from sympy.polys.rings import ring
from sympy.polys.domains import QQ

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.collision_rules import cross, dot
from kinetics_sym.derive.gaussian import (IsotropicWick, full_line_moment, half_line_moment,
                                          poly_add, poly_scale)
from kinetics_sym.symbols import (X, alpha_bar, beta_bar, c_dot_w, c_sq, d_r, d_t, kappa,
                                  theta, w_sq)

__all__ = ["ROUTES", "collisional_integral", "collisional_moment", "mean_spin_integral"]

ROUTES = ("general", "HD", "HS", "HD-explicit", "HS-explicit")
_PARAMS = ("ab", "bb", "s", "t", "rho", "lam")
_HALF = Fraction(1, 2)


def _param_values(mean_spin: bool):
    return {"ab": alpha_bar, "bb": beta_bar, "s": sp.sqrt(theta / kappa),
            "t": 1 / sp.sqrt(kappa * theta), "rho": sp.sqrt(1 - X) if mean_spin else 1,
            "lam": sp.Integer(1)}


def _lam_weight(k2: int):
    """Factor replacing lam**k2 (direction average of the mean spin, see module notes)."""
    if k2 % 2:
        return sp.Integer(0)
    k = k2 // 2
    return (d_r * X / 2) ** k / sp.rf(d_r / 2, k)


# --------------------------------------------------------------------------- general route
class _GeneralSpace:
    """Ring and variables of the general-(d_t, d_r) route.

    With ``hs=True`` the same decomposition is specialised to spheres (d_t - 1 = 2 transverse
    directions, one uncoupled spin component along sigma), which also gives c.w: its transverse
    part is the planar cross product eps(c_perp, sigma x w), and products of two such cross
    products reduce to scalar products, eps(a,b) eps(c,d) = (a.c)(b.d) - (a.d)(b.c).
    """

    def __init__(self, mean_spin: bool, hs: bool = False):
        self.mean_spin, self.hs = mean_spin, hs
        tvar = [1, Fraction(1, 4), _HALF, _HALF] + ([_HALF] if mean_spin else [])
        self.wick_t = IsotropicWick(tvar)
        n_vec = len(tvar)
        self.eps_pairs = [(a, b) for a in range(n_vec) for b in range(a + 1, n_vec)] if hs else []
        uvars = ["u1", "u2"] + (["z"] if mean_spin else [])
        self.wick_u = IsotropicWick([_HALF] * len(uvars))
        upart = uvars if hs else [f"U_{a}_{b}" for a, b in self.wick_u.pairs]
        names = (["g1", "G1"] + [f"T_{a}_{b}" for a, b in self.wick_t.pairs] + upart
                 + [f"E_{a}_{b}" for a, b in self.eps_pairs] + list(_PARAMS))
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


def _general_state(space: _GeneralSpace):
    """Pre- and post-collisional (c^2, w^2[, c.w]) of particles 1 and 2 in the general route."""
    g = space.gens
    one = space.ring.one
    ab, bb, s, t, rho, lam = (g[p] for p in _PARAMS)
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
    c1pt = _lin(c1t, qt, -1)
    c2pt = _lin(c2t, qt, 1)
    w1pt = _lin(w1t, qt, t)
    w2pt = _lin(w2t, qt, t)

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


def _lin(x: dict, y: dict, c):
    out = dict(x)
    for k, v in y.items():
        out[k] = out.get(k, 0) + c * v
    return out


@lru_cache(maxsize=None)
def _eps_reduction(eps_mono: tuple, eps_pairs: tuple, wick_pairs: tuple) -> tuple:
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


def _general_expectation(space: _GeneralSpace, element):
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
                scalar *= full_line_moment(e, _HALF)
            pu = (Fraction(1),)
        else:
            pu = space.wick_u.moment(umono)
        if not scalar:
            continue
        tmono = mono[2:2 + nt]
        emono = mono[2 + nt + nu:2 + nt + nu + ne]
        if any(emono):
            pt: tuple = (Fraction(0),)
            for delta, c in _eps_reduction(emono, eps_pairs, pairs):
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
    return _assemble(acc, space.mean_spin, space.hs)


def _assemble(acc: dict, mean_spin: bool, hs: bool):
    """SymPy expression of Omega_{d_t} E[...] from buckets {(param monomial, has_rt): {(i, j): c}}
    (coefficient c of n_t**i n_u**j)."""
    if hs:
        n_t, n_u, dt_val, dr_val = 2, 1, sp.Integer(3), sp.Integer(3)
    else:
        n_t, n_u, dt_val, dr_val = d_t - 1, d_r - d_t + 1, d_t, d_r
    vals = _param_values(mean_spin)
    rt = 1 / sp.sqrt(2 * sp.pi)
    terms = []
    for (pmono, has_rt), bucket in acc.items():
        poly_n = sp.Add(*[sp.Rational(c.numerator, c.denominator) * n_t**i * n_u**j
                          for (i, j), c in bucket.items() if c])
        factor = sp.Mul(*[vals[p] ** e for p, e in zip(_PARAMS[:-1], pmono[:-1])])
        factor *= _lam_weight(pmono[-1]).subs(d_r, dr_val)
        terms.append(poly_n * factor * (rt if has_rt else 1))
    total = sp.Add(*terms)
    omega = 2 * sp.pi ** (dt_val / 2) / sp.gamma(dt_val / 2)
    return omega * total


# --------------------------------------------------------------------------- explicit routes
class _ExplicitSpace:
    """Ring and Cartesian variables of the explicit HD (embedded in 3D) or HS route."""

    def __init__(self, dims: str, mean_spin: bool):
        self.dims, self.mean_spin = dims, mean_spin
        tr = ("x", "y") if dims == "HD" else ("x", "y", "z")
        ro = ("z",) if dims == "HD" else ("x", "y", "z")
        names, self.variance = [], {}
        for vec, var, comps in (("g", 1, tr), ("G", Fraction(1, 4), tr), ("u1", _HALF, ro),
                                ("u2", _HALF, ro)) + ((("z0", _HALF, ro),) if mean_spin else ()):
            for c in comps:
                names.append(f"{vec}{c}")
                self.variance[f"{vec}{c}"] = Fraction(var)
        self.names = names
        self.ring, *gens = ring(",".join(names + list(_PARAMS)), QQ)
        self.gens = dict(zip(names + list(_PARAMS), gens))
        zero = self.ring.zero

        def vec3(prefix, comps):
            return [self.gens[f"{prefix}{c}"] if c in comps else zero for c in "xyz"]

        self.vec3 = vec3
        self.tr, self.ro = tr, ro


def _explicit_state(space: _ExplicitSpace):
    g = space.gens
    ab, bb, s, t, rho, lam = (g[p] for p in _PARAMS)
    gv, Gv = space.vec3("g", space.tr), space.vec3("G", space.tr)
    c1 = [G + x / 2 for G, x in zip(Gv, gv)]
    c2 = [G - x / 2 for G, x in zip(Gv, gv)]
    w0 = space.vec3("z0", space.ro) if space.mean_spin else [space.ring.zero] * 3
    w1 = [rho * u + lam * z for u, z in zip(space.vec3("u1", space.ro), w0)]
    w2 = [rho * u + lam * z for u, z in zip(space.vec3("u2", space.ro), w0)]
    e1 = [space.ring.one, space.ring.zero, space.ring.zero]
    w12 = [(a + b) / 2 for a, b in zip(w1, w2)]
    sc = gv[0]
    sxw = cross(e1, w12)
    q = [ab * sc * si + bb * (ci - sc * si - 2 * s * xi) for ci, si, xi in zip(gv, e1, sxw)]
    sxq = cross(e1, q)
    c1p = [a - b for a, b in zip(c1, q)]
    c2p = [a + b for a, b in zip(c2, q)]
    w1p = [a - t * b for a, b in zip(w1, sxq)]
    w2p = [a - t * b for a, b in zip(w2, sxq)]
    pre = [(dot(c1, c1), dot(w1, w1), dot(c1, w1)), (dot(c2, c2), dot(w2, w2), dot(c2, w2))]
    post = [(dot(c1p, c1p), dot(w1p, w1p), dot(c1p, w1p)),
            (dot(c2p, c2p), dot(w2p, w2p), dot(c2p, w2p))]
    w0 = [lam * z for z in w0]
    spin = (dot(w1, w0), dot(w1p, w0))
    return pre, post, spin


def _explicit_expectation(space: _ExplicitSpace, element):
    names = space.names
    dt_val = 2 if space.dims == "HD" else 3
    dr_val = 1 if space.dims == "HD" else 3
    vals = _param_values(space.mean_spin)
    rt = 1 / sp.sqrt(2 * sp.pi)
    acc: dict = defaultdict(lambda: Fraction(0))
    for mono, coeff in element.terms():
        value = Fraction(int(coeff.numerator), int(coeff.denominator))
        has_rt = False
        for name, e in zip(names, mono):
            if name == "gx":
                m, has_rt = half_line_moment(e)
            else:
                m = full_line_moment(e, space.variance[name])
            value *= m
            if not value:
                break
        if value:
            acc[(mono[len(names):], has_rt)] += value
    terms = []
    for (pmono, has_rt), c in acc.items():
        if not c:
            continue
        factor = sp.Mul(*[vals[p] ** e for p, e in zip(_PARAMS[:-1], pmono[:-1])])
        factor *= _lam_weight(pmono[-1]).subs(d_r, dr_val)
        terms.append(sp.Rational(c.numerator, c.denominator) * factor * (rt if has_rt else 1))
    total = sp.Add(*terms)
    omega = 2 * sp.pi ** sp.Rational(dt_val, 2) / sp.gamma(sp.Rational(dt_val, 2))
    return omega * total


# --------------------------------------------------------------------------- HS, centre of mass out
# Without weights and mean spin, particle 1 is c1 = G + g/2, w1 = W + H with the centre of mass
# G = (c1+c2)/2 ~ N(0, I/4) and H = (w1-w2)/2 ~ rho N(0, I/4) independent of g and W = (w1+w2)/2,
# and G, H do not enter the collision rule: c1' = G + v, w1' = H + y with v = g/2 - q and
# y = W - t sigma x q. So E_{G,H}[psi] is a small polynomial Q(v^2, y^2, v.y) (computed once in
# explicit coordinates) and only g and W are left: three transverse scalar products, one planar
# cross product and the uncoupled spin component, instead of 10 + 6 + 2 variables. Same result
# (the same rational coefficient of every parameter monomial), far fewer terms.
@lru_cache(maxsize=None)
def _centre_average(i: int, j: int, k: int) -> tuple:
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


class _ReducedHSSpace:
    """Ring of the HS route after integrating G and H out: g_1, the transverse scalar products of
    g_perp (index 0, variance 1) and V (index 1, variance 1/4; sigma x W = rho V), the uncoupled
    component z (W . sigma = rho z, variance 1/4), the planar cross product E_0_1 = eps(g_perp, V)
    and the parameters."""

    def __init__(self):
        self.wick_t = IsotropicWick([1, Fraction(1, 4)])
        names = (["g1"] + [f"T_{a}_{b}" for a, b in self.wick_t.pairs] + ["z", "E_0_1"]
                 + list(_PARAMS))
        self.ring, *gens = ring(",".join(names), QQ)
        self.gens = dict(zip(names, gens))
        g = self.gens
        one = self.ring.one
        ab, bb, s, t, rho = (g[p] for p in _PARAMS[:5])
        g1, z = g["g1"], g["z"]
        qt = {0: bb * one, 1: -2 * bb * s * rho}   # q_perp = bb (g_perp - 2 s sigma x W)
        v_pre, y_pre = (g1 / 2, {0: one / 2}), (rho * z, {1: rho * one})
        v_post = (g1 / 2 - ab * g1, _lin({0: one / 2}, qt, -1))
        y_post = (rho * z, _lin({1: rho * one}, qt, t))
        self.pre = self._invariants(v_pre, y_pre)
        self.post = self._invariants(v_post, y_post)

    _tdot = _GeneralSpace.tdot  # the same transverse scalar products T_i_j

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
        """Q(v^2, y^2, v.y) of :func:`_centre_average` as a ring element."""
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
def _reduced_hs_space() -> _ReducedHSSpace:
    return _ReducedHSSpace()


def _reduced_hs_integral(psi_mono: tuple):
    """I[c^2i w^2j (c.w)^k] for HS without weights or mean spin (same value as the HS route)."""
    space = _reduced_hs_space()
    q_terms = _centre_average(*psi_mono)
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
            for delta, c in _eps_reduction((mono[5],), ((0, 1),), pairs):
                shifted = tuple(x + y for x, y in zip(tmono, delta))
                pt = poly_add(pt, poly_scale(space.wick_t.moment(shifted), c))
        else:
            pt = space.wick_t.moment(tmono)
        bucket = acc[(mono[6:], has_rt)]
        for i, x in enumerate(pt):
            if x:
                bucket[(i, 0)] = bucket.get((i, 0), 0) + scalar * x
    return _assemble(acc, False, True)


# --------------------------------------------------------------------------- shared driver
@lru_cache(maxsize=None)
def _space(route: str, mean_spin: bool):
    if route.endswith("-explicit"):
        space = _ExplicitSpace(route.split("-")[0], mean_spin)
        return space, _explicit_state(space), _explicit_expectation, space.gens["gx"]
    space = _GeneralSpace(mean_spin, hs=(route == "HS"))
    return space, _general_state(space), _general_expectation, space.gens["g1"]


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
        return _reduced_hs_integral(tuple(psi_mono))
    return _expanded_integral(route, psi_mono, w1_mono, w2_mono, mean_spin)


def _expanded_integral(route: str, psi_mono: tuple, w1_mono: tuple, w2_mono: tuple,
                       mean_spin: bool):
    """Expand the whole integrand in the route's variables, then average term by term.

    Used for every route and case except the unweighted, spinless HS integrals, which go through
    :func:`_reduced_hs_integral` (same result, far cheaper for high orders).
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

