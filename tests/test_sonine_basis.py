"""Sonine bases: orthogonality and normalisation (thesis Eq. Sonine_expansion_IRHS), smooth S_k
(Eq. Sk_sonine_def) and the a_k <-> <c^2k> relation (Eq. comp_moments_ck_Max)."""
import itertools
from fractions import Fraction

import sympy as sp

from kinetics_sym.derive.gaussian import full_line_moment
from kinetics_sym.derive.sonine import (cumulant_from_moments, maxwell_average,
                                        moment_from_cumulants, smooth_moment_from_cumulants,
                                        sonine_S, sonine_norm, sonine_psi)
from kinetics_sym.symbols import a00_1, a02, a11, a20, c_dot_w, c_sq, d_r, d_t, w_sq
from kinetics_sym.testing import assert_sym_equal


def _thesis_norm(p, q, r, dt, dr):
    """N_pq^(r) as printed in thesis Eq. (Sonine_expansion_IRHS) -- test oracle only."""
    return (sp.gamma(2 * r + dt / 2 + p) * sp.gamma(2 * r + dr / 2 + q)
            / (sp.gamma(dt / 2) * sp.gamma(dr / 2) * (4 * r + 1) * sp.factorial(p)
               * sp.factorial(q)))


def test_orthogonality_general_dimensions_r0():
    basis = [(p, q, 0) for p, q in itertools.product(range(3), range(3)) if p + q <= 3]
    for b1, b2 in itertools.combinations_with_replacement(basis, 2):
        g = maxwell_average(sonine_psi(*b1) * sonine_psi(*b2))
        if b1 == b2:
            assert_sym_equal(g, _thesis_norm(*b1, d_t, d_r))
        else:
            assert sp.factor(g) == 0, (b1, b2)


def test_orthogonality_spheres_with_r():
    basis = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (2, 0, 0), (1, 1, 0), (0, 0, 1), (1, 0, 1),
             (0, 1, 1), (0, 0, 2)]
    three = sp.Integer(3)
    for b1, b2 in itertools.combinations_with_replacement(basis, 2):
        g = maxwell_average(sonine_psi(*b1, dims="HS") * sonine_psi(*b2, dims="HS"), "HS")
        expected = sp.gammasimp(_thesis_norm(*b1, three, three)) if b1 == b2 else 0
        assert sp.nsimplify(g - expected) == 0, (b1, b2, g, expected)
    assert sonine_norm(0, 0, 1, "HS") == sp.Rational(45, 16)


def _cartesian_hs_average(i, j, k):
    """<c^2i w^2j (c.w)^k> by explicit Cartesian Gaussian moments (variance 1/2 per axis)."""
    cs, ws = sp.symbols("cx cy cz"), sp.symbols("wx wy wz")
    expr = sp.Poly(sp.expand(sum(c * c for c in cs) ** i * sum(w * w for w in ws) ** j
                             * sum(c * w for c, w in zip(cs, ws)) ** k), *cs, *ws)
    total = Fraction(0)
    for mono, coef in expr.terms():
        val = Fraction(int(coef))
        for e in mono:
            val *= full_line_moment(e, Fraction(1, 2))
        total += val
    return sp.Rational(total.numerator, total.denominator)


def test_hs_gaussian_averages_match_cartesian():
    for i, j, k in [(1, 1, 2), (0, 0, 4), (2, 0, 2), (1, 2, 2), (0, 1, 4)]:
        assert maxwell_average(c_sq**i * w_sq**j * c_dot_w**k, "HS") == \
            _cartesian_hs_average(i, j, k)


def test_smooth_sonine_polynomials_and_moment_relation():
    """S_k of Eq. (Sk_sonine_def) and <c^2k> = <c^2k>_M [1 + sum_j (-1)^j C(k,j) a_j]."""
    x = c_sq
    thesis_S2 = (d_t / 2) * (d_t / 2 + 1) / 2 - (d_t / 2 + 1) * x + x**2 / 2
    assert_sym_equal(sonine_S(2), thesis_S2)
    for k in range(2, 6):
        m, ratios = smooth_moment_from_cumulants(k, 5)
        assert_sym_equal(m, sp.gamma(d_t / 2 + k) / sp.gamma(d_t / 2))
        for j, r in ratios.items():
            assert r == (-1) ** j * sp.binomial(k, j), (k, j, r)
    # S_k orthogonal with norm Gamma(d/2+k)/(Gamma(d/2) k!)
    for k1, k2 in itertools.combinations_with_replacement(range(4), 2):
        g = maxwell_average(sonine_S(k1) * sonine_S(k2))
        exp = sp.gamma(d_t / 2 + k1) / (sp.gamma(d_t / 2) * sp.factorial(k1)) if k1 == k2 else 0
        assert_sym_equal(g, exp)


def test_cumulants_moments_round_trip():
    """<c^4> = <c^4>_M (1+a20), <w^4> = ..(1+a02), <c^2w^2> = ..(1+a11), and back."""
    assert_sym_equal(moment_from_cumulants(c_sq**2, "general"), d_t * (d_t + 2) / 4 * (1 + a20))
    assert_sym_equal(moment_from_cumulants(w_sq**2, "general"), d_r * (d_r + 2) / 4 * (1 + a02))
    assert_sym_equal(moment_from_cumulants(c_sq * w_sq, "general"), d_t * d_r / 4 * (1 + a11))
    moments = {(i, j, k): moment_from_cumulants(c_sq**i * w_sq**j * c_dot_w**k, "HS")
               for i, j, k in [(2, 0, 0), (0, 2, 0), (1, 1, 0), (0, 0, 2)]}
    for (p, q, r), sym in [((2, 0, 0), a20), ((0, 2, 0), a02), ((1, 1, 0), a11),
                           ((0, 0, 1), a00_1)]:
        back = cumulant_from_moments(p, q, r, "HS", lambda i, j, k: moments[(i, j, k)])
        assert sp.expand(back - sym) == 0
