"""Gain-corrected rotational tail exponent gamma_w (thesis Article 5, tails; docs/tails.md).

Checks the large-spin map against the numeric DSMC collision rule, the gain average G against
Monte Carlo and mpmath, the loss-only limit, the beta -> -1 / Pidduck / kappa -> 0 corners and
the stored DSMC tail fits (tables/hcs_dsmc_validation.csv).
"""
import csv
import importlib
import math
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

from kinetics_sym.derive import tails, tails_gain
from kinetics_sym.dsmc.pair_update import CollisionModel, collide_block
from kinetics_sym.numeric import evaluate
from kinetics_sym.numeric.tails import divergent_cumulants, gamma_w
from kinetics_sym.numeric.tails_gain import solve_gain_balance, spin_averages
from kinetics_sym.symbols import beta, kappa
from kinetics_sym.testing import assert_sym_equal

ROOT = Path(__file__).resolve().parent.parent
DIMS = {"HD": (2, 1, 0.5), "HS": (3, 3, 0.4)}


def _lam(b, k):
    """Oracle lambda = 1 - bbar/kappa = 1 - (1 + beta)/(2 (1 + kappa))."""
    return 1 - (1 + b) / (2 * (1 + k))


def _G_mp(dims, p, lam):
    """E[r^p] by mpmath: HD lambda^p, HS int_0^1 (lambda^2 + (1 - lambda^2) x^2)^(p/2) dx."""
    mp.mp.dps = 30
    p, lam = mp.mpf(p), mp.mpf(lam)
    if dims == "HD":
        return lam ** p
    pts = {mp.mpf(0), lam / 4, lam, 4 * lam, mp.mpf(1)}
    pts |= {1 - mp.mpf(c) / (p * (1 - lam**2) + 1) for c in (10, 1, 0.1)}
    pts = sorted(t for t in pts if 0 <= t <= 1)
    return mp.quad(lambda x: (lam**2 + (1 - lam**2) * x**2) ** (p / 2), pts)


# --------------------------------------------------------------------------- (a) map, MC
def _collide_large_spin(dims, alpha, b, k, n, rng, w_big=1e6):
    """Apply the DSMC rule to n pairs with |w1| = w_big; returns (w1 hat, sigma, ratio, g)."""
    d_t, d_r, _ = DIMS[dims]
    model = CollisionModel(d_t, d_r, alpha, b, k)
    xi = rng.normal(size=(d_t + d_r, n)) / math.sqrt(2)
    xj = rng.normal(size=(d_t + d_r, n)) / math.sqrt(2)
    n1 = rng.normal(size=(d_r, n))
    n1 /= np.linalg.norm(n1, axis=0)
    xi[d_t:] = w_big * n1
    sig = rng.normal(size=(d_t, n))
    sig /= np.linalg.norm(sig, axis=0)
    g = xi[:d_t] - xj[:d_t]
    vn = np.einsum("ij,ij->j", sig, g)
    sig *= np.sign(vn)  # the rule's convention: sigma.g > 0
    vn = np.abs(vn)
    sig0 = sig.copy()
    collide_block(model, xi, xj, sig, vn)
    ratio = np.linalg.norm(xi[d_t:], axis=0) / w_big
    return n1, sig0, ratio, g


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_large_spin_map_matches_dsmc_rule(dims):
    """|w1'|/|w1| of the numeric rule at |w1| = 1e6 equals r(psi) of the derived map."""
    rng = np.random.default_rng(3)
    gen_lam = importlib.import_module("kinetics_sym.generated.tails")
    for alpha, b, k in ((0.9, 0.0, DIMS[dims][2]), (0.5, 0.7, 0.1), (0.7, -0.6, 1.0)):
        n1, sig, ratio, _ = _collide_large_spin(dims, alpha, b, k, 4000, rng)
        lam = float(getattr(gen_lam, f"spin_lambda_{dims}")(b, k))
        assert lam == pytest.approx(_lam(b, k), rel=1e-15)
        if dims == "HD":   # w normal to the plane: r = lambda for every sigma
            r = np.full_like(ratio, lam)
        else:
            cos = np.einsum("ij,ij->j", sig, n1)
            r = np.sqrt(cos**2 + lam**2 * (1 - cos**2))
        assert np.max(np.abs(ratio - r)) < 1e-5
    # the symbolic map: lambda and r^2 = cos^2 + lambda^2 sin^2
    m = tails_gain.large_spin_map(dims)
    assert_sym_equal(m["lambda"], 1 - (1 + beta) / (2 * (1 + kappa)))
    if dims == "HS":
        form = sp.cos(tails_gain.psi) ** 2 + m["lambda"] ** 2 * sp.sin(tails_gain.psi) ** 2
        assert sp.simplify(m["r_sq"] - form) == 0


