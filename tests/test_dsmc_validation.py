"""DSMC validations against independent expectations, with error bars.

Published formulas appear here as test oracles only (thesis equations named in each test).
Fast versions run by default; long versions are marked slow.
"""
import math

import numpy as np
import pytest

from kinetics_sym.dsmc import parse_scene, run_scene


def _run(tmp_path, name, raw):
    sc = parse_scene(raw)
    summary = run_scene(sc, tmp_path / name, progress=False)
    import pandas as pd
    return summary, pd.read_csv(tmp_path / name / "timeseries.csv")


def _scene(dims="HD", kappa=0.5, alpha=0.9, beta=0.0, driving=None, initial=None, N=20000,
           run=None, record=("T", "theta"), steady_from=None, steady_from_t=None, every=None,
           every_t=None, prob=0.02, seed=1, replicas=1):
    obs = {"record": list(record)}
    for k, v in (("every", every), ("every_t", every_t), ("steady_from", steady_from),
                 ("steady_from_t", steady_from_t)):
        if v is not None:
            obs[k] = v
    return {"particles": {"dims": dims, "kappa": kappa},
            "collisions": {"alpha": alpha, "beta": beta},
            "driving": driving or {"type": "none"},
            "initial": initial or {"type": "maxwellian", "T": 1.0, "theta": 1.0},
            "run": {"N": N, "seed": seed, "replicas": replicas,
                    "batch_prob": prob,
                    **(run or {})},
            "observables": obs}


def _within(stat, expect, k=4.0, floor=0.0):
    return abs(stat["mean"] - expect) <= k * stat["sem"] + floor


def test_elastic_smooth_gas_relaxes_to_and_stays_maxwellian(tmp_path):
    raw = _scene(alpha=1.0, beta=-1.0, initial={"type": "gamma", "a2": 0.4, "T": 1.0},
                 run={"collisions_per_particle": 10}, record=("T", "a2", "a3"),
                 every=0.25, steady_from=5, replicas=4)  # a2 ~ 0.4 exp(-0.9 s): 5e-3 at s = 5
    summ, df = _run(tmp_path, "el", raw)
    assert df["a2"].iloc[0] == pytest.approx(0.4, abs=0.05)
    for k in ("a2", "a3"):
        assert _within(summ["steady"][k], 0.0), (k, summ["steady"][k])
    assert np.allclose(df["T"], df["T"].iloc[0], rtol=1e-11)  # energy conserved


@pytest.mark.parametrize("dims,kappa", [("HD", 0.5), ("HS", 0.4)])
def test_pidduck_gas_conserves_energy_and_equilibrates(tmp_path, dims, kappa):
    raw = _scene(dims=dims, kappa=kappa, alpha=1.0, beta=1.0,
                 initial={"type": "maxwellian", "T": 1.0, "theta": 3.0},
                 run={"collisions_per_particle": 8}, N=2500, replicas=4,
                 record=("T", "theta", "a20", "a02", "a11"), every=0.25, steady_from=4)
    summ, df = _run(tmp_path, "pid", raw)
    np.testing.assert_allclose(df["T"], df["T"].iloc[0], rtol=1e-11)
    assert df["theta"].iloc[0] == pytest.approx(3.0, rel=0.05)
    assert _within(summ["steady"]["theta"], 1.0, floor=0.005)
    for k in ("a20", "a02", "a11"):
        assert _within(summ["steady"][k], 0.0, floor=0.003), (k, summ["steady"][k])
    assert summ["bound_violations"] == 0


def test_haff_law_in_s_and_t(tmp_path):
    """Smooth disks alpha = 0.8: T(s) = T0 exp(-2 zeta* s) (thesis Eq. Haffs_law_coll), with
    zeta* within 2% of the Maxwellian value (1 - alpha^2)/d_t, and T(t)^(-1/2) linear in t
    (Eq. Haffs_law) with the slope predicted from the counted s(t)."""
    alpha = 0.8
    raw = _scene(alpha=alpha, beta=-1.0, run={"collisions_per_particle": 12},
                 record=("T", "a2"), every=0.5, N=20000)
    summ, df = _run(tmp_path, "haff", raw)
    h = df[df["s"] >= 3]
    slope_s, _ = np.polyfit(h["s"], np.log(h["T"]), 1)
    zeta_star = -slope_s / 2
    assert zeta_star == pytest.approx((1 - alpha ** 2) / 2, rel=0.02)
    # exact DSMC-consistent check: ds/dt = r sqrt(T) in the HCS, so
    # d T^(-1/2)/dt = zeta*/... = -slope_s/2 * r
    rate = np.diff(h["s"]) / np.diff(h["t"]) / np.sqrt(h["T"].values[:-1] * h["T"].values[1:]) \
        ** 0.5
    r = float(np.mean(rate))
    inv = 1 / np.sqrt(h["T"])
    sl, ic = np.polyfit(h["t"], inv, 1)
    resid = inv - (sl * h["t"] + ic)
    assert np.max(np.abs(resid)) < 0.01 * inv.max()
    assert sl == pytest.approx(-slope_s / 2 * r, rel=0.02)
    # in local equilibrium ds/dt = nu/2 = sqrt(T)/2 in units of nu(T0)
    assert r == pytest.approx(0.5, rel=0.03)


