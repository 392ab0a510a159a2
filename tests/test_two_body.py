"""Thesis Table "EPR_2body" (collisional integrals as two-body averages), derived vs printed.

The printed table is the oracle, typed from the thesis; where it disagrees with the derivation,
the Monte Carlo quadrature of the collision integral decides (tests/test_moments.py checks the
engine; here the two-body form is averaged numerically over samples). Recorded discrepancies are
listed in docs/discrepancies.md.
"""
import math

import numpy as np
import pytest
import sympy as sp

from kinetics_sym.derive.two_body import (ABAR, BBAR, I_0, dot_symbol, epr_two_body_table,
                                          g_mag, to_physical, triple_symbol, vector_symbol)
from kinetics_sym.symbols import d_t, kappa, theta
from kinetics_sym.testing import assert_sym_equal

g = g_mag
gc1, gW, W2 = dot_symbol("g", "c1"), dot_symbol("g", "W"), dot_symbol("W", "W")
gw1, Ww1 = dot_symbol("g", "w1"), dot_symbol("W", "w1")
c1xgW = triple_symbol("c1", "g", "W")          # (c1 x c12).W12
V_gg, V_gW = vector_symbol(r"c_{12}\mathbf{c}_{12}"), vector_symbol(
    r"\mathbf{c}_{12}\times\mathbf{W}_{12}")
V_W = vector_symbol(r"\mathbf{W}_{12}")
V_g = vector_symbol(r"\mathbf{c}_{12}")


def _printed(dt):
    """Thesis Table EPR_2body as printed (I/I_0), HS/HD reading; C = sqrt(pi)G((3+d)/2)/G(1+d/2)."""
    C = sp.sqrt(sp.pi) * sp.gamma(sp.Rational(3 + dt, 2)) / sp.gamma(1 + sp.Rational(dt, 2))
    r = sp.sqrt(theta / kappa)
    bW = 3 * g * W2 - gW**2 / g
    return {
        "c1": -(ABAR + sp.Rational(dt - 1, 2) * BBAR) * g * V_g + C * BBAR * r * V_gW,
        "w1": -BBAR / kappa * (3 * g * V_W - gW * V_g / g),
        "c1^2": (-2 * (ABAR + sp.Rational(dt - 1, 2) * BBAR) * g * gc1
                 + sp.Rational(1, 2) * (ABAR**2 + sp.Rational(dt - 1, 2) * BBAR**2) * g**3
                 + 2 * BBAR**2 * theta / kappa * bW + 2 * C * BBAR * r * c1xgW),
        "w1^2": (-sp.Rational(dt - 1, 2) * BBAR**2 / (kappa * theta) * g**3
                 - 2 * BBAR**2 / kappa**2 * bW + 2 * BBAR / kappa * (3 * g * Ww1 - gW * gw1 / g)),
        "(c1^2+c2^2)/2": ((ABAR * (1 - ABAR) + sp.Rational(dt - 1, 2) * BBAR * (1 - BBAR)) * g**3
                          + 2 * BBAR**2 * theta / kappa * bW),
        "(w1^2+w2^2)/2": (-sp.Rational(dt - 1, 2) * BBAR**2 / (kappa * theta) * g**3
                          + 2 * BBAR / kappa * (1 - BBAR / kappa) * bW),
    }


def _hd(expr):
    return to_physical(expr, "HD")


#: rows where derivation and printed table agree exactly
AGREE = ["c1", "w1"]


@pytest.mark.parametrize("dims,dt", [("HD", 2), ("HS", 3)])
@pytest.mark.parametrize("row", AGREE)
def test_rows_equal_printed_table(dims, dt, row):
    derived = to_physical(epr_two_body_table()[row], dims)
    printed = to_physical(_printed(dt)[row], dims)
    assert_sym_equal(derived, printed)


@pytest.mark.parametrize("dims,dt", [("HD", 2), ("HS", 3)])
def test_c1_squared_row_has_misprinted_half(dims, dt):
    """Derived: +(abar^2 + (d_t-1)/2 bbar^2) <<c12^3>>; printed with a spurious factor 1/2.

    Elastic smooth check: abar = 1, bbar = 0 must conserve <<c1^2>> after averaging
    (<<c12 (c1.c12)>> = <<c12^3>>/2 by symmetry): -2*1/2 + 1 = 0 with the derived coefficient,
    -1 + 1/2 != 0 with the printed one.
    """
    derived = to_physical(epr_two_body_table()["c1^2"], dims)
    printed = to_physical(_printed(dt)["c1^2"], dims)
    fix = sp.Rational(1, 2) * (ABAR**2 + sp.Rational(dt - 1, 2) * BBAR**2) * g**3
    assert_sym_equal(derived, printed + fix)
    elastic = derived.subs({ABAR: 1, BBAR: 0}).subs(gc1, g**2 / 2)
    assert sp.expand(elastic) == 0