def test_large_spin_map_any_sigma_hs():
    """For a general unit sigma: A = n - (bbar/kappa)(n - (sigma.n) sigma) (direct rules)."""
    from kinetics_sym.derive.collision_rules import direct_collision

    th, ph = sp.Rational(7, 10), sp.Rational(-13, 10)
    s = [sp.sin(th) * sp.cos(ph), sp.sin(th) * sp.sin(ph), sp.cos(th)]
    n = [sp.Rational(2, 7), sp.Rational(3, 7), sp.Rational(6, 7)]
    v = [sp.Rational(1, 3), -sp.Rational(1, 2), sp.Rational(2, 5)]
    w2 = [sp.Rational(1, 5), sp.Rational(3, 4), -1]
    W = tails_gain.W
    w1p = direct_collision(v, [0, 0, 0], [W * c for c in n], w2, s)[2]
    eps = tails_gain.spin_contraction("HS")
    sn = sum(a * b for a, b in zip(s, n))
    for comp, nc, sc in zip(w1p, n, s):
        assert sp.simplify(sp.diff(comp, W) - (nc - eps * (nc - sn * sc))) == 0


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_gain_average_monte_carlo(dims):
    """Collision-rate-weighted MC mean of (|w1'|/|w1|)^p (actual rule, isotropic sigma) = G(p)."""
    rng = np.random.default_rng(11)
    alpha, b, k = 0.8, 0.2, DIMS[dims][2]
    _, _, ratio, _g = _collide_large_spin(dims, alpha, b, k, 200000, rng)
    # sigma uniform on the full circle / sphere, independent of w1 (plain mean)
    lam = _lam(b, k)
    for p in (1.0, 3.25, 8.0):
        mc = float(np.mean(ratio**p))
        err = float(np.std(ratio**p) / math.sqrt(ratio.size))
        exact = float(_G_mp(dims, p, lam))
        assert abs(mc - exact) < 5 * err + 1e-12
        num = 1 - float(spin_averages(dims, p, 1 - lam)[1])
        assert num == pytest.approx(exact, rel=1e-12)


def test_gain_average_weighted_by_collision_kernel_hs():
    """With the kernel weight |sigma.g| (g independent of w1) the law of sigma stays isotropic."""
    rng = np.random.default_rng(5)
    _, sig, ratio, g = _collide_large_spin("HS", 0.8, 0.2, 0.4, 200000, rng)
    wts = np.abs(np.einsum("ij,ij->j", sig, g))
    wts /= wts.sum()
    lam = _lam(0.2, 0.4)
    for p in (2.0, 6.0):
        mc = float(np.sum(wts * ratio**p))
        err = float(np.sqrt(np.sum(wts**2 * (ratio**p - mc) ** 2)))
        assert abs(mc - float(_G_mp("HS", p, lam))) < 5 * err


# --------------------------------------------------------------------------- closed forms
def test_gain_average_closed_forms_two_routes():
    """Explicit coordinates (HD, HS) = the general 2F1 specialised; numeric check by mpmath."""
    G_gen = tails_gain.gain_average_general()
    lam, p = tails_gain.lam, tails_gain.p
    hd = sp.hyperexpand(G_gen.subs({tails.d_t: 2, tails.d_r: 1}))
    assert sp.simplify(hd - tails_gain.gain_average("HD")) == 0
    hs = tails_gain.gain_average("HS")
    assert hs == G_gen.subs({tails.d_t: 3, tails.d_r: 3})
    f = sp.lambdify((p, lam), hs, "mpmath")
    for pv, lv in ((3.25, 0.6), (8.0, 0.2), (0.5, 0.95)):
        assert float(f(pv, lv)) == pytest.approx(float(_G_mp("HS", pv, lv)), rel=1e-12)
    # E[-ln r]: closed form vs quadrature
    for dims in ("HD", "HS"):
        lm = sp.lambdify(lam, tails_gain.log_moment(dims), "mpmath")
        for lv in (0.1, 0.5, 0.99):
            assert float(lm(lv)) == pytest.approx(float(spin_averages(dims, 0.0, 1 - lv)[2]),
                                                  rel=1e-11)


