"""Langevin drag (Articles 1, 4): BFPE moment equations, MA quartic, Sonine steady states, limits.

Published formulas are oracles only: thesis Eqs. Langevin_st_SA (first line), T_Langevin_ev and
Stochastic_st_SA (van Noije & Ernst's a2), with the appendix's mu coefficients, and Article 4's
gamma_c = 1/(3(d_t+2)). Unit map (docs/driven.md): the appendix's time unit is 2/nu_b and its
xi0* is 2 xi0 (our xi0 = xi0/nu_b).
"""
import numpy as np
import sympy as sp

from kinetics_sym.derive.drag import (
    drag_evolution,
    drag_gamma_critical,
    drag_ma_quartic,
    drag_steady_cumulants,
    drag_steady_residual,
    x_sqrt,
)
from kinetics_sym.derive.fokker_planck import (
    drag_adjoint,
    moment_average,
    u_sq,
    white_noise_adjoint,
)
from kinetics_sym.derive.smooth import smooth_hcs, smooth_moment_terms
from kinetics_sym.symbols import K_dt, T_b, a2, alpha, d_t, gamma_drag, tau, xi0
from kinetics_sym.testing import assert_sym_equal

D = sp.Symbol("D", positive=True)


def test_drag_adjoint_matches_explicit_coordinates():
    """L^dagger psi = -xi v.grad psi + T_b div(xi grad psi) in explicit coordinates."""
    g, tb, x0 = sp.symbols("g T x0", positive=True)
    for d in (2, 3):
        v = sp.symbols(f"v1:{d + 1}", real=True)
        u = sum(c**2 for c in v)
        xi = x0 * (1 + g * u / tb)
        for k in (1, 2, 3):
            psi = u**k
            grad = [sp.diff(psi, c) for c in v]
            explicit = (-xi * sum(c * gc for c, gc in zip(v, grad))
                        + tb * sum(sp.diff(xi * gc, c) for c, gc in zip(v, grad)))
            ours = drag_adjoint(u_sq**k, d, x0, g, tb).subs(u_sq, u)
            assert sp.expand(explicit - ours) == 0


def _thesis_mu(d, a):
    """Appendix coefficients (thesis normalisation mu_2^(0) = 1 - alpha^2)."""
    m20 = 1 - a**2
    return {"m20": m20, "m40": (d + sp.Rational(3, 2) + a**2) * m20,
            "m21": sp.Rational(3, 16) * m20,
            "m41": sp.Rational(3, 32) * (10 * d + 39 + 10 * a**2) * m20 + (d - 1) * (1 + a)}


def test_smooth_moment_coefficients_equal_the_appendix_values():
    """Our mu_k are per K_d/2 of the thesis normalisation (mu_2^(0) = 1 - alpha^2)."""
    th = _thesis_mu(d_t, alpha)
    half_k = K_dt / 2
    t2, t4 = smooth_moment_terms(2, "general"), smooth_moment_terms(4, "general")
    for ours, theirs in ((t2["M"], th["m20"]), (t2["a2"], th["m21"]), (t4["M"], th["m40"]),
                         (t4["a2"], th["m41"])):
        assert_sym_equal(ours / half_k, theirs)


def test_ma_temperature_equation_is_the_appendix_one_in_its_units():
    """Eq. T_Langevin_ev: d tau/dt' = 2 (1 - tau) xi0' - (2 mu_2^(0)/d) tau^(3/2) with
    t' = nu_b t/2 and xi0' = 2 xi0 (gamma = 0)."""
    ours = drag_evolution("general", "ma")["tau"].subs({gamma_drag: 0, T_b: 1})
    xi_th = 2 * xi0
    theirs = 2 * (1 - tau) * xi_th - 2 * (1 - alpha**2) / d_t * tau ** sp.Rational(3, 2)
    assert_sym_equal(2 * ours, theirs)


