"""Smooth (IHS) Sonine approximation: linearised moments, hierarchy, HCS a2 / a3 (Article 2)."""
import numpy as np
import pytest
import sympy as sp

from kinetics_sym.derive.moments import collisional_integral
from kinetics_sym.derive.smooth import (smooth_evolution, smooth_hcs, smooth_moment_terms)
from kinetics_sym.derive.sonine import sonine_S
from kinetics_sym.symbols import K_dt, a2, a3, alpha, beta, c_sq, d_t
from kinetics_sym.testing import assert_sym_equal
from mc_collision import sample_integrand


def test_first_sonine_coefficients_match_thesis():
    """mu_2^(0), mu_2^(1), mu_4^(0), mu_4^(1) of the thesis (Sec. Art4 / Eq. coll. moments
    linearised in a2), there in units of K/2: oracle typed in here only."""
    unit = K_dt / 2
    t2, t4 = smooth_moment_terms(2), smooth_moment_terms(4)
    m20 = 1 - alpha**2
    assert_sym_equal(t2["M"] / unit, m20)
    assert_sym_equal(t2["a2"] / unit, sp.Rational(3, 16) * m20)
    assert_sym_equal(t4["M"] / unit, (d_t + sp.Rational(3, 2) + alpha**2) * m20)
    assert_sym_equal(t4["a2"] / unit, sp.Rational(3, 32) * (10 * d_t + 39 + 10 * alpha**2) * m20
                     + (d_t - 1) * (1 + alpha))


def test_van_noije_ernst_first_sonine_a2():
    """Classic first-Sonine a2 (van Noije & Ernst 1998), the a3 = 0 linear truncation."""
    vne = 16 * (1 - alpha) * (1 - 2 * alpha**2) / (9 + 24 * d_t + 8 * alpha * d_t - 41 * alpha
                                                   + 30 * alpha**2 * (1 - alpha))
    assert_sym_equal(smooth_hcs("general", "linear_a2")["a2"], vne)
    for dims, d in (("HD", 2), ("HS", 3)):
        assert_sym_equal(smooth_hcs(dims, "linear_a2")["a2"], vne.subs(d_t, d))


def test_hd_route_equals_explicit_route():
    """General-dimension engine specialised to d_t = 2 vs explicit Cartesian disks (beta=-1)."""
    for k in (2, 4):
        gen, exp = smooth_moment_terms(k, "HD"), smooth_moment_terms(k, "HD-explicit")
        for key in ("M", "a2", "a2a2"):
            assert_sym_equal(gen[key], exp[key])


def test_hcs_satisfies_moment_hierarchy():
    """Steady state of the evolution equations = Eq. (hierarchy_moms_IHS), linear in a2, a3."""
    for dims in ("HD", "HS"):
        h = smooth_hcs(dims, "linear")
        rhs = smooth_evolution(dims, "linear")
        for key in ("a2", "a3"):
            assert sp.cancel(rhs[key].subs({a2: h["a2"], a3: h["a3"]})) == 0
        # Pidduck-like elastic limit: Maxwellian
        assert h["a2"].subs(alpha, 1) == 0 and h["a3"].subs(alpha, 1) == 0


def test_linear_mu4_coefficient_monte_carlo():
    """-I[c^4] with weight 1 + a2 S2 on both particles: exact bilinear form vs MC quadrature."""
    t = smooth_moment_terms(4, "HS")
    av, a2v = 0.7, 0.3
    exact = float((t["M"] + a2v * t["a2"] + a2v**2 * t["a2a2"]).subs(alpha, av))
    s2 = sp.lambdify(c_sq, sonine_S(2, 3))
    mean, err = sample_integrand("HS", lambda c, w, x: c * c, av, -1.0, 0.4, 1.0, n=1_000_000,
                                 seed=3, weight=lambda c, w, x: 1 + a2v * s2(c))
    assert abs(-mean - exact) < 5 * err, (-mean, exact, err)


def test_numeric_smooth_variants():
    from kinetics_sym.numeric import evaluate

    for dims in ("HD", "HS"):
        assert evaluate("a2_hcs", dims, approx="sonine", alpha=1.0) == pytest.approx(0, abs=1e-14)
        lin = evaluate("a2_hcs", dims, approx="sonine", alpha=0.9, variant="linear_a2")
        quad = evaluate("a2_hcs", dims, approx="sonine", alpha=0.9, variant="quadratic_a2")
        assert quad == pytest.approx(lin, rel=2e-2)
        arr = evaluate("a3_hcs", dims, approx="sonine", alpha=np.array([0.5, 0.9]))
        assert arr.shape == (2,) and np.all(arr < 0)
    with pytest.raises(ValueError, match="variant"):
        evaluate("a2_hcs", "HD", approx="sonine", alpha=0.5, variant="cubic")


def test_rough_engine_reduces_to_smooth():
    """beta = -1: the rough engine with a S2 weight in c only is the smooth moment (no theta)."""
    w = sonine_S(2)
    rough = -collisional_integral(c_sq**2, "general", weight1=w).subs(beta, -1)
    assert not rough.has(sp.Symbol("theta", positive=True))
    assert sp.factor(rough).free_symbols <= {alpha, d_t}