@pytest.mark.parametrize("lam_v", [1e-4, 0.3, 0.9, 1 - 1e-6])
@pytest.mark.parametrize("p_v", [1e-3, 3.25, 40.0, 1e4, 1e9])
def test_hs_quadrature_against_mpmath(lam_v, p_v):
    G = float(_G_mp("HS", p_v, lam_v))
    _, L, _ = spin_averages("HS", p_v, 1 - lam_v)
    if G > 1e-6:
        assert 1 - float(L) == pytest.approx(G, rel=1e-11)
    assert float(L) == pytest.approx(1 - G, rel=1e-11, abs=1e-15)


# --------------------------------------------------------------------------- (b) loss-only
@pytest.mark.parametrize("dims", ["HD", "HS", "general"])
def test_g_to_zero_recovers_loss_only_symbolically(dims):
    assert_sym_equal(tails_gain.loss_only_root(dims), tails.tail_exponents(dims)["gamma_w"])


def test_g_to_zero_recovers_loss_only_numerically():
    """HD with lambda -> 0 (G = lambda^p -> 0): the root is 1 + R, the loss-only value."""
    R = np.array([2.5, 10.0, 300.0])
    assert np.allclose(solve_gain_balance("HD", R, 1 - 1e-12, 4.0), 1 + R, rtol=1e-12)
    # the physical corner kappa -> 0, beta = 1 (lambda = kappa/(1+kappa))
    kw = {"alpha": 0.6, "beta": 1.0, "kappa": 1e-8}
    assert gamma_w("HD", **kw, tail_model="loss_gain") == pytest.approx(gamma_w("HD", **kw),
                                                                        rel=1e-12)


# --------------------------------------------------------------------------- (c) size
def _table():
    with open(ROOT / "tables" / "hcs_dsmc_validation.csv") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_solution_solves_the_balance_and_lowers_gamma(dims):
    k = DIMS[dims][2]
    a = np.array([0.5, 0.7, 0.9, 0.9, 0.3])
    b = np.array([0.0, 0.5, 0.0, -0.5, 0.9])
    g = gamma_w(dims, alpha=a, beta=b, kappa=k, tail_model="loss_gain")
    g0 = gamma_w(dims, alpha=a, beta=b, kappa=k)
    assert np.all((g > 1) & (g < g0))
    for gi, g0i, bi in zip(g, g0, b):   # gamma - 1 = R (1 - G(gamma - 1)), G by mpmath
        G = float(_G_mp(dims, gi - 1, _lam(bi, k)))
        assert gi - 1 == pytest.approx((g0i - 1) * (1 - G), rel=1e-11)


def test_hd_correction_small_at_large_gamma_and_below_hs():
    """HD: < 5% at alpha = 0.9 and beta >= 0 (G = lambda^(gamma-1) small); not in general
    (16% at alpha = 0.5, beta = 0, where gamma_w ~ 6). Everywhere the HS correction is larger."""
    rel = {}
    for dims, k in (("HD", 0.5), ("HS", 0.4)):
        for a, b in ((0.9, 0.0), (0.9, 0.5), (0.7, 0.0), (0.7, 0.5), (0.7, 0.9), (0.5, 0.0)):
            g0 = gamma_w(dims, alpha=a, beta=b, kappa=k)
            rel[dims, a, b] = 1 - gamma_w(dims, alpha=a, beta=b, kappa=k,
                                          tail_model="loss_gain") / g0
    for (dims, a, b), r in rel.items():
        if dims == "HD" and a == 0.9:
            assert r < 0.05
        if dims == "HD":
            assert r < rel["HS", a, b]
    assert rel["HD", 0.5, 0.0] > 0.1   # the correction is not uniformly small for disks


