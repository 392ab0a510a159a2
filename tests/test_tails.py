"""High-velocity tails (issue 3, item 4): derivation, limits, numeric API, warnings, DSMC slope.

The published gamma_c^IHS (thesis Eq. HVT_IHS_KTGG) is typed in here only as a test oracle.
"""
import math
import warnings

import numpy as np
import pytest
import sympy as sp

from kinetics_sym.derive import tails
from kinetics_sym.numeric import QUANTITIES, Quantity, evaluate
from kinetics_sym.numeric.tails import (DivergentCumulantWarning, divergent_cumulants,
                                        first_divergent_orders, hcs_moments, warn_if_divergent)
from kinetics_sym.symbols import K_dt, d_r, d_t

DIMS = {"HD": (2, 1, 0.5), "HS": (3, 3, 0.4)}


def _oracle_gamma_c_ihs(dt, mu2):
    """Thesis Eq. (HVT_IHS_KTGG): gamma_c^IHS = d_t pi^((d_t-1)/2) / (mu_2 Gamma((d_t+1)/2))."""
    return dt * sp.pi ** ((dt - 1) / sp.Integer(2)) / (mu2 * sp.gamma((dt + 1) / sp.Integer(2)))


# --------------------------------------------------------------------------- derivation
def test_beta1_and_mean_loss_rate_two_routes():
    b1 = tails.beta_1()
    assert sp.simplify(b1 - sp.pi ** ((d_t - 1) / 2) / sp.gamma((d_t + 1) / 2)) == 0
    assert sp.simplify(tails.mean_loss_rate() - K_dt) == 0
    assert sp.simplify(tails.mean_loss_rate_direct() - K_dt) == 0
    for dt in (2, 3):
        assert float(tails.beta_1(sp.Integer(dt))) == pytest.approx(
            {2: 2.0, 3: math.pi}[dt], rel=1e-14)


def test_mean_relative_speed_monte_carlo():
    """<|c1 - c2|> for phi_M = pi^(-d/2) exp(-c^2) equals K/beta_1 (Monte Carlo, 1e6 pairs)."""
    rng = np.random.default_rng(5)
    for dt in (2, 3):
        g = rng.normal(0, math.sqrt(0.5), (2, 10**6, dt))
        mc = np.linalg.norm(g[0] - g[1], axis=1).mean()
        exact = float((tails.mean_loss_rate(sp.Integer(dt)) / tails.beta_1(sp.Integer(dt))))
        assert mc == pytest.approx(exact, rel=3e-3)


def test_drift_coefficients_are_euler():
    m20, m02 = tails.mu20, tails.mu02
    assert sp.simplify(tails.drift_coefficient(1, 0) - m20 / d_t) == 0
    assert sp.simplify(tails.drift_coefficient(0, 1) - m02 / d_r) == 0
    assert sp.simplify(tails.drift_coefficient(2, 2) - 2 * (m20 / d_t + m02 / d_r)) == 0


def test_drift_in_x_by_explicit_components():
    """Independent route for the c^2 w^2 drift: explicit HS components, f(x) = exp(-x)."""
    c = sp.symbols("c1:4", real=True)
    w = sp.symbols("w1:4", real=True)
    x = sum(ci**2 for ci in c) * sum(wi**2 for wi in w)
    f = sp.exp(-x)
    euler = (tails.mu20 / 3) * sum(ci * sp.diff(f, ci) for ci in c) + \
        (tails.mu02 / 3) * sum(wi * sp.diff(f, wi) for wi in w)
    D = tails.drift_coefficient(2, 2, sp.Integer(3), sp.Integer(3))
    assert sp.simplify(euler - D * x * (-f)) == 0


def test_general_exponents_and_smooth_limit_oracle():
    g = tails.tail_exponents("general")
    K = K_dt
    mu2 = sp.Symbol("mu_2", positive=True)
    # smooth limit: the IRHS gamma_c is the IHS one with mu_2 -> mu20 (thesis Art. 5 summary)
    assert sp.simplify(g["gamma_c"].subs(tails.mu20, mu2) - _oracle_gamma_c_ihs(d_t, mu2)) == 0
    assert sp.simplify(g["gamma_w"] - (1 + d_r * K / tails.mu02)) == 0
    assert sp.simplify(g["gamma_cw"] - (1 + K / (2 * (tails.mu20 / d_t + tails.mu02 / d_r)))) == 0
    for dims, (dt, dr, _) in DIMS.items():
        gd = tails.tail_exponents(dims)
        sub = {d_t: dt, d_r: dr}
        for name in g:
            assert sp.simplify(gd[name] - g[name].subs(sub)) == 0, (dims, name)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_smooth_particles_give_ihs_gamma_c(dims):
    """beta = -1: translational HCS of IHS; MA mu_2 = K (1 - alpha^2)/2 in the oracle."""
    dt, _, kappa = DIMS[dims]
    for a in (0.3, 0.7, 0.95):
        mu2 = float(K_dt.subs(d_t, dt)) * (1 - a * a) / 2
        oracle = float(_oracle_gamma_c_ihs(sp.Integer(dt), sp.Float(mu2)))
        assert evaluate("gamma_c", dims, alpha=a, beta=-1.0, kappa=kappa) == pytest.approx(
            oracle, rel=1e-12)
        assert evaluate("gamma_w", dims, alpha=a, beta=-1.0, kappa=kappa) == math.inf
        assert evaluate("gamma_cw", dims, alpha=a, beta=-1.0, kappa=kappa) == math.inf