def test_linear_drag_sonine_steady_state_vs_appendix():
    """First line of Eq. Langevin_st_SA; the second (a2) line as printed has the opposite sign
    for alpha < 1/sqrt(2). Our a2 equals the corrected line
    [(d+2) mu2^0 - mu4^0] / [mu4^1 - (d+2)(mu2^0 + mu2^1) + d (d+2) xi0' tau^(-3/2)]."""
    a2_st = drag_steady_cumulants("general", "sonine")["a2"].subs(gamma_drag, 0)
    th = _thesis_mu(d_t, alpha)
    xi_th = 2 * xi0
    corrected = (((d_t + 2) * th["m20"] - th["m40"])
                 / (th["m41"] - (d_t + 2) * (th["m20"] + th["m21"])
                    + d_t * (d_t + 2) * xi_th / x_sqrt**3))
    assert_sym_equal(a2_st, corrected)
    printed = ((th["m40"] - (d_t + 2) * th["m20"])
               / (th["m20"] - (d_t + 2) * (th["m20"] + th["m21"] - d_t * xi_th / x_sqrt**3)))
    pt = {d_t: 2, alpha: sp.Rational(3, 5), xi0: sp.Rational(89, 100), x_sqrt: sp.Rational(9, 10)}
    assert a2_st.subs(pt) > 0 and printed.subs(pt) < 0
    # first line: T_b/T - 1 = (mu2^0 + mu2^1 a2)/(d xi0') (T/T_b)^(1/2)
    res = drag_steady_residual("general", "sonine").subs(gamma_drag, 0)
    line1 = 1 / x_sqrt**2 - 1 - (th["m20"] + th["m21"] * a2_st) / (d_t * xi_th) * x_sqrt
    assert_sym_equal(res, 2 * xi0 * x_sqrt**2 * line1)


def test_no_drag_limit_is_the_white_noise_thermostat():
    """xi0 -> 0 at fixed xi0 T_b = D: the bath becomes a white noise of intensity chi^2 = 2 D."""
    for k in (1, 2, 3):
        drag = moment_average(drag_adjoint(u_sq**k, d_t, xi0, gamma_drag, D / xi0))
        limit = sp.limit(sp.expand(drag), xi0, 0)
        assert_sym_equal(limit, moment_average(white_noise_adjoint(u_sq**k, d_t, 2 * D)))


def test_no_drag_limit_gives_the_stochastic_thermostat_a2():
    """White-noise steady a2 from our Sonine equations with T_b = D/xi0, xi0 -> 0, and D fixed
    by the tau balance at a2 = 0 (consistent first order): van Noije & Ernst's
    16(1-alpha)(1-2alpha^2)/(73+56d-3alpha(35+8d)+30alpha^2(1-alpha)). The thesis's Eq.
    Stochastic_st_SA prints the variant a2/(1 + 3 a2/16) of the same first-order result (it
    keeps mu_2 = mu_2^(0)(1 + 3 a2/16) unexpanded in the balance); both agree to O(a2^2)."""
    ev = drag_evolution("general", "sonine")
    lim = {k: sp.limit(sp.expand(v.subs(T_b, D / xi0)), xi0, 0) for k, v in ev.items()}
    d_of = sp.solve(sp.Eq(lim["tau"].subs(a2, 0), 0), D)[0]
    eq = sp.expand(lim["a2"].subs(D, d_of))
    a2_st = sp.solve(sp.Eq(eq, 0), a2)[0]
    vne = 16 * (1 - alpha) * (1 - 2 * alpha**2) / (73 + 56 * d_t - 3 * alpha * (35 + 8 * d_t)
                                                   + 30 * alpha**2 * (1 - alpha))
    assert_sym_equal(a2_st, vne)
    printed = 4 * (1 - alpha) * (1 - 2 * alpha**2) / (19 + 14 * d_t - 3 * alpha * (9 + 2 * d_t)
                                                      + 6 * (1 - alpha) * alpha**2)
    assert_sym_equal(printed, a2_st / (1 + sp.Rational(3, 16) * a2_st))