# --------------------------------------------------------------------------- (d) corners
@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_limits_quasi_smooth_smooth_pidduck_kappa0(dims):
    d_t, d_r, k = DIMS[dims]
    limit = 3 + (d_r + 2) / (d_t + 1)
    qs = tails_gain.quasi_smooth_limit(dims)
    assert float(qs["gamma"]) == limit
    assert_sym_equal(tails_gain.quasi_smooth_limit("general")["gamma"].subs(
        {tails.d_t: d_t, tails.d_r: d_r}), sp.Rational(int(4 * limit), 4))
    # R_inf from the MA rates equals the second moment of the map with the partner term
    eps = sp.Symbol("epsilon", positive=True)
    E_u = sp.Rational(d_t - 1, d_r)
    assert_sym_equal(qs["R_inf"], 1 / (E_u * eps * (1 - eps)))
    b = -1 + np.array([1e-2, 1e-4, 1e-8, 1e-12, 1e-15])
    for a in (0.0, 0.5, 0.9):
        g = gamma_w(dims, alpha=a, beta=b, kappa=k, tail_model="loss_gain")
        assert np.all(np.isfinite(g))
        assert np.allclose(g[1:], limit, rtol=1e-3)
        assert abs(g[-1] - limit) < 1e-9
    # beta = -1 exactly (frozen rotations) and Pidduck: no algebraic tail, as in the loss model
    assert gamma_w(dims, alpha=0.7, beta=-1.0, kappa=k, tail_model="loss_gain") == math.inf
    assert gamma_w(dims, alpha=1.0, beta=1.0, kappa=k, tail_model="loss_gain") == math.inf
    # alpha = 1, small kappa: theta_HCS -> 0 for beta -> -1, no quasi-smooth limit, still finite
    g = gamma_w(dims, alpha=1.0, beta=-1 + np.array([1e-2, 1e-6]), kappa=0.4,
                tail_model="loss_gain")
    assert np.all(np.isfinite(g)) and np.all(g > 50)
    # kappa -> 0 and large kappa: finite, at most the loss-only value
    for kk in (1e-8, 1e-3, 50.0):
        for bb in (-0.9, 0.0, 1.0):
            g = gamma_w(dims, alpha=0.8, beta=bb, kappa=kk, tail_model="loss_gain")
            assert 1 < g <= gamma_w(dims, alpha=0.8, beta=bb, kappa=kk) * (1 + 1e-14)


def test_no_root_raises_and_bad_tail_model():
    with pytest.raises(ValueError, match="no root above gamma = 1"):
        solve_gain_balance("HS", 1.0, 0.5, 4.25)   # R E[-ln r] < 1 away from beta = -1
    with pytest.raises(ValueError, match="allowed values: loss, loss_gain"):
        gamma_w("HS", alpha=0.9, beta=0.0, kappa=0.4, tail_model="gain")
    with pytest.raises(ValueError, match="tail_model"):
        evaluate("gamma_cw", "HS", alpha=0.9, beta=0.0, kappa=0.4, tail_model="loss_gain")


def test_registry_cli_arrays_and_divergences(capsys):
    from kinetics_sym.cli.main import main

    kw = {"alpha": 0.9, "beta": 0.0, "kappa": 0.4}
    ref = gamma_w("HS", **kw, tail_model="loss_gain")
    assert evaluate("gamma_w", "HS", **kw, tail_model="loss_gain") == ref
    assert evaluate("gamma_w", "HS", approx="sonine", **kw, tail_model="loss") == \
        gamma_w("HS", "sonine", **kw)
    assert main(["eval", "gamma_w", "--dims", "HS", "--alpha", "0.9", "--beta", "0",
                 "--kappa", "0.4", "--tail-model", "loss_gain"]) == 0
    assert float(capsys.readouterr().out.strip()) == ref
    arr = gamma_w("HS", alpha=np.array([0.7, 0.9]), beta=0.0, kappa=0.4, tail_model="loss_gain")
    assert arr.shape == (2,) and arr[1] == ref
    loss = divergent_cumulants("HS", 0.9, 0.0, 0.4)
    gain = divergent_cumulants("HS", 0.9, 0.0, 0.4, tail_model="loss_gain")
    assert set(loss) < set(gain) and "a05" in gain and "a05" not in loss


# --------------------------------------------------------------------------- (e) DSMC
def test_hs_gain_closer_to_dsmc_fit():
    """HS, alpha >= 0.7, beta >= 0: the gain-corrected gamma_w is closer to the DSMC log-log
    slope (2 < w < 5) than the loss-only one (docs/tails.md); the table column is the API value.
    """
    rows = [r for r in _table() if r["dims"] == "HS" and float(r["alpha"]) >= 0.7
            and float(r["beta"]) >= 0]
    assert len(rows) >= 5
    for r in rows:
        kw = {"alpha": float(r["alpha"]), "beta": float(r["beta"]), "kappa": float(r["kappa"])}
        fit, loss = float(r["gamma_w_dsmc_fit"]), gamma_w("HS", **kw)
        gain = gamma_w("HS", **kw, tail_model="loss_gain")
        assert abs(gain - fit) < abs(loss - fit), r
        if "gamma_w_gain" in r:
            assert float(r["gamma_w_gain"]) == pytest.approx(gain, rel=1e-5)