# --------------------------------------------------------------------------- numeric
@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_numeric_routes_agree_and_hcs_identities(dims):
    """mu-route (registry) = generated MA functions of theta at theta_HCS; HCS identities."""
    from kinetics_sym.generated import tails as gen

    _, _, kappa = DIMS[dims]
    dt = DIMS[dims][0]
    for a, b in ((0.9, 0.0), (0.7, -0.5), (0.5, 0.9), (0.3, 0.3)):
        p = {"alpha": a, "beta": b, "kappa": kappa}
        th = evaluate("theta_hcs", dims, **p)
        z = evaluate("zeta", dims, theta=th, **p)
        for name in ("gamma_c", "gamma_w", "gamma_cw"):
            reg = evaluate(name, dims, **p)
            direct = float(getattr(gen, f"{name}_ma_{dims}")(a, b, kappa, th))
            assert reg == pytest.approx(direct, rel=1e-10), name
        K = math.sqrt(2) * math.pi ** ((dt - 1) / 2) / math.gamma(dt / 2)
        b1 = math.pi ** ((dt - 1) / 2) / math.gamma((dt + 1) / 2)
        assert evaluate("gamma_w", dims, **p) == pytest.approx(1 + 2 / z, rel=1e-10)
        assert evaluate("gamma_cw", dims, **p) == pytest.approx(1 + 1 / (2 * z), rel=1e-10)
        assert evaluate("gamma_c", dims, **p) == pytest.approx(2 * b1 / (K * z), rel=1e-10)
        m20, m02 = hcs_moments(dims, alpha=a, beta=b, kappa=kappa)
        assert m20 / dt == pytest.approx(m02 / DIMS[dims][1], rel=1e-10)   # HCS balance


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_limits_pidduck_and_quasi_smooth(dims):
    kappa = DIMS[dims][2]
    for name in ("gamma_c", "gamma_w", "gamma_cw"):
        assert evaluate(name, dims, alpha=1.0, beta=1.0, kappa=kappa) == math.inf
    # beta -> -1 (alpha < 1): zeta*_HCS ~ (1 + beta), so every exponent grows like 1/(1 + beta)
    g3 = evaluate("gamma_w", dims, alpha=0.8, beta=-1 + 1e-3, kappa=kappa)
    g4 = evaluate("gamma_w", dims, alpha=0.8, beta=-1 + 1e-4, kappa=kappa)
    assert g4 / g3 == pytest.approx(10.0, rel=2e-2)
    # near elastic at fixed beta the tails survive (rotational dissipation): finite exponents
    assert np.isfinite(evaluate("gamma_w", dims, alpha=1.0, beta=0.0, kappa=kappa))


def test_arrays_broadcast():
    a = np.array([0.5, 0.7, 0.9])
    out = evaluate("gamma_w", "HD", alpha=a, beta=0.0, kappa=0.5)
    assert out.shape == (3,)
    assert out[0] == pytest.approx(evaluate("gamma_w", "HD", alpha=0.5, beta=0.0, kappa=0.5))