@pytest.mark.parametrize("dims,dt", [("HD", 2), ("HS", 3)])
def test_translational_energy_row_has_misprinted_sign(dims, dt):
    """(c1^2+c2^2)/2: the derived g^3 bracket is -[abar(1-abar) + (d_t-1)/2 bbar(1-bbar)]
    (energy is lost), the printed one has a + sign."""
    derived = to_physical(epr_two_body_table()["(c1^2+c2^2)/2"], dims)
    printed = to_physical(_printed(dt)["(c1^2+c2^2)/2"], dims)
    bracket = (ABAR * (1 - ABAR) + sp.Rational(dt - 1, 2) * BBAR * (1 - BBAR)) * g**3
    assert_sym_equal(derived, printed - 2 * bracket)


@pytest.mark.parametrize("dims,dt", [("HD", 2), ("HS", 3)])
@pytest.mark.parametrize("row", ["w1^2", "(w1^2+w2^2)/2"])
def test_rotational_energy_rows_have_misprinted_overall_sign(dims, dt, row):
    """Derived = -printed. The derived sign is the physical one: with W12 = 0 a rough collision
    can only spin particles up, Delta w1 = -(kappa theta)^(-1/2) bbar sigma x c12, so the
    bbar^2 <<c12^3>> term of I[w1^2] must be positive; it is negative as printed."""
    derived = to_physical(epr_two_body_table()[row], dims)
    printed = to_physical(_printed(dt)[row], dims)
    assert_sym_equal(derived, -printed)
    assert sp.expand(derived).coeff(g**3).subs({BBAR: 1, kappa: 1, theta: 1}) > 0


def test_normalisation_I0():
    """I_0 = pi^((d_t-1)/2)/Gamma((d_t+3)/2); the printed 2 pi^((d_t-1)/2)/(d_t+1) agrees only
    for d_t = 3 (it drops Gamma((d_t+1)/2))."""
    printed = 2 * sp.pi ** ((d_t - 1) / 2) / (d_t + 1)
    assert sp.simplify((I_0 - printed).subs(d_t, 3)) == 0
    assert sp.simplify((I_0 - printed).subs(d_t, 2)) != 0


@pytest.mark.parametrize("dims", ["HD", "HS"])
@pytest.mark.parametrize("row,psi", [("c1^2", "c"), ("(c1^2+c2^2)/2", "c"), ("w1^2", "w"),
                                     ("(w1^2+w2^2)/2", "w")])
def test_two_body_form_matches_collision_integral(dims, row, psi):
    """Average the derived row over Maxwellian pairs (Monte Carlo): it equals I[c^2] or I[w^2]
    of the independent moment engine (itself checked against a direct Monte Carlo quadrature)."""
    from kinetics_sym.derive.moments import collisional_integral
    from kinetics_sym.symbols import alpha, beta, c_sq, w_sq
    a, b, k, th = 0.7, 0.3, 0.4, 1.3
    dt, dr = (2, 1) if dims == "HD" else (3, 3)
    expr = to_physical(epr_two_body_table()[row], dims)
    expr = expr.subs({ABAR: (1 + a) / 2, BBAR: k / (1 + k) * (1 + b) / 2, kappa: k, theta: th})
    names = ["g", "c1", "W", "w1"]
    dots = {(x, y): dot_symbol(x, y) for x in names for y in names}
    syms = sorted(expr.free_symbols, key=str)
    rng = np.random.default_rng(5)
    n = 1_000_000
    c1, c2 = (rng.normal(scale=math.sqrt(0.5), size=(n, 3)) for _ in range(2))
    w1, w2 = (rng.normal(scale=math.sqrt(0.5), size=(n, 3)) for _ in range(2))
    if dims == "HD":
        c1[:, 2] = c2[:, 2] = 0.0
        w1[:, :2] = w2[:, :2] = 0.0
    vec = {"g": c1 - c2, "c1": c1, "W": (w1 + w2) / 2, "w1": w1}
    values = {g_mag: np.linalg.norm(vec["g"], axis=1)}
    for (x, y), sym in dots.items():
        if sym in syms:
            values[sym] = np.einsum("ij,ij->i", vec[x], vec[y])
    trip = triple_symbol("c1", "g", "W")         # (c1 x c12).W12, possibly as -symbol
    sign, sym = (-1, -trip) if trip.could_extract_minus_sign() else (1, trip)
    values[sym] = sign * np.einsum("ij,ij->i", np.cross(vec["c1"], vec["g"]), vec["W"])
    fn = sp.lambdify(syms, expr, "numpy")
    vals = fn(*[values[x] for x in syms]) * float(I_0.subs(d_t, dt))
    exact = float(collisional_integral(c_sq if psi == "c" else w_sq, dims).subs(
        {alpha: a, beta: b, kappa: k, theta: th}))
    assert abs(vals.mean() - exact) < 5 * vals.std() / math.sqrt(n)
