"""Splitting thermostat (Article 6): derived energy balance, MA steady state, limits.

Oracles (never used by the code under test): the explicit-coordinate Laplacian, thesis Eq.
Stochastic_ev_MA (eps = 0, smooth), the classic translationally driven theta = kappa (1+beta)/
(1 + 2 kappa - beta), and equipartition at Pidduck's alpha = beta = 1.
"""
import sympy as sp

from kinetics_sym.derive.fokker_planck import laplacian_isotropic, u_sq
from kinetics_sym.derive.production import production_rates_ma
from kinetics_sym.derive.splitting import (
    Xi_r,
    Xi_t,
    splitting_evolution,
    splitting_injection,
    splitting_steady_ma,
)
from kinetics_sym.symbols import X, alpha, beta, d_r, d_t, eps, kappa, tau, theta
from kinetics_sym.testing import assert_sym_equal


def test_isotropic_laplacian_matches_explicit_coordinates():
    for d in (1, 2, 3):
        v = sp.symbols(f"v1:{d + 1}", real=True)
        u = sum(c**2 for c in v)
        for psi in (u_sq, u_sq**2, u_sq**3 + 2 * u_sq):
            explicit = sum(sp.diff(psi.subs(u_sq, u), c, 2) for c in v)
            assert sp.expand(explicit - laplacian_isotropic(psi, d).subs(u_sq, u)) == 0


def test_injection_splits_a_fixed_total_between_translations_and_rotations():
    inj = splitting_injection("general")
    assert_sym_equal(inj["T_t"], (1 - eps) / 2)
    # total T = (d_t T_t + d_r T_r)/(d_t + d_r) gains d_t/(2(d_t+d_r)) whatever eps
    assert_sym_equal((d_t * inj["T_t"] + d_r * inj["T_r"]) / (d_t + d_r), d_t / (2 * (d_t + d_r)))


def test_exact_equations_reduce_to_stochastic_thermostat_ma():
    """eps = 0 with frozen rotations: thesis Eq. Stochastic_ev_MA, dT/dt* = -zeta* T^(3/2) + 1/2,
    for the translational temperature (x_t = tau (d_t+d_r)/(d_t+d_r theta))."""
    ev = splitting_evolution("general", "exact")
    zeta = sp.Symbol("zeta_star")
    xt = tau * (d_t + d_r) / (d_t + d_r * theta)
    # d tau/dt with Xi_t = Xi_r = zeta* (HCS-like) equals -zeta* x_t^(1/2) tau + d_t/(2(d_t+d_r))
    lhs = ev["tau"].subs({Xi_t: zeta, Xi_r: zeta})
    assert_sym_equal(lhs, -zeta * sp.sqrt(xt) * tau + d_t / (2 * (d_t + d_r)))


def test_ma_closure_substitutes_the_derived_rates():
    ev_exact = splitting_evolution("HD", "exact")
    ev_ma = splitting_evolution("HD", "ma")
    rates = production_rates_ma("HD")
    sub = {Xi_t: rates["xi_t"].subs(X, 0), Xi_r: rates["xi_r"].subs(X, 0)}
    for k in ("tau", "theta"):
        assert_sym_equal(ev_exact[k].subs(sub), ev_ma[k])


def test_steady_state_is_a_fixed_point_of_the_ma_equations():
    for dims in ("HD", "HS"):
        st = splitting_steady_ma(dims)
        ev = splitting_evolution(dims, "ma")
        pt = {alpha: sp.Rational(4, 5), beta: sp.Rational(-1, 3), kappa: sp.Rational(2, 5),
              eps: sp.Rational(3, 10)}
        state = {theta: st["theta_st"].subs(pt), tau: st["tau_st"].subs(pt)}
        for k in ("tau", "theta"):
            assert abs(sp.N(ev[k].subs(pt).subs(state), 30)) < 1e-25, (dims, k)


def test_general_steady_theta_specialises_to_disks_and_spheres():
    gen = splitting_steady_ma("general")["theta_st"]
    for dims, (dt, dr) in (("HD", (2, 1)), ("HS", (3, 3))):
        assert_sym_equal(gen.subs({d_t: dt, d_r: dr}), splitting_steady_ma(dims)["theta_st"])


def test_steady_theta_limits():
    for dims in ("general", "HD", "HS"):
        th = splitting_steady_ma(dims)["theta_st"]
        # eps = 0: translationally driven value, independent of alpha
        assert_sym_equal(th.subs(eps, 0), kappa * (1 + beta) / (1 + 2 * kappa - beta))
        # Pidduck: equipartition for every eps
        assert_sym_equal(th.subs({alpha: 1, beta: 1}), 1)
    # eps = 1: the translational balance xi_t*(theta) = 0 alone
    for dims in ("HD", "HS"):
        th1 = splitting_steady_ma(dims)["theta_st"].subs(eps, 1)
        xt = production_rates_ma(dims)["xi_t"].subs(X, 0)
        assert_sym_equal(xt.subs(theta, th1), 0)


def test_steady_theta_increases_with_eps_and_temperature_is_positive():
    """Article 6: theta_st is an increasing function of eps (checked on a rational grid)."""
    st = splitting_steady_ma("HD")
    dth = sp.diff(st["theta_st"], eps)
    for a in (sp.Rational(1, 5), sp.Rational(7, 10), 1):
        for b in (sp.Rational(-9, 10), 0, sp.Rational(9, 10)):
            for k in (sp.Rational(1, 10), sp.Rational(1, 2), 1):
                for e in (0, sp.Rational(1, 2), 1):
                    pt = {alpha: a, beta: b, kappa: k, eps: e}
                    assert dth.subs(pt) > 0
                    if not (a == 1 and b == 1):
                        assert st["P_st"].subs(pt) > 0