def test_ranges_are_validated():
    with pytest.raises(ValueError, match="alpha"):
        evaluate("gamma_c", "HD", alpha=1.5, beta=0.0, kappa=0.5)
    with pytest.raises(ValueError, match="approx"):
        hcs_moments("HD", "exact", alpha=0.9, beta=0.0, kappa=0.5)


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_sonine_mu20_reduces_to_ma_and_sonine_exponents(dims):
    """Generated Sonine mu20 at zero cumulants = MA mu20; Sonine exponents near MA ones."""
    from kinetics_sym.generated import tails as gen

    dt, _, kappa = DIMS[dims]
    K = math.sqrt(2) * math.pi ** ((dt - 1) / 2) / math.gamma(dt / 2)
    ncum = 3 if dims == "HD" else 4
    for a, b, th in ((0.9, 0.0, 0.5), (0.6, 0.4, 1.7)):
        xt = evaluate("xi_t", dims, alpha=a, beta=b, kappa=kappa, theta=th)
        mu = float(getattr(gen, f"mu20_sonine_{dims}")(a, b, kappa, th, *([0.0] * ncum)))
        assert mu == pytest.approx(dt * K * xt / 2, rel=1e-12)
    if ("theta_hcs", "sonine") not in QUANTITIES:
        pytest.skip("Sonine HCS not registered")
    p = {"alpha": 0.9, "beta": 0.5, "kappa": kappa}
    try:
        vals = {n: evaluate(n, dims, approx="sonine", **p) for n in ("gamma_c", "gamma_w",
                                                                      "gamma_cw")}
    except ValueError as exc:   # Sonine fixed point not found (Sonine layer)
        pytest.skip(str(exc))
    for n, v in vals.items():
        assert v == pytest.approx(evaluate(n, dims, **p), rel=0.05), n
    # HCS identities hold for the Sonine exponents too (mu02/d_r = mu20/d_t)
    assert vals["gamma_cw"] - 1 == pytest.approx((vals["gamma_w"] - 1) / 4, rel=1e-10)


# --------------------------------------------------------------------------- divergences
def test_divergent_cumulants_consistent_with_exponents():
    for dims, (_, _, kappa) in DIMS.items():
        for a, b in ((0.9, 0.0), (0.5, 0.0), (0.0, 0.0), (0.7, -0.5)):
            p = {"alpha": a, "beta": b, "kappa": kappa}
            gw, gcw = evaluate("gamma_w", dims, **p), evaluate("gamma_cw", dims, **p)
            names = divergent_cumulants(dims, a, b, kappa, max_order=8)
            q, j = first_divergent_orders(dims, **p)
            for qq in range(1, 9):
                assert (f"a0{qq}" in names) == (2 * qq >= gw - 1)
            assert f"a0{q}" in names and (q == 1 or f"a0{q - 1}" not in names)
            for jj in range(1, 9):
                assert (f"a{jj}{jj}" in names) == (jj >= gcw - 1 or 2 * jj >= gw - 1)
            assert j >= gcw - 1 and j - 1 < gcw - 1
    assert divergent_cumulants("HD", 1.0, 1.0, 0.5) == []          # Pidduck
    assert divergent_cumulants("HD", 0.9, -1.0, 0.5) == []         # smooth


def test_warn_if_divergent_and_evaluate_hook():
    p = {"alpha": 0.5, "beta": 0.0, "kappa": 0.5}
    with pytest.warns(DivergentCumulantWarning, match="a03_hcs"):
        assert warn_if_divergent("a03_hcs", "HD", **p)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not warn_if_divergent("a20_hcs", "HD", **p)
        assert not warn_if_divergent("a02_hcs", "HD", **p)   # gamma_w ~ 6.1: a02 finite
        assert not warn_if_divergent("theta_hcs", "HD", **p)
    # evaluate() warns for any quantity tagged "cumulant" (a dummy one here)
    key = ("a03_hcs", "ma")
    assert key not in QUANTITIES
    QUANTITIES[key] = Quantity("a03_hcs", "ma", ("alpha", "beta", "kappa"), (),
                               lambda dims, **kw: 0.0, "dummy", ("cumulant",))
    try:
        with pytest.warns(DivergentCumulantWarning):
            evaluate("a03_hcs", "HD", **p)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            evaluate("a03_hcs", "HD", alpha=0.95, beta=0.0, kappa=0.5)
    finally:
        del QUANTITIES[key]


# --------------------------------------------------------------------------- CLI, golden
def test_cli_eval_and_latex(capsys):
    from kinetics_sym.cli.main import main

    assert main(["eval", "gamma_w", "--dims", "HD", "--alpha", "0.9", "--beta", "0",
                 "--kappa", "0.5"]) == 0
    out = capsys.readouterr().out
    assert float(out.strip().split()[-1]) == pytest.approx(
        evaluate("gamma_w", "HD", alpha=0.9, beta=0.0, kappa=0.5))
    assert main(["latex", "gamma_w"]) == 0
    assert "mu_{02}" in capsys.readouterr().out