def test_stochastic_thermostat_steady_state(tmp_path):
    """Thesis Eq. Stochastic_st_SA (inelastic smooth HD, splitting thermostat with eps = 0)."""
    alpha, d = 0.8, 2
    raw = _scene(alpha=alpha, beta=-1.0, driving={"type": "splitting", "T_wn": 1.0, "eps": 0.0},
                 initial={"type": "maxwellian", "T": 1.46}, run={"time": 40},
                 record=("T", "a2"), every_t=1.0, steady_from_t=15, N=10000)
    summ, _ = _run(tmp_path, "st", raw)
    a2 = 4 * (1 - alpha) * (1 - 2 * alpha ** 2) / (19 + 14 * d - 3 * alpha * (9 + 2 * d)
                                                   + 6 * (1 - alpha) * alpha ** 2)
    mu2 = (1 - alpha ** 2) * (1 + 3 / 16 * a2)
    T_st = (d / (2 * mu2)) ** (2 / 3)
    st = summ["steady"]
    assert _within(st["T"], T_st, floor=0.01 * T_st), (st["T"], T_st)
    assert _within(st["a2"], a2, floor=0.006), (st["a2"], a2)


def test_langevin_linear_drag_steady_state(tmp_path):
    """Thesis Eq. Langevin_st_SA (first line) for T_st/T_b, smooth HD, linear drag.

    The appendix measures time in units of nu_b/2 (its Eq. T_Langevin_ev has the Maxwellian
    cooling term 2 mu_2/d_t with mu_2^(0) = 1 - alpha^2, while zeta* = (1 - alpha^2)/d_t per nu_b),
    so its xi0* is 2 xi0/nu_b with our xi0 = xi0/nu_b. The printed a2 line has the wrong sign for
    alpha < 1/sqrt(2); a2 is checked against the Sonine approximation re-derived from the
    BFPE moment equations with the same mu coefficients:
    a2 = [(d+2) mu2^(0) - mu4^(0)] / [2 d (d+2) xi0/nu - (d+2) mu2^(1) + mu4^(1)].
    """
    from kinetics_sym.numeric.driven import drag_state

    alpha, xi0 = 0.6, 0.89
    raw = _scene(alpha=alpha, beta=-1.0,
                 driving={"type": "langevin", "xi0": xi0, "gamma": 0.0, "T_b": 1.0},
                 initial={"type": "maxwellian", "T": 0.5}, run={"time": 25},
                 record=("T", "a2"), every_t=0.5, steady_from_t=8, N=10000)
    summ, _ = _run(tmp_path, "lg", raw)
    # the derived (T, a2) Sonine steady state; tests/test_driven_numeric.py checks it against
    # the appendix's first line and the re-derived a2 above
    sa = drag_state("HD", approx="sonine", alpha=alpha, xi0=xi0, gamma=0.0)
    x, a2 = sa["T_st"], sa["a2"]
    st = summ["steady"]
    assert _within(st["T"], x, floor=0.01 * x), (st["T"], x)
    assert _within(st["a2"], a2, floor=0.003), (st["a2"], a2)


def _theta_ma(alpha, beta, kappa, d_t, d_r):
    """Thesis Eq. expr_theta_M (Maxwellian approximation of theta_HCS)."""
    h = (d_t * (1 + kappa) ** 2 / (2 * d_r * kappa * (1 + beta) ** 2)
         * (1 - alpha ** 2 - (1 - d_r / d_t * kappa) / (1 + kappa) * (1 - beta ** 2))
         + 0.5 * (1 - d_t / d_r))
    return math.sqrt(h * h + d_t / d_r) + h


#: cheap HCS runs at (0.9, 0): HD shares the run of test_hcs_validation's cheap point
HCS_RUNS = {"HD": dict(kappa=0.5, N=10000, s_max=20.0), "HS": dict(kappa=0.4, N=8000, s_max=24.0)}
DIMS = {"HD": (2, 1), "HS": (3, 3)}
#: allowance for the Sonine truncation error of the predicted MA error (long runs: DSMC theta
#: is 0.47% (HD) and 0.13% (HS) below theta_SA)
MA_ERROR_ALLOWANCE = 0.01


def _ma_error_accepted(theta: dict, theta_ma: float, expected_err: float) -> bool:
    """theta_DSMC/theta_MA - 1 equals the expected MA error within 3 SEM + the allowance."""
    err = theta["mean"] / theta_ma - 1.0
    return abs(err - expected_err) <= 3 * theta["sem"] / theta_ma + MA_ERROR_ALLOWANCE


