"""Flux-moment relaxation rates (pair-invariant engine): general route vs explicit coordinates,
Monte Carlo quadrature of the collision integral, one-particle engine, and the smooth limit."""
import math

import numpy as np
import pytest
import sympy as sp

from kinetics_sym.derive.flux_rates import (flux_norms, heat_flux_matrix, heat_flux_rates,
                                            shear_rate, temperature_rates)
from kinetics_sym.derive.moments import collisional_integral
from kinetics_sym.derive.pair_moments import pair_integral, vdot
from kinetics_sym.derive.production import production_rates_ma
from kinetics_sym.symbols import K_dt, X, alpha, beta, c_sq, d_r, d_t, kappa, theta, w_sq
from kinetics_sym.testing import assert_sym_equal

from mc_collision import _sample_collisions

MANIFOLD = {"HD": {d_t: 2, d_r: 1}, "HS": {d_t: 3, d_r: 3}}
DT = {"HD": (2, 1), "HS": (3, 3)}


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_general_route_equals_explicit_coordinates_shear(dims):
    """Symbolic (d_t, d_r) transverse decomposition vs explicit Cartesian cross products."""
    assert_sym_equal(shear_rate("general").subs(MANIFOLD[dims]), shear_rate(f"{dims}-explicit"),
                     points=2)


@pytest.mark.slow
@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_general_route_equals_explicit_coordinates_heat(dims):
    """Heat-flux matrix, both routes (~25 s cold; the default suite checks these entries
    against Monte Carlo quadrature, the smooth limit and Chapman & Cowling's Pidduck gas)."""
    general = heat_flux_matrix("general")
    explicit = heat_flux_matrix(f"{dims}-explicit")
    for key in ("tt", "tr", "rt", "rr"):
        assert_sym_equal(general[key].subs(MANIFOLD[dims]), explicit[key], points=2)
        assert_sym_equal(heat_flux_matrix(dims)[key], explicit[key], points=1)


@pytest.mark.parametrize("route", ["HD-explicit", "general"])
def test_pair_engine_reproduces_one_particle_engine(route):
    """Isotropic special cases of the pair engine equal the one-particle engine's integrals."""
    assert_sym_equal(pair_integral(vdot("c1p", "c1p") ** 2 * vdot("w2", "w2"), route),
                     collisional_integral(c_sq**2, route, weight2=w_sq), points=2)
    assert_sym_equal(pair_integral(vdot("w1p", "w1p") * vdot("c1", "c1"), route),
                     collisional_integral(w_sq, route, weight1=c_sq), points=2)


def _flux_integrands(dims, point, n, seed):
    """Monte Carlo samples of the shear and heat-flux integrands, both weight placements."""
    d_tv, d_rv = DT[dims]
    (c1, c2, w1, w2, c1p, w1p), rate = _sample_collisions(dims, *point, n, seed, 0.0)

    def d(a, b):
        return np.einsum("ij,ij->i", a, b)

    def pi_pi(a, b):
        return d(a, b) ** 2 - d(a, a) * d(b, b) / d_tv

    def s(kind, c, w):   # scalar factor of s_t = c (c^2 - (d_t+2)/2), s_r = c (w^2 - d_r/2)
        return d(c, c) - (d_tv + 2) / 2 if kind == "t" else d(w, w) - d_rv / 2

    out = {"Pi": rate * sum(pi_pi(c1p, ck) - pi_pi(c1, ck) for ck in (c1, c2))}
    for a in "tr":
        for b in "tr":
            out[a + b] = rate * sum(
                (d(c1p, ck) * s(a, c1p, w1p) - d(c1, ck) * s(a, c1, w1)) * s(b, ck, wk)
                for ck, wk in ((c1, w1), (c2, w2)))
    return out


@pytest.mark.parametrize("dims,point", [("HD", (0.6, 0.8, 0.9, 0.6)),
                                        ("HS", (0.6, 0.7, 0.4, 1.1))])
def test_rates_match_monte_carlo_quadrature(dims, point):
    """Closed forms vs a Monte Carlo quadrature of the collision integral (5 10^5 pairs).

    Agreement within 4.5 SEM; negative control: every entry, including the translational-
    rotational couplings, is more than 6 SEM away from zero, so dropping a coupling (or a sign
    error in it) would fail.
    """
    subs = dict(zip((alpha, beta, kappa, theta), map(sp.Rational, map(str, point))))
    k = float(K_dt.subs(d_t, DT[dims][0]))
    norms = flux_norms(dims)
    exact = {"Pi": -float(shear_rate(dims).subs(subs)) * k * float(norms["Pi"])}
    matrix = heat_flux_matrix(dims)
    for key in ("tt", "tr", "rt", "rr"):
        exact[key] = -float(matrix[key].subs(subs)) * k * float(norms[key[1]])
    samples = _flux_integrands(dims, point, 500_000, 11)
    for key, value in exact.items():
        mean = samples[key].mean()
        sem = samples[key].std(ddof=1) / math.sqrt(samples[key].size)
        assert abs(mean - value) < 4.5 * sem, (key, mean, value, sem)
        assert abs(value) > 6 * sem, (key, value, sem)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_temperature_rates_equal_theta_derivative_of_production_rates(dims):
    """Direct linearised integrals vs the production rates (an independent route).

    Scaling T_t -> T_t(1+e) changes v_th: d T_t/dt = -nu(T_t) xi_t*(theta) T_t with
    nu ~ T_t^(1/2) gives R_tt = (3/2) xi_t* - theta d xi_t*/d theta and R_tr = theta
    d xi_t*/d theta (similarly for r, with nu independent of T_r).
    """
    rates = {k: v.subs(X, 0) for k, v in production_rates_ma(dims).items()}
    r = temperature_rates(dims)
    for a, own in (("t", (1, 0)), ("r", (0, 1))):
        xi = rates[f"xi_{a}"]
        dxi = theta * sp.diff(xi, theta)
        assert_sym_equal(r[a + "t"], sp.Rational(1, 2) * xi + own[0] * xi - dxi, points=2)
        assert_sym_equal(r[a + "r"], dxi + own[1] * xi, points=2)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_smooth_limit_is_the_inelastic_smooth_first_sonine_rates(dims):
    """beta = -1: Brey-Dufty-Kim-Santos / Garzo-Dufty rates in d_t dimensions (oracle).

    Their rates are in units of nu_0 = n T / eta_0 (eta_0 the elastic first-Sonine viscosity),
    ours in units of nu = K n sigma^(d_t-1) (2 T_t/m)^(1/2): at T = T_t, nu_0 = 4 nu/(d_t+2).
    """
    d = DT[dims][0]
    to_ours = sp.Rational(4, d + 2)
    nu_eta = sp.Rational(3, 4 * d) * (1 - alpha + sp.Rational(2 * d, 3)) * (1 + alpha)
    nu_kappa = (1 + alpha) / d * (sp.Rational(d - 1, 2)
                                  + sp.Rational(3 * (d + 8), 16) * (1 - alpha))
    assert_sym_equal(shear_rate(dims).subs(beta, -1), to_ours * nu_eta)
    heat = heat_flux_rates(dims)
    assert_sym_equal(heat["nu_tt"].subs(beta, -1), to_ours * nu_kappa)
    assert heat["nu_tr"].subs(beta, -1) == 0 and heat["nu_rt"].subs(beta, -1) == 0
    # rotational heat flux of smooth particles: carried by the particles, relaxed by
    # momentum exchange only (self-diffusion-like rate)
    assert sp.factor(heat["nu_rr"].subs(beta, -1)) != 0