# --------------------------------------------------------------------------- DSMC
def _w_hist(dims, a, b, N, replicas, s_max, s_from, seed=1, tmp=None):
    import sys
    from pathlib import Path

    import pandas as pd

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "derivations"))
    import validate_hcs as v

    from kinetics_sym.dsmc import run_scene

    run = {"N": N, "replicas": replicas, "s_max": s_max, "s_from": s_from,
           "batch_prob": 0.05}
    run_scene(v.scene_for(dims, a, b, run, seed=seed), tmp, progress=False)
    h = pd.read_csv(Path(tmp) / "histograms.csv")
    return h[h.quantity == "hist_w"]


def _slope(h, window):
    """-d log P_w/d log w over the window (least squares, as derivations/validate_hcs.py), and
    its standard error propagated from the replica SEMs of the bins."""
    x = np.sqrt(h.bin_lo * h.bin_hi).to_numpy()
    pdf, sem = h.pdf_steady.to_numpy(), h.pdf_steady_sem.to_numpy()
    m = (x > window[0]) & (x < window[1]) & (pdf > 0) & (sem > 0)
    lx = np.log(x[m])
    dx = lx - lx.mean()
    slope = -float(dx @ np.log(pdf[m]) / (dx @ dx))
    se = float(np.sqrt(np.sum(dx ** 2 * (sem[m] / pdf[m]) ** 2)) / (dx @ dx))
    return slope, se


def _w_slope(dims, a, b, N, replicas, s_max, s_from, window, seed=1, tmp=None):
    return _slope(_w_hist(dims, a, b, N, replicas, s_max, s_from, seed, tmp), window)[0]


def _slope_accepted(fit, prediction, allowance):
    slope, se = fit
    return abs(slope - prediction) <= 3 * se + allowance * prediction


_TAIL_FITS = {}


def _fast_fit(dims, a, b, tmp_path_factory):
    key = (dims, a, b)
    if key not in _TAIL_FITS:
        h = _w_hist(dims, a, b, 10000, 4, 10.0, 4.0, tmp=tmp_path_factory.mktemp("tail"))
        _TAIL_FITS[key] = _slope(h, (2.0, 5.0))
    return _TAIL_FITS[key]


#: the fast points: HS (0.7, 0), where the gain correction moves gamma_w from 8.99 to 6.54
#: (long-run fit 6.43), and HD (0.7, 0.5), the loss-dominated disk case (7.85; fit 7.74)
FAST_TAILS = {("HS", 0.7, 0.0): ("loss_gain", "loss", 0.10),
              ("HD", 0.7, 0.5): ("loss", None, 0.08)}


@pytest.mark.parametrize("point", list(FAST_TAILS))
def test_dsmc_rotational_tail_slope_fast(point, tmp_path_factory):
    """Log-log slope of the steady |w| histogram over 2 < w < 5 (N = 1e4 x 4 replicas,
    s <= 10, window s >= 4) against gamma_w, within 3 SE of the fit plus an allowance for the
    pre-asymptotic window: 10% at HS (0.7, 0) for the gain-corrected exponent, and the 8% of
    the long runs at HD (0.7, 0.5) for the loss-only one (measured 7.56-7.86 over 3 seeds;
    HS 6.30-6.63). At HD (0.7, 0.5) the two models differ by 1%, so only HS tells them apart.
    """
    dims, a, b = point
    model, _, allowance = FAST_TAILS[point]
    kappa = 0.5 if dims == "HD" else 0.4
    pred = evaluate("gamma_w", dims, alpha=a, beta=b, kappa=kappa, tail_model=model)
    fit = _fast_fit(dims, a, b, tmp_path_factory)
    assert fit[1] < 0.05 * pred
    assert _slope_accepted(fit, pred, allowance), (fit, pred)


def test_dsmc_rotational_tail_slope_rejects_loss_only_exponent(tmp_path_factory):
    """Negative control: at HS (0.7, 0) the same check fed the loss-only gamma_w (8.99)
    rejects it."""
    point = ("HS", 0.7, 0.0)
    model, competitor, allowance = FAST_TAILS[point]
    pred = evaluate("gamma_w", "HS", alpha=0.7, beta=0.0, kappa=0.4, tail_model=competitor)
    assert not _slope_accepted(_fast_fit(*point, tmp_path_factory), pred, allowance)


@pytest.mark.slow
def test_dsmc_rotational_tail_slope_long(tmp_path):
    """Longer HD runs at beta >= 0 (where loss dominance holds): slope within 8% of gamma_w."""
    for a, b in ((0.5, 0.0), (0.7, 0.5), (0.9, 0.0)):
        slope = _w_slope("HD", a, b, 100000, 2, 16.0, 6.0, (2.0, 6.0), tmp=tmp_path / f"{a}_{b}")
        gw = evaluate("gamma_w", "HD", alpha=a, beta=b, kappa=0.5)
        assert slope == pytest.approx(gw, rel=0.08), (a, b)
