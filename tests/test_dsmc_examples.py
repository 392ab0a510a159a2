"""Each example scene in docs/scenes/ does what its comment says: a short run checks the claim.

The runs are shortened (smaller N, shorter time) but keep the physics of the file. Published
formulas are oracles only (thesis equations named); each check also excludes a competing value.
"""
import math
import tomllib
from pathlib import Path

import pytest
from scipy import optimize

import kinetics_sym as ks
from kinetics_sym.dsmc import parse_scene, read_timeseries, run_scene

DOCS = Path(__file__).resolve().parents[1] / "docs" / "scenes"


def _run(tmp_path, name, run=None, obs=None, edit=None):
    raw = tomllib.loads((DOCS / name).read_text())
    raw["run"].update(run or {})
    raw["observables"].update(obs or {})
    if edit:
        edit(raw)
    summ = run_scene(parse_scene(raw), tmp_path / name, progress=False)
    return raw, summ, read_timeseries(tmp_path / name)


def _ma_quadratic_drag(alpha, xi0, gamma, d=2):
    """Maxwellian approximation of T_st/T_b under drag xi0 (1 + gamma m v^2/T_b) (xi0 = xi0/nu_b).

    From the Ito form (thesis Eq. eff_LE_Ito) with a Maxwellian at T:
    dT/dt|bath = 2 xi0 (T_b - T)(1 + gamma (d+2) T/T_b), and dT/dt|coll = -(1 - alpha^2)/d
    (T/T_b)^(1/2) T (Haff, nu = nu_b (T/T_b)^(1/2)).
    """
    def f(x):
        return 2 * xi0 * (1 - x) * (1 + gamma * (d + 2) * x) - (1 - alpha ** 2) / d * x ** 1.5
    return optimize.brentq(f, 1e-6, 1.0)


def _within(stat, value, k=4.0, floor=0.0):
    return abs(stat["mean"] - value) <= k * stat["sem"] + floor


@pytest.mark.parametrize("name", ["free_cooling_hd.toml", "free_cooling_hs.toml"])
def test_free_cooling_examples_reach_the_hcs(tmp_path, name):
    """Free cooling: T decreases monotonically and theta settles near theta_HCS (thesis Eq.
    expr_theta_M, within the MA's ~6% error), far from its initial value 1."""
    raw, summ, df = _run(tmp_path, name, run={"N": 4000, "collisions_per_particle": 8,
                                              "replicas": 1},
                         obs={"steady_from": 5})
    assert df["T"].is_monotonic_decreasing
    p = raw["particles"], raw["collisions"]
    th = float(ks.theta_hcs(p[0]["dims"], alpha=p[1]["alpha"], beta=p[1]["beta"],
                            kappa=p[0]["kappa"]))
    got = summ["steady"]["theta"]["mean"]
    assert abs(got / th - 1) < 0.08 and abs(got - 1.0) > 0.3, (got, th)


def test_langevin_linear_example_is_the_appendix_system(tmp_path):
    """T_st/T_b from Eq. Langevin_st_SA (first line, with the measured a2) at the appendix's
    xi0* = 0.89 = 2 xi0. Negative control: reading the file's xi0 as the appendix's xi0* (the old
    file's error) predicts a T_st outside the window."""
    raw, summ, _ = _run(tmp_path, "langevin_linear.toml",
                        run={"N": 5000, "time": 16, "replicas": 4},
                        obs={"steady_from_t": 6})
    alpha, d, xi0 = raw["collisions"]["alpha"], 2, raw["driving"]["xi0"]
    a2 = summ["steady"]["a2"]["mean"]
    m20 = 1 - alpha ** 2

    def t_st(xi_star):
        return optimize.brentq(lambda x: 1 / x - 1 - (m20 + 3 / 16 * m20 * a2) / (d * xi_star)
                               * math.sqrt(x), 1e-3, 1.0)
    T = summ["steady"]["T"]
    assert _within(T, t_st(2 * xi0), floor=0.005 * T["mean"]), (T, t_st(2 * xi0))
    assert not _within(T, t_st(xi0), floor=0.005 * T["mean"]), (T, t_st(xi0))


def test_stochastic_smooth_example_matches_eq_stochastic_st_sa(tmp_path):
    """Thesis Eq. Stochastic_st_SA (T_st/T_wn with its Sonine a2) for the file's alpha; the
    Maxwellian value (a2 = 0) differs by only 0.1%, so the competing value excluded is the
    eps = 0 steady state without the 1/2 of the white-noise variance (T x 2^(2/3))."""
    raw, summ, _ = _run(tmp_path, "stochastic_smooth.toml",
                        run={"N": 4000, "time": 20, "replicas": 4},
                        obs={"steady_from_t": 8, "record": ["T", "a2"]})
    alpha, d = raw["collisions"]["alpha"], 2
    a2 = 4 * (1 - alpha) * (1 - 2 * alpha ** 2) / (19 + 14 * d - 3 * alpha * (9 + 2 * d)
                                                   + 6 * (1 - alpha) * alpha ** 2)
    T_st = (d / (2 * (1 - alpha ** 2) * (1 + 3 / 16 * a2))) ** (2 / 3)
    T = summ["steady"]["T"]
    assert _within(T, T_st, floor=0.01 * T_st), (T, T_st)
    assert not _within(T, T_st * 2 ** (2 / 3), floor=0.01 * T_st)


def _ma_splitting(alpha, beta, kappa, eps, dims="HD"):
    """(T_st/T_wn, theta_st) of the derived Maxwellian approximation (Article 6, Eqs. 23;
    kinetics_sym.numeric.driven, docs/driven.md)."""
    kw = dict(driving="splitting", alpha=alpha, beta=beta, kappa=kappa, eps=eps)
    return ks.evaluate("T_st", dims, **kw), ks.evaluate("theta_st", dims, **kw)