def test_no_bath_limit_gives_the_hcs_cumulants():
    st = drag_steady_cumulants("general", "sonine")
    assert_sym_equal(st["a2"].subs(xi0, 0), smooth_hcs("general", "linear_a2")["a2"])
    # (a2, a3) scheme: exact comparison at rational points (its closed form is not factored)
    st3 = drag_steady_cumulants("HD", "sonine_a3")
    hcs = smooth_hcs("HD", "linear")
    for a in (sp.Rational(1, 3), sp.Rational(4, 5)):
        pt = {alpha: a, xi0: 0, gamma_drag: sp.Rational(1, 7), x_sqrt: sp.Rational(3, 4)}
        for k in ("a2", "a3"):
            assert sp.nsimplify(st3[k].subs(pt)) == hcs[k].subs(alpha, a)


def test_collisionless_and_elastic_limits_are_equilibrium():
    big = sp.Integer(10) ** 12
    for scheme in ("sonine", "sonine_a3"):
        st = drag_steady_cumulants("HD", scheme)
        res = drag_steady_residual("HD", scheme)
        # elastic gas: the Maxwellian at T_b is the steady state, for every xi0 and gamma
        assert sp.cancel(res.subs({alpha: 1, x_sqrt: 1})) == 0
        for v in st.values():
            assert sp.cancel(v.subs({alpha: 1, x_sqrt: 1})) == 0
            # collisionless (xi0 -> inf): a_j -> 0 at the limiting x = 1
            pt = {x_sqrt: 1, xi0: big, alpha: sp.Rational(1, 2), gamma_drag: sp.Rational(1, 10)}
            assert abs(v.subs(pt)) < 1e-10
    c = drag_ma_quartic("HD")
    quartic = sum(ci * x_sqrt ** (4 - i) for i, ci in enumerate(c))
    assert sp.expand((quartic / xi0).subs(x_sqrt, 1)) == sp.expand(c[1] / xi0)  # -> 0


def test_ma_quartic_has_one_positive_root_in_unit_interval():
    c = drag_ma_quartic("HD")
    rng = np.random.default_rng(0)
    for _ in range(30):
        pt = {alpha: rng.uniform(0, 1), xi0: 10 ** rng.uniform(-2, 2),
              gamma_drag: rng.uniform(0, 1)}
        coeffs = [float(ci.subs(pt)) for ci in c]
        roots = np.roots(coeffs)
        pos = [r.real for r in roots if abs(r.imag) < 1e-12 and r.real > 0]
        assert len(pos) == 1 and 0 < pos[0] <= 1 + 1e-12


def test_temperature_equation_couples_to_a2_through_the_drag_nonlinearity():
    """Article 4 Eq. 8: d tau/dt* contains -2 xi0 gamma (d+2) tau^2 a2 / T_b (drag part)."""
    ev = drag_evolution("general", "sonine")["tau"]
    coupling = sp.diff(ev, a2)
    kk = K_dt
    coll = -sp.diff(2 * tau * sp.sqrt(tau) * (smooth_moment_terms(2, "general")["a2"] * a2)
                    / kk / d_t, a2)
    assert_sym_equal(coupling - coll, -2 * xi0 * gamma_drag * (d_t + 2) * tau**2 / T_b)


def test_critical_gamma_is_article_4_value_and_controls_the_sign_of_a2():
    assert_sym_equal(drag_gamma_critical("general"), 1 / (3 * (d_t + 2)))
    gc = 1 / (3 * (2 + 2))
    st = drag_steady_cumulants("HD", "sonine")["a2"]
    res = drag_steady_residual("HD", "sonine")
    f_a2 = sp.lambdify((x_sqrt, alpha, xi0, gamma_drag), st)
    f_res = sp.lambdify((x_sqrt, alpha, xi0, gamma_drag), res)
    from scipy.optimize import brentq

    def a2_st(a, x0, g):
        x = brentq(lambda x: f_res(x, a, x0, g), 1e-3, 1.0 - 1e-15) if a < 1 else 1.0
        return f_a2(x, a, x0, g)
    for x0 in (1.0, 10.0):
        near = 0.98
        assert a2_st(near, x0, 1.2 * gc) > 0 > a2_st(near, x0, 0.8 * gc)
        assert all(a2_st(a, x0, 1.2 * gc) > 0 for a in np.linspace(0.0, 0.99, 12))
