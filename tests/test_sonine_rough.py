"""Rough (IRHS) Sonine approximation: linearised moments, ODEs, HCS, stability (Article 5)."""
import json
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from kinetics_sym.derive.rough_sonine import linearised_moments, moment_functions, rough_evolution
from kinetics_sym.derive.smooth import smooth_evolution
from kinetics_sym.derive.sonine import sonine_psi
from kinetics_sym.symbols import a2, a02, a11, a20, alpha, beta, d_r, d_t, kappa, theta
from kinetics_sym.testing import assert_sym_equal
from mc_collision import sample_integrand


@pytest.mark.slow
def test_general_route_specialises_to_hd_and_hs():
    """General (d_t, d_r) linearised moments specialised to (2, 1) and (3, 3) (~3 min)."""
    gen = linearised_moments("general")
    for dims, sub in (("HD", {d_t: 2, d_r: 1}), ("HS", {d_t: 3, d_r: 3})):
        spec = linearised_moments(dims)
        for name, terms in gen.items():
            for key, expr in terms.items():
                assert_sym_equal(expr.subs(sub), spec[name][key], points=2)


def test_hd_explicit_route_second_order():
    """Explicit Cartesian disks vs the general decomposition, Sonine-weighted mu_20, mu_02."""
    from kinetics_sym.derive.moments import collisional_integral
    from kinetics_sym.symbols import c_sq, w_sq

    for psi in (c_sq, w_sq):
        for pqr in ((2, 0, 0), (1, 1, 0)):
            wgt = sonine_psi(*pqr, dims="HD")
            assert_sym_equal(collisional_integral(psi, "HD", weight1=wgt),
                             collisional_integral(psi, "HD-explicit", weight1=wgt), points=2)


@pytest.mark.parametrize("dims,name,cum", [("HD", "mu_4_0_0", "a11"), ("HS", "mu_2_2_0", "a02"),
                                           ("HS", "mu_0_0_2", "a00_1")])
def test_linear_coefficient_monte_carlo(dims, name, cum):
    """Linear coefficient from MC with weights 1 +/- eps Psi (same samples: bilinear cancels)."""
    from kinetics_sym.derive.sonine import rough_cumulants
    from kinetics_sym.symbols import c_dot_w, c_sq, w_sq

    psi_expr, _ = moment_functions(dims)[name]
    pqr = rough_cumulants(dims)[cum][1]
    psi = sp.lambdify((c_sq, w_sq, c_dot_w), psi_expr)
    Psi = sp.lambdify((c_sq, w_sq, c_dot_w), sonine_psi(*pqr, dims=dims))
    pt = {alpha: 0.8, beta: 0.3, kappa: 0.4, theta: 1.3}
    eps = 0.2
    vals = [sample_integrand(dims, lambda c, w, x: psi(c, w, x) + 0 * c, 0.8, 0.3, 0.4, 1.3,
                             n=600_000, seed=11,
                             weight=lambda c, w, x, s=s: 1 + s * eps * Psi(c, w, x))
            for s in (1, -1)]
    mc = -(vals[0][0] - vals[1][0]) / (2 * eps)
    exact = float(linearised_moments(dims)[name][cum].subs(pt))
    err = (vals[0][1] + vals[1][1]) / (2 * eps)
    assert abs(mc - exact) < 5 * err + 1e-3 * abs(exact), (mc, exact, err)


def test_pidduck_fixed_point_and_smooth_limit():
    """alpha = beta = 1, theta = 1, cumulants 0 is stationary; beta = -1 decouples a20 = a2."""
    for dims in ("HD", "HS"):
        for variant in ("linear", "nonlinear"):
            rhs = rough_evolution(dims, variant)
            zero = {alpha: 1, beta: 1, theta: 1, **{s: 0 for s in rhs_syms(rhs)}}
            for expr in rhs.values():
                assert sp.cancel(sp.together(expr.subs(zero))) == 0
    smooth = smooth_evolution("HD", "linear_a2")["a2"].subs(a2, a20)
    rough = rough_evolution("HD", "linear")["a20"].subs({beta: -1, a02: 0, a11: 0})
    assert_sym_equal(rough, smooth, points=3)


def rhs_syms(rhs):
    names = {"a20", "a02", "a11", "a00_1"}
    return {s for e in rhs.values() for s in e.free_symbols if s.name in names}


def test_kappa_to_zero_translational_equation_is_smooth():
    """kappa -> 0 (no rotational inertia coupling): the a20 equation tends to the smooth one."""
    from kinetics_sym.numeric.sonine import a2_hcs, rhs

    for dims in ("HD", "HS"):
        n = 4 if dims == "HD" else 5
        x = [1.0, 0.05] + [0.0] * (n - 2)
        r = rhs(dims, x, alpha=0.7, beta=0.3, kappa=1e-9, variant="linear")[1]
        smooth = smooth_evolution(dims, "linear_a2")["a2"].subs(a2, 0.05)
        assert r == pytest.approx(float(smooth.subs(alpha, 0.7)), rel=1e-4)
        assert a2_hcs(dims, alpha=0.7, variant="linear_a2") > -1