def _ma_splitting_nu_at_T(alpha, beta, kappa, eps, dims="HD", d_t=2, d_r=1):
    """The same balance with the collision frequency taken at the mean T instead of T_t (the
    thesis's nu uses v_th = (2 tau_t T/m)^(1/2), Sec. IRHS): the unit slip the check must
    reject (negative control). -xi_t* nu T_t + (1-eps)/2 = 0, -xi_r* nu T_r + eps d_t/(2 d_r) = 0
    with nu/nu_wn = (T/T_wn)^(1/2)."""
    def eqs(p):
        tt, tr = p
        th, T = tr / tt, (d_t * tt + d_r * tr) / (d_t + d_r)
        xt = float(ks.xi_t(dims, alpha=alpha, beta=beta, kappa=kappa, theta=th))
        xr = float(ks.xi_r(dims, alpha=alpha, beta=beta, kappa=kappa, theta=th))
        return [-xt * math.sqrt(T) * tt + (1 - eps) / 2, -xr * math.sqrt(T) * tr
                + eps * d_t / (2 * d_r)]
    tt, tr = optimize.fsolve(eqs, [1.0, 1.0])
    return (d_t * tt + d_r * tr) / (d_t + d_r)


def test_splitting_example_steady_state_near_article6_ma(tmp_path):
    """theta_st and T_st of the example within 2% (+ 4 SEM) of the derived MA: the MA neglects
    the cumulants (a02 ~ 0.16; long runs, docs/dsmc.md: T 0.5% and theta 1.2% below the MA).
    Negative controls: the eps = 0 MA theta (a translational-only thermostat) and the MA with
    nu taken at T instead of T_t (T_st 3.6% lower) are excluded."""
    raw, summ, _ = _run(tmp_path, "splitting.toml", run={"N": 4000, "time": 30, "replicas": 4},
                        obs={"steady_from_t": 10, "every_t": 0.5})
    c, p, dr = raw["collisions"], raw["particles"], raw["driving"]
    T_ma, th_ma = _ma_splitting(c["alpha"], c["beta"], p["kappa"], dr["eps"])
    T, th = summ["steady"]["T"], summ["steady"]["theta"]
    assert abs(th["mean"] / th_ma - 1) < 0.02 + 4 * th["sem"] / th_ma, (th, th_ma)
    window_T = 0.01 + 4 * T["sem"] / T_ma
    assert abs(T["mean"] / T_ma - 1) < window_T, (T, T_ma)
    T_slip = _ma_splitting_nu_at_T(c["alpha"], c["beta"], p["kappa"], dr["eps"])
    assert abs(T["mean"] / T_slip - 1) > window_T, (T, T_slip)
    _, th0 = _ma_splitting(c["alpha"], c["beta"], p["kappa"], 0.0)
    assert abs(th["mean"] / th0 - 1) > 0.3


def test_langevin_quadratic_example_above_linear_drag(tmp_path):
    """T_st/T_b within 1.5% of the quadratic-drag MA and above the linear-drag MA (gamma = 0)."""
    raw, summ, _ = _run(tmp_path, "langevin_quadratic.toml",
                        run={"N": 2000, "time": 14, "replicas": 4},
                        obs={"steady_from_t": 6, "record": ["T", "a2"]})
    c, dr = raw["collisions"], raw["driving"]
    x = _ma_quadratic_drag(c["alpha"], dr["xi0"], dr["gamma"])
    x_lin = _ma_quadratic_drag(c["alpha"], dr["xi0"], 0.0)
    T = summ["steady"]["T"]
    assert _within(T, x, floor=0.015 * x), (T, x)
    assert T["mean"] - 4 * T["sem"] > x_lin, (T, x_lin)


def test_kovacs_example_jumps_between_the_two_baths(tmp_path):
    """Before the jump T relaxes to x T_b1; after it to x T_b2 (x the MA root, the same for both
    baths since xi0 is reduced by each bath's nu_b)."""
    raw, _, df = _run(tmp_path, "kovacs.toml", run={"N": 2000})
    dr = raw["driving"]
    x = _ma_quadratic_drag(raw["collisions"]["alpha"], dr["xi0"], dr["gamma"])
    at = raw["protocol"]["at_t"]
    before = df[(df["t"] > at - 4) & (df["t"] <= at)]["T"].mean()
    after = df[df["t"] > df["t"].max() - 5]["T"].mean()
    tb2 = raw["protocol"]["driving"]["T_b"]
    assert before == pytest.approx(x * dr["T_b"], rel=0.03)
    assert after == pytest.approx(x * tb2, rel=0.03)


def test_mpemba_example_prepares_two_hot_branches_and_quenches_them(tmp_path):
    """Branches thermalise at x T_b = x 3 and x 2, then both relax to x 1 after the quench."""
    raw, summ, df = _run(tmp_path, "mpemba.toml", run={"N": 1500})
    dr = raw["driving"]
    x = _ma_quadratic_drag(raw["collisions"]["alpha"], dr["xi0"], dr["gamma"])
    q = summ["quench_state"]
    assert q["A"]["T"] == pytest.approx(x * raw["protocol"]["A"]["T_b"], rel=0.04)
    assert q["B"]["T"] == pytest.approx(x * raw["protocol"]["B"]["T_b"], rel=0.04)
    for br in ("A", "B"):
        late = df[(df["branch"] == br) & (df["t"] > df["t"].max() - 3)]["T"].mean()
        assert late == pytest.approx(x * dr["T_b"], rel=0.03), (br, late)
