"""Numeric API: registry, validation, broadcasting, SymPy-freedom, agreement with derivations.

Reproduces Table energy_production_rates and Eq. (expr_theta_M) of the thesis numerically.
"""
import json
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp
from thesis_ma_oracle import production_rates_thesis, theta_hcs_thesis

from kinetics_sym import numeric
from kinetics_sym.symbols import X, alpha, beta, kappa, theta

RNG = np.random.default_rng(20240613)
N = 6
PTS = dict(alpha=RNG.uniform(0, 1, N), beta=RNG.uniform(-1, 1, N), kappa=RNG.uniform(0.05, 1, N),
           theta=RNG.uniform(0.1, 5, N), X=RNG.uniform(0, 1, N))
RATE_ARGS = (alpha, beta, kappa, theta, X)


def test_fresh_interpreter_numeric_api_does_not_import_sympy():
    code = ("import sys, json, kinetics_sym, kinetics_sym.numeric as n;"
            "v = [n.theta_hcs('HS', alpha=0.8, beta=0.1, kappa=0.4),"
            " n.evaluate('xi_t', 'HD', alpha=0.8, beta=0.1, kappa=0.5, theta=1.2, X=0.1),"
            " n.collisional_moment(4, 2, 2, 'HS', alpha=.8, beta=.1, kappa=.4, theta=1.3)];"
            "print(json.dumps(['sympy' in sys.modules, v]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    loaded, values = json.loads(out)
    assert loaded is False and all(np.isfinite(values))


def test_public_api_is_reexported():
    import kinetics_sym

    for name in ("evaluate", "theta_hcs", "xi_t", "xi_r", "zeta", "zeta_Omega",
                 "collisional_moment"):
        assert getattr(kinetics_sym, name) is getattr(numeric, name)


def _rates(dims, pts):
    out = {}
    for name in ("zeta_Omega", "xi_t", "xi_r", "zeta"):
        entry = numeric.QUANTITIES[(name, "ma")]
        out[name] = numeric.evaluate(name, dims, **{k: v for k, v in pts.items()
                                                    if k in entry.params + entry.optional})
    return out


def _lambdified(expr, pts):
    return np.broadcast_to(sp.lambdify(RATE_ARGS, expr, "numpy")(*pts.values()), (N,))


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_rates_match_derived_expressions_with_mean_spin(dims):
    from kinetics_sym.derive.production import production_rates_ma

    derived = production_rates_ma(dims)
    for name, got in _rates(dims, PTS).items():
        np.testing.assert_allclose(got, _lambdified(derived[name], PTS), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_rates_match_thesis_table_without_mean_spin(dims):
    """Table energy_production_rates as printed, at X-tilde = 0 (the printed X-tilde terms
    differ from the derivation; the discrepancy is the derive layer's to document)."""
    pts = dict(PTS, X=np.zeros(N))
    printed = production_rates_thesis(dims)
    for name, got in _rates(dims, pts).items():
        np.testing.assert_allclose(got, _lambdified(printed[name], pts), rtol=1e-12, atol=1e-14)


def test_broadcasting_returns_floats_or_arrays():
    assert isinstance(numeric.zeta("HS", alpha=0.5, beta=0.2, kappa=0.4, theta=1.0), float)
    grid = numeric.theta_hcs("HD", alpha=np.linspace(0, 1, 4)[:, None],
                             beta=np.linspace(-0.5, 1, 5), kappa=0.5)
    assert grid.shape == (4, 5) and grid.flags.writeable
    const = numeric.zeta_Omega("HS", alpha=np.zeros((2, 3)), beta=0.5, kappa=0.4)
    assert const.shape == (2, 3) and np.allclose(const, 2 / 3 * 1.5 / 1.4)


@pytest.mark.parametrize("call, match", [
    (lambda: numeric.evaluate("nope", "HD"), "quantity='nope'.*allowed values"),
    (lambda: numeric.evaluate("xi_t", "HX", alpha=1, beta=1, kappa=1, theta=1), "dims='HX'"),
    (lambda: numeric.evaluate("xi_t", "HD", alpha=1, beta=1, kappa=1), "theta is required"),
    (lambda: numeric.evaluate("zeta_Omega", "HD", alpha=1, beta=1, kappa=1, theta=1),
     "theta is not a parameter"),
    (lambda: numeric.evaluate("xi_t", "HD", approx="sonine", alpha=1, beta=1, kappa=1,
                              theta=1), "approx='sonine'"),
    (lambda: numeric.theta_hcs("HD", alpha=1.5, beta=0, kappa=1), r"alpha=1.5.*\[0, 1\]"),
    (lambda: numeric.theta_hcs("HD", alpha=0.5, beta=-1.1, kappa=1), r"beta.*\[-1, 1\]"),
    (lambda: numeric.theta_hcs("HD", alpha=0.5, beta=0, kappa=0.0), r"kappa.*\(0, inf\)"),
    (lambda: numeric.xi_r("HS", alpha=0.5, beta=0, kappa=0.4, theta=-1), r"theta.*\(0, inf\)"),
    (lambda: numeric.theta_hcs("HD", alpha=[0.5, np.nan], beta=0, kappa=1), "alpha=.*nan"),
    (lambda: numeric.collisional_moment(-2, 0, 0, "HD", alpha=1, beta=1, kappa=1, theta=1),
     "p=-2"),
    (lambda: numeric.collisional_moment(3, 0, 0, "HD", alpha=1, beta=1, kappa=1, theta=1),
     "p=3.*even"),
    (lambda: numeric.collisional_moment(8, 0, 0, "HS", alpha=1, beta=1, kappa=1, theta=1),
     "outside the generated set"),
    (lambda: numeric.collisional_moment(0, 0, 3, "HS", alpha=1, beta=1, kappa=1, theta=1),
     "r=3"),
])
def test_validation_errors_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# ------------------------------------------------------------------ theta_HCS hard corners
def _mp_theta(dims):
    from kinetics_sym.derive.production import theta_hcs_ma

    return sp.lambdify((alpha, beta, kappa), theta_hcs_ma(dims), "mpmath")


BETAS = (-1 + 1e-12, -1 + 1e-8, -1 + 1e-4, -0.5, 0.0, 0.5, 1 - 1e-8, 1.0)
ALPHAS = (0.0, 1e-8, 0.5, 1 - 1e-8, 1.0)
KAPPAS = {"HD": (1e-10, 1e-4, 0.5, 1.0), "HS": (1e-10, 1e-4, 0.4, 2 / 3)}


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_theta_hcs_hard_corners_against_mpmath_50_digits(dims):
    f = _mp_theta(dims)
    a, b, k = np.meshgrid(ALPHAS, BETAS, KAPPAS[dims], indexing="ij")
    got = numeric.theta_hcs(dims, alpha=a, beta=b, kappa=k)
    worst = 0.0
    # sqrt(h^2 + r) + h cancels ~2 log10|h| digits for h << 0 (|h| up to 1e34 on this grid):
    # 150 working digits leave more than 50 correct digits in the reference.
    with mpmath.workdps(150):
        for idx in np.ndindex(a.shape):
            ref = f(mpmath.mpf(a[idx]), mpmath.mpf(b[idx]), mpmath.mpf(k[idx]))
            err = abs((mpmath.mpf(got[idx]) - ref) / ref)
            worst = max(worst, float(err))
            assert err < 1e-12, (dims, a[idx], b[idx], k[idx], got[idx], ref)
    assert worst < 1e-12


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_theta_hcs_limits(dims):
    k = {"HD": 0.5, "HS": 0.4}[dims]
    assert numeric.theta_hcs(dims, alpha=1.0, beta=1.0, kappa=k) == 1.0        # Pidduck
    assert numeric.theta_hcs(dims, alpha=1.0, beta=1.0, kappa=1e-9) == 1.0
    assert numeric.theta_hcs(dims, alpha=0.7, beta=-1.0, kappa=k) == np.inf    # smooth
    with pytest.raises(ValueError, match="elastic smooth"):                    # no HCS at all
        numeric.theta_hcs(dims, alpha=1.0, beta=-1.0, kappa=k)
    near = numeric.theta_hcs(dims, alpha=0.7, beta=np.array([-1 + 1e-4, -1 + 1e-8]), kappa=k)
    assert near[1] > near[0] > 1e6                                               # -> inf
    assert numeric.theta_hcs(dims, alpha=1.0, beta=-1 + 1e-12, kappa=k) < 1e-9  # alpha=1 path


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_theta_hcs_is_the_root_of_xi_t_equal_xi_r(dims):
    a, b = np.meshgrid(np.linspace(0, 1, 6), np.linspace(-0.9, 1, 7))
    k = {"HD": 0.5, "HS": 0.4}[dims]
    th = numeric.theta_hcs(dims, alpha=a, beta=b, kappa=k)
    xt = numeric.xi_t(dims, alpha=a, beta=b, kappa=k, theta=th)
    xr = numeric.xi_r(dims, alpha=a, beta=b, kappa=k, theta=th)
    np.testing.assert_allclose(xt, xr, rtol=1e-10, atol=1e-13)
    ref = sp.lambdify((alpha, beta, kappa), theta_hcs_thesis(dims), "numpy")(a, b, k)
    np.testing.assert_allclose(th, ref, rtol=1e-10)


# ------------------------------------------------------------------ collisional moments
@pytest.mark.parametrize("dims, orders", [
    ("HD", [(2, 0, 0), (0, 2, 0), (4, 2, 0), (6, 0, 0), (2, 2, 2)]),
    ("HS", [(2, 0, 0), (0, 2, 0), (2, 2, 2), (4, 0, 0), (0, 4, 1)]),
])
def test_moments_match_derivation(dims, orders):
    from kinetics_sym.derive.moments import collisional_moment

    pts = {k: v for k, v in PTS.items() if k != "X"}
    for p, q, r in orders:
        got = numeric.collisional_moment(p, q, r, dims, **pts)
        expr = collisional_moment(p, q, r, dims)
        ref = np.broadcast_to(sp.lambdify((alpha, beta, kappa, theta), expr, "numpy")(
            *pts.values()), (N,))
        np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-12)


def test_generated_moment_set_matches_the_regeneration_manifest():
    from kinetics_sym.generated import moments_ma_hd, moments_ma_hs
    from kinetics_sym.pipeline.moments import MOMENT_SKIP, moment_orders

    for dims, module in (("HD", moments_ma_hd), ("HS", moments_ma_hs)):
        assert module.__all__ == [f"mu_{p}_{q}_{r}" for p, q, r in moment_orders(dims)]
        for p, q, r in MOMENT_SKIP[dims] | {(8, 0, 0)}:
            with pytest.raises(ValueError, match="outside the generated set"):
                numeric.collisional_moment(p, q, r, dims, alpha=.5, beta=0, kappa=.4, theta=1)
    zero = numeric.collisional_moment(2, 2, 2, "HD", alpha=.5, beta=.2, kappa=.5, theta=1.1)
    assert zero == 0.0   # c.w = 0 for disks
    odd = numeric.collisional_moment(2, 2, 1, "HS", alpha=.5, beta=.2, kappa=.4, theta=1.1)
    assert odd == 0.0    # c.w is a pseudoscalar


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_mu20_and_mu02_are_the_energy_production_rates(dims):
    """xi_t = 2 mu_20 / (d_t K_dt), xi_r = 2 mu_02 / (d_r K_dt) (thesis, after Eq. coll_mom)."""
    d_t, d_r = {"HD": (2, 1), "HS": (3, 3)}[dims]
    k_dt = float(sp.sqrt(2) * sp.pi ** sp.Rational(d_t - 1, 2) / sp.gamma(sp.Rational(d_t, 2)))
    pts = {k: v for k, v in PTS.items() if k != "X"}
    mu20 = numeric.collisional_moment(2, 0, 0, dims, **pts)
    mu02 = numeric.collisional_moment(0, 2, 0, dims, **pts)
    np.testing.assert_allclose(2 * mu20 / (d_t * k_dt), numeric.xi_t(dims, **pts), rtol=1e-11)
    np.testing.assert_allclose(2 * mu02 / (d_r * k_dt), numeric.xi_r(dims, **pts), rtol=1e-11)
