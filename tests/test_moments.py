"""Collisional-moment engine: general route vs explicit coordinates vs Monte Carlo quadrature,
and the derived thesis Table "energy_production_rates" and Eq. (expr_theta_M)."""
import math
import zlib

import pytest
import sympy as sp

from kinetics_sym.derive.moments import collisional_integral, collisional_moment
from kinetics_sym.derive.production import h_theta, production_rates_ma, theta_quadratic
from kinetics_sym.symbols import K_dt, X, alpha, beta, c_dot_w, c_sq, d_r, d_t, kappa, theta, w_sq
from kinetics_sym.testing import assert_sym_equal

from mc_collision import mean_spin_rate, sample_integrand

MANIFOLD = {"HD": {d_t: 2, d_r: 1}, "HS": {d_t: 3, d_r: 3}}


@pytest.mark.parametrize("dims", ["HD", "HS"])
@pytest.mark.parametrize("pq", [(2, 0), (0, 2), (4, 0), (2, 2), (0, 4), (6, 0)])
def test_general_route_equals_explicit_coordinates(dims, pq):
    general = collisional_moment(*pq, 0, "general").subs(MANIFOLD[dims])
    explicit = collisional_moment(*pq, 0, f"{dims}-explicit")
    assert_sym_equal(general, explicit, points=3)
    assert_sym_equal(collisional_moment(*pq, 0, dims), explicit, points=2)