def _ma_case(dims):
    from hcs_runs import hcs_summary

    from kinetics_sym.numeric import evaluate
    kw = HCS_RUNS[dims]
    p = {"alpha": 0.9, "beta": 0.0, "kappa": kw["kappa"]}
    theta = hcs_summary(dims, 0.9, 0.0, **kw)["steady"]["theta"]
    theta_ma = _theta_ma(0.9, 0.0, kw["kappa"], *DIMS[dims])
    expected = float(evaluate("theta_hcs", dims, approx="sonine", **p)) / theta_ma - 1.0
    return theta, theta_ma, expected


@pytest.mark.parametrize("dims", ["HD", "HS"])
def test_theta_hcs_against_maxwellian_approximation(dims):
    """At (0.9, 0) the MA theta_HCS (thesis Eq. expr_theta_M) overestimates theta by the
    amount of the Sonine correction (theta_SA/theta_MA - 1 = -5.0% HD, -4.7% HS); DSMC
    (>= 4 replicas, MSER window) must show that error, with its sign, within 3 SEM + 1%.

    The derived evaluator equals the printed equation (the oracle) to 1e-12.
    """
    from kinetics_sym.numeric import evaluate
    theta, theta_ma, expected = _ma_case(dims)
    kappa = HCS_RUNS[dims]["kappa"]
    assert float(evaluate("theta_hcs", dims, alpha=0.9, beta=0.0, kappa=kappa)) == \
        pytest.approx(theta_ma, rel=1e-12)
    assert expected < -0.04
    assert _ma_error_accepted(theta, theta_ma, expected), (theta, theta_ma, expected)


@pytest.mark.parametrize("dims", ["HD", "HS"])
@pytest.mark.parametrize("competitor", ["dsmc_equals_ma", "error_sign_flipped"])
def test_theta_hcs_ma_check_rejects_competitors(dims, competitor):
    """Negative control: the same check rejects a DSMC theta equal to theta_MA (no error) and
    one whose MA error has the opposite sign, at the measured SEM."""
    theta, theta_ma, expected = _ma_case(dims)
    fake = theta_ma if competitor == "dsmc_equals_ma" else theta_ma * (1.0 - expected)
    assert not _ma_error_accepted({"mean": fake, "sem": theta["sem"]}, theta_ma, expected)


#: a conflict-dropping batch scheme shifts a20 at HD (0.9, 0) by -0.005 at 6% per step
#: (docs/dsmc.md); scaled linearly to a step difference dp
DROPPING_BIAS_PER_P = -0.005 / 0.06


def _same_within(a, b, shift=0.0, k=4.0):
    return abs(a["mean"] + shift - b["mean"]) < k * math.hypot(a["sem"], b["sem"])


def test_step_does_not_bias_hcs_fast():
    """Batches of 50% vs 5% of the particles per step (HD (0.9, 0), N = 1e4 x 4 replicas,
    s <= 20, MSER window): theta and a20 agree within 4 combined SEMs, and a20 at 5% equals
    the p -> 0 limit of the long runs (-0.0240 +- 0.0003) within 3 SEMs + 0.001.

    Negative control: the a20 shift a conflict-dropping scheme would give over the same step
    difference (-0.005 per 0.06, i.e. -0.0375) is rejected by the same check. The errors are
    replica SEMs (4 replicas).
    """
    from hcs_runs import hcs_summary
    small = hcs_summary("HD", 0.9, 0.0, 0.5)["steady"]
    large = hcs_summary("HD", 0.9, 0.0, 0.5, batch_prob=0.5)["steady"]
    for k in ("theta", "a20"):
        assert _same_within(large[k], small[k]), (k, large[k], small[k])
    assert abs(small["a20"]["mean"] + 0.0240) < 3 * math.hypot(small["a20"]["sem"], 3e-4) + 1e-3
    shift = DROPPING_BIAS_PER_P * (0.5 - 0.05)
    assert not _same_within(large["a20"], small["a20"], shift=shift)


@pytest.mark.slow
def test_step_convergence_hcs_disks_a20(tmp_path):
    """Disks (0.9, 0, kappa 0.5) at N = 1e5: a20 and theta vs step, extrapolated to zero.

    4 replicas: with 2, each SEM rests on one degree of freedom and can come out 10x too small
    (a20 SEM 3e-5 against 4e-4 to 9e-4 at the other steps in one run).
    """
    probs = [0.06, 0.02, 0.005]
    out = {}
    for p in probs:
        raw = _scene(alpha=0.9, beta=0.0, run={"collisions_per_particle": 30}, N=100000,
                     record=("theta", "a20"), every=0.25, steady_from=8, prob=p, seed=7,
                     replicas=4)
        out[p] = _run(tmp_path, f"p{p}", raw)[0]["steady"]
    for k, expect in (("a20", -0.023), ("theta", None)):
        m = np.array([out[p][k]["mean"] for p in probs])
        e = np.array([out[p][k]["sem"] for p in probs])
        coef = np.polyfit(probs, m, 1, w=1 / e)
        zero = coef[1]
        for mi, ei in zip(m, e):
            assert abs(mi - zero) < 4 * ei + 1e-4, (k, m, e, zero)
        if expect is not None:
            assert abs(zero - expect) < 0.003, (k, zero)
