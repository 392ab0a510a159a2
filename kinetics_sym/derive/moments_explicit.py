"""Explicit-coordinate routes (``HD-explicit``, ``HS-explicit``) of the collisional-moment engine.

Explicit Cartesian components (disks embedded in 3D with the spin along z) and explicit cross
products, with only one-dimensional Gaussian moments: the independent check of the general route
(:mod:`.moments_general`), which must agree with it when specialised to (2, 1) and (3, 3).
"""
from __future__ import annotations

from collections import defaultdict
from fractions import Fraction

import sympy as sp
from sympy.polys.domains import QQ
from sympy.polys.rings import ring

from kinetics_sym.derive.collision_rules import cross, dot
from kinetics_sym.derive.gaussian import full_line_moment, half_line_moment
from kinetics_sym.derive.moments_common import HALF, PARAMS, lam_weight, param_values
from kinetics_sym.symbols import d_r

__all__ = ["ExplicitSpace", "explicit_state", "explicit_expectation"]

class ExplicitSpace:
    """Ring and Cartesian variables of the explicit HD (embedded in 3D) or HS route."""

    def __init__(self, dims: str, mean_spin: bool):
        self.dims, self.mean_spin = dims, mean_spin
        tr = ("x", "y") if dims == "HD" else ("x", "y", "z")
        ro = ("z",) if dims == "HD" else ("x", "y", "z")
        names, self.variance = [], {}
        for vec, var, comps in (("g", 1, tr), ("G", Fraction(1, 4), tr), ("u1", HALF, ro),
                                ("u2", HALF, ro)) + ((("z0", HALF, ro),) if mean_spin else ()):
            for c in comps:
                names.append(f"{vec}{c}")
                self.variance[f"{vec}{c}"] = Fraction(var)
        self.names = names
        self.ring, *gens = ring(",".join(names + list(PARAMS)), QQ)
        self.gens = dict(zip(names + list(PARAMS), gens))
        zero = self.ring.zero

        def vec3(prefix, comps):
            return [self.gens[f"{prefix}{c}"] if c in comps else zero for c in "xyz"]

        self.vec3 = vec3
        self.tr, self.ro = tr, ro


def explicit_state(space: ExplicitSpace):
    g = space.gens
    ab, bb, s, t, rho, lam = (g[p] for p in PARAMS)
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


def explicit_expectation(space: ExplicitSpace, element):
    names = space.names
    dt_val = 2 if space.dims == "HD" else 3
    dr_val = 1 if space.dims == "HD" else 3
    vals = param_values(space.mean_spin)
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
        factor = sp.Mul(*[vals[p] ** e for p, e in zip(PARAMS[:-1], pmono[:-1])])
        factor *= lam_weight(pmono[-1]).subs(d_r, dr_val)
        terms.append(sp.Rational(c.numerator, c.denominator) * factor * (rt if has_rt else 1))
    total = sp.Add(*terms)
    omega = 2 * sp.pi ** sp.Rational(dt_val, 2) / sp.gamma(sp.Rational(dt_val, 2))
    return omega * total