def test_hcs_points_and_stability():
    from kinetics_sym.numeric import evaluate
    from kinetics_sym.numeric.sonine import hcs_state

    for dims, k in (("HD", 0.5), ("HS", 0.4)):
        h = hcs_state(dims, alpha=1.0, beta=1.0, kappa=k)
        assert h["theta"] == 1.0 and h["max_re_eig"] < 0
        for variant in ("linear", "nonlinear"):
            h = hcs_state(dims, alpha=0.9, beta=0.0, kappa=k, variant=variant)
            assert h["max_re_eig"] < 0
            assert h["theta"] == pytest.approx(h["theta_ma"], rel=0.1)
            assert abs(h["a20"]) < 0.05 and 0 < h["a02"] < 0.3
        th = evaluate("theta_hcs", dims, approx="sonine", alpha=0.95, beta=0.9, kappa=k)
        th_ma = evaluate("theta_hcs", dims, alpha=0.95, beta=0.9, kappa=k)
        assert th == pytest.approx(th_ma, rel=0.01)
    with pytest.raises(ValueError, match="a00_1"):
        evaluate("a00_1_hcs", "HD", approx="sonine", alpha=0.9, beta=0.0, kappa=0.5)
    with pytest.raises(ValueError, match="beta"):
        evaluate("a20_hcs", "HD", approx="sonine", alpha=0.9, beta=-1.0, kappa=0.5,
                 errors="raise")


def test_evolve_reaches_hcs_and_ma_matches_sonine_theta_equation():
    from kinetics_sym.numeric.sonine import evolve, hcs_state, rhs

    out = evolve("HD", alpha=0.9, beta=0.0, kappa=0.5, theta0=1.0, s_max=200.0)
    h = hcs_state("HD", alpha=0.9, beta=0.0, kappa=0.5)
    assert out["theta"][-1] == pytest.approx(h["theta"], rel=1e-5)
    assert out["a02"][-1] == pytest.approx(h["a02"], rel=1e-4)
    # at zero cumulants the Sonine theta equation is the MA one
    from kinetics_sym.numeric import xi_r, xi_t
    r = rhs("HS", [0.7, 0, 0, 0, 0], alpha=0.6, beta=0.2, kappa=0.4)[0]
    ma = 2 * 0.7 * (xi_t("HS", alpha=0.6, beta=0.2, kappa=0.4, theta=0.7)
                    - xi_r("HS", alpha=0.6, beta=0.2, kappa=0.4, theta=0.7))
    assert r == pytest.approx(ma, rel=1e-12)


def test_cli_eval_and_evolve():
    run = [sys.executable, "-m", "kinetics_sym.cli.main"]
    res = subprocess.run(run + ["eval", "a11_hcs", "--approx", "sonine", "--dims", "HS",
                                "--alpha", "0.9", "--beta", "0", "--kappa", "0.4", "--json"],
                         capture_output=True, text=True, check=True)
    assert json.loads(res.stdout)["value"] == pytest.approx(0.0727, abs=2e-3)
    res = subprocess.run(run + ["evolve", "--dims", "HD", "--alpha", "0.9", "--beta", "0",
                                "--kappa", "0.5", "--theta0", "1", "--a20", "0.1",
                                "--s-max", "5", "--json"], capture_output=True, text=True,
                         check=True)
    data = json.loads(res.stdout)
    assert data["a20"][0] == 0.1 and len(data["s"]) == len(data["theta"])
    res = subprocess.run(run + ["eval", "a00_1_hcs", "--approx", "sonine", "--dims", "HD",
                                "--alpha", "0.9", "--beta", "0", "--kappa", "0.5"],
                         capture_output=True, text=True)
    assert res.returncode == 2 and "a00_1" in res.stderr


_ = np


def test_latex_sonine_quantities():
    from kinetics_sym.cli.latex_cmd import derived_expression

    a2_hd = derived_expression("a2_hcs", "HD")
    assert a2_hd.subs(alpha, 1) == 0
    m = derived_expression("a20_hcs", "HD")
    assert m.shape == (3, 4)
    with pytest.raises(ValueError, match="a00_1"):
        derived_expression("a00_1_hcs", "HD")


def test_breakdown_is_flagged():
    """Where the fixed point has a02 of order one the SA is worse than the MA against DSMC
    (docs/validation.md); the API says so instead of returning the number silently."""
    import warnings

    from kinetics_sym.numeric.sonine import SonineBreakdownWarning, hcs_state
    with pytest.warns(SonineBreakdownWarning, match="a02"):
        hcs_state("HD", alpha=0.7, beta=-0.5, kappa=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SonineBreakdownWarning)
        state = hcs_state("HD", alpha=0.9, beta=0.0, kappa=0.5)
    assert abs(state["a02"]) < 0.3