@pytest.mark.parametrize("pqr", [(0, 0, 2), (2, 0, 2), (0, 2, 2), (2, 2, 2), (2, 0, 1)])
def test_spin_correlation_moments_sphere_routes(pqr):
    """(c.w)^r moments: planar-cross-product reduction vs explicit 3D cross products."""
    psi = c_sq ** (pqr[0] // 2) * w_sq ** (pqr[1] // 2) * c_dot_w ** pqr[2]
    explicit = collisional_integral(psi, "HS-explicit")
    assert_sym_equal(collisional_integral(psi, "HS"), explicit, points=2)
    if pqr[2] % 2:   # parity: a pseudoscalar moment vanishes
        assert explicit == 0 and collisional_moment(*pqr, "HS") == 0


@pytest.mark.parametrize("psi_mono", [(1, 1, 2), (2, 1, 0), (0, 2, 2), (1, 0, 1), (0, 0, 0)])
def test_reduced_hs_path_is_identical_to_the_full_expansion(psi_mono):
    """Centre-of-mass velocities averaged out first: the same expression, node for node."""
    from kinetics_sym.derive.moments import _expanded_integral
    from kinetics_sym.derive.moments_reduced_hs import reduced_hs_integral

    reduced = reduced_hs_integral(psi_mono)
    assert sp.srepr(reduced) == sp.srepr(_expanded_integral("HS", psi_mono, (0, 0, 0),
                                                            (0, 0, 0), False))


@pytest.mark.slow
@pytest.mark.parametrize("psi_mono", [(2, 2, 2), (3, 1, 2)])
def test_high_order_reduced_hs_moments_equal_the_full_expansion(psi_mono):
    """mu_44^(2), mu_62^(2): once in MOMENT_SKIP; the full expansion takes ~1-3 min, 0.5-1 GB."""
    from kinetics_sym.derive.moments import _expanded_integral
    from kinetics_sym.derive.moments_reduced_hs import reduced_hs_integral

    assert sp.srepr(reduced_hs_integral(psi_mono)) == sp.srepr(
        _expanded_integral("HS", psi_mono, (0, 0, 0), (0, 0, 0), False))


@pytest.mark.parametrize("pqr,point", [((4, 4, 2), (0.5, 0.6, 0.4, 1.7)),
                                       ((2, 6, 2), (0.9, 0.0, 0.5, 0.8))])
def test_formerly_skipped_hs_moments_match_monte_carlo(pqr, point):
    """Orders once in regenerate.MOMENT_SKIP (a few seconds cold) vs Monte Carlo quadrature."""
    p, q, r = pqr
    a, b, k, th = point
    exact = float(collisional_moment(p, q, r, "HS").subs({alpha: a, beta: b, kappa: k,
                                                          theta: th}))
    mean, err = sample_integrand("HS", lambda c, w, x: c ** (p // 2) * w ** (q // 2) * x**r,
                                 a, b, k, th, n=1_000_000, seed=p + 10 * q)
    assert abs(-mean - exact) < 5 * err, (-mean, err, exact)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_routes_agree_with_sonine_weights_and_mean_spin(dims):
    weight = 1 + sp.Rational(1, 3) * c_sq**2 - w_sq
    explicit = f"{dims}-explicit"
    for psi in (c_sq, w_sq, c_sq * w_sq):
        g = collisional_integral(psi, "general", weight1=weight).subs(MANIFOLD[dims])
        assert_sym_equal(g, collisional_integral(psi, explicit, weight1=weight), points=2)
    for psi in (c_sq, w_sq):
        g = collisional_integral(psi, "general", mean_spin=True).subs(MANIFOLD[dims])
        assert_sym_equal(g, collisional_integral(psi, explicit, mean_spin=True), points=2)
    if dims == "HS":
        w_cw = 1 + 3 * c_dot_w**2 - c_sq * w_sq
        assert_sym_equal(collisional_integral(c_sq, "HS", weight2=w_cw),
                         collisional_integral(c_sq, explicit, weight2=w_cw), points=2)


def test_smooth_cooling_rate_any_dimension():
    """beta = -1: mu_2 = K_{d_t} (1 - alpha^2)/2, i.e. zeta* = (1-alpha^2)/d_t (Eq. zeta_HCS_red_MA)."""
    mu = collisional_moment(2, 0, 0, "general").subs(beta, -1)
    assert_sym_equal(mu, K_dt * (1 - alpha**2) / 2)


POINTS = [(0.9, 0.0, 0.5, 0.8), (0.5, 0.6, 0.4, 1.7), (0.7, -0.7, 2 / 3, 0.3)]
PSIS = {"c2": (c_sq, lambda c, w, x: c), "w2": (w_sq, lambda c, w, x: w),
        "c4": (c_sq**2, lambda c, w, x: c * c), "c2w2": (c_sq * w_sq, lambda c, w, x: c * w),
        "cw2": (c_dot_w**2, lambda c, w, x: x * x)}


@pytest.mark.parametrize("dims", ["HD", "HS"])
@pytest.mark.parametrize("name", list(PSIS))
@pytest.mark.parametrize("point", POINTS[:2])
def test_closed_form_matches_monte_carlo_quadrature(dims, name, point):
    sym, fn = PSIS[name]
    if name == "cw2" and dims == "HD":
        pytest.skip("c.w = 0 for disks")
    a, b, k, th = point
    exact = float(collisional_integral(sym, dims).subs({alpha: a, beta: b, kappa: k, theta: th}))
    seed = zlib.crc32(name.encode()) % 1000  # the same in every process (unlike hash(str))
    mean, err = sample_integrand(dims, fn, a, b, k, th, n=1_000_000, seed=seed)
    assert abs(mean - exact) < 5 * err, (mean, err, exact)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_monte_carlo_with_sonine_weight_and_mean_spin(dims):
    a, b, k, th = POINTS[2]
    weight = 1 + sp.Rational(1, 10) * (c_sq**2 - 2 * c_sq)
    vals = {alpha: a, beta: b, kappa: k, theta: th}
    exact = float(collisional_integral(c_sq * w_sq, dims, weight1=weight, weight2=weight)
                  .subs(vals))
    mean, err = sample_integrand(dims, lambda c, w, x: c * w, a, b, k, th, n=1_000_000,
                                 weight=lambda c, w, x: 1 + (c * c - 2 * c) / 10)
    assert abs(mean - exact) < 5 * err
    for sym, fn in ((c_sq, lambda c, w, x: c), (w_sq, lambda c, w, x: w)):
        exact = float(collisional_integral(sym, dims, mean_spin=True).subs({**vals, X: 0.6}))
        mean, err = sample_integrand(dims, fn, a, b, k, th, n=1_000_000, X=0.6, seed=3)
        assert abs(mean - exact) < 5 * err


# ---- thesis Table "energy_production_rates" (oracle, typed from the thesis) -------------------
def _thesis_table(dt, dr, spin=X):
    """The table as printed, with the mean-spin term of xi_t and zeta written ``theta + spin``.

    Printed: spin = X-tilde. The derivation and the Monte Carlo quadrature give
    spin = theta X-tilde (the mean-spin energy I Omega^2 = d_r X T_r = d_r X theta T_t enters the
    translational balance through T_r); see docs/discrepancies.md.
    """
    xi_t = (1 - alpha**2) / dt + 2 * dr * kappa * (1 + beta) / (dt**2 * (1 + kappa) ** 2) * (
        (1 - beta) / 2 * (kappa + theta + spin) + 1 - theta - spin)
    xi_r = 2 * kappa * (1 + beta) / (dt * (1 + kappa) ** 2) * (
        (1 - beta) / (2 * kappa) * (kappa / theta + 1 + X) + 1 - 1 / theta + X)
    zeta = ((1 - alpha**2) / (dt + dr * theta) + (1 - beta**2) / (dt * (1 + kappa))
            * (sp.Rational(dr, dt)) / (1 + dr * theta / dt) * (kappa + theta + spin))
    zeta_omega = sp.Rational(2, dt) * (1 + beta) / (1 + kappa)
    return {"xi_t": xi_t, "xi_r": xi_r, "zeta": zeta, "zeta_Omega": zeta_omega}


@pytest.mark.parametrize("dims,dt,dr", [("HD", 2, 1), ("HS", 3, 3)])
def test_energy_production_rates_table(dims, dt, dr):
    derived = production_rates_ma(dims)
    general = production_rates_ma("general")
    explicit = production_rates_ma(f"{dims}-explicit")
    for name, oracle in _thesis_table(dt, dr, spin=theta * X).items():
        assert_sym_equal(derived[name], oracle)
        assert_sym_equal(explicit[name], oracle)
        assert_sym_equal(general[name].subs(MANIFOLD[dims]), oracle)
    printed = _thesis_table(dt, dr)
    for name in ("xi_t", "zeta"):   # the printed mean-spin term disagrees unless theta = 1
        assert sp.simplify(derived[name] - printed[name]) != 0
        assert sp.simplify((derived[name] - printed[name]).subs(theta, 1)) == 0
    for name in ("xi_r", "zeta_Omega"):
        assert_sym_equal(derived[name], printed[name])


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_zeta_omega_against_monte_carlo(dims):
    a, b, k, th = POINTS[1]
    dt = 2 if dims == "HD" else 3
    rate = float(production_rates_ma(dims)["zeta_Omega"].subs({beta: b, kappa: k}))
    mean, err = mean_spin_rate(dims, a, b, k, th, X=0.5, n=1_000_000)
    kd = math.sqrt(2) * math.pi ** ((dt - 1) / 2) / math.gamma(dt / 2)
    assert abs(-mean / kd - rate) < 5 * err / kd


# ---- theta_HCS, Eq. (expr_theta_M) -----------------------------------------------------------
def _thesis_h(dt, dr):
    return (dt * (1 + kappa) ** 2 / (2 * dr * kappa * (1 + beta) ** 2)
            * (1 - alpha**2 - (1 - sp.Rational(dr, dt) * kappa) / (1 + kappa) * (1 - beta**2))
            + sp.Rational(1, 2) * (1 - sp.Rational(dt, dr)))


@pytest.mark.parametrize("dims,dt,dr", [("HD", 2, 1), ("HS", 3, 3)])
def test_theta_hcs_closed_form(dims, dt, dr):
    a, b, c = theta_quadratic(dims)
    assert_sym_equal(c / a, -sp.Rational(dt, dr))   # product of roots: one positive root
    assert_sym_equal(h_theta(dims), _thesis_h(dt, dr))
    assert_sym_equal(h_theta("general").subs(MANIFOLD[dims]), _thesis_h(dt, dr))


def test_theta_general_dims_product_of_roots():
    a, _, c = theta_quadratic("general")
    assert_sym_equal(c / a, -d_t / d_r)


@pytest.mark.parametrize("dims,dt,dr", [("HD", 2, 1), ("HS", 3, 3)])
def test_pidduck_theta_is_one(dims, dt, dr):
    h = h_theta(dims).subs({alpha: 1, beta: 1})
    assert sp.simplify(sp.sqrt(h**2 + sp.Rational(dt, dr)) + h - 1) == 0


def test_odd_orders_are_rejected():
    with pytest.raises(ValueError, match="p=3"):
        collisional_moment(3, 0, 0, "HS")
    with pytest.raises(ValueError, match="r=-1"):
        collisional_moment(2, 0, -1, "HS")
    with pytest.raises(ValueError, match="dims"):
        collisional_moment(2, 0, 0, "XX")
