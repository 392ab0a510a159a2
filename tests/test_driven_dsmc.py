"""Driven steady states, DSMC (kinetics_sym.dsmc.run_scene) vs theory: splitting thermostat (MA)
and quadratic Langevin drag (Sonine).

Splitting thermostat: rough disks alpha = 0.8, beta = 0, kappa = 1/2, eps = 1/2
(docs/scenes/splitting.toml), four replicas at small N. The window is 4 replica SEMs plus the
Maxwellian approximation's own gap (the MA neglects the cumulants; reference run N = 1e4 x 4,
docs/driven.md: theta 1.3% and T 0.4% below the MA; the driving step adds less than 0.2% at the
default dt_drive, docs/dsmc.md). Negative controls: the same window must reject the competing
values (the eps-independent eps = 0 state, the HCS theta, and the MA at eps = 0.45 and 0.55).
"""
import pytest

from kinetics_sym.dsmc import parse_scene, run_scene
from kinetics_sym.numeric import theta_hcs
from kinetics_sym.numeric.driven import T_st, theta_st

PARAMS = {"alpha": 0.8, "beta": 0.0, "kappa": 0.5}
GAP = {"theta": 0.03, "T": 0.02}   # relative allowance for the MA's known gap (see docstring)


@pytest.fixture(scope="module")
def steady(tmp_path_factory):
    raw = {"particles": {"dims": "HD", "kappa": PARAMS["kappa"]},
           "collisions": {"alpha": PARAMS["alpha"], "beta": PARAMS["beta"]},
           "driving": {"type": "splitting", "T_wn": 1.0, "eps": 0.5},
           "initial": {"type": "maxwellian", "T": 1.0, "theta": 1.0},
           "run": {"N": 2000, "seed": 11, "replicas": 4, "time": 25,
                   "workers": 2},
           "observables": {"record": ["T", "theta"], "every_t": 0.5, "steady_from_t": 8}}
    summary = run_scene(parse_scene(raw), tmp_path_factory.mktemp("split"), progress=False)
    return summary["steady"]


def _window(stat, value, gap):
    return 4.0 * stat["sem"] + gap * abs(value)


def test_splitting_steady_theta_matches_ma_and_rejects_competitors(steady):
    st = steady["theta"]
    ma = theta_st("HD", eps=0.5, **PARAMS)
    win = _window(st, ma, GAP["theta"])
    assert abs(st["mean"] - ma) <= win, (st, ma)
    competitors = {"eps=0": theta_st("HD", eps=0.0, **PARAMS),
                   "HCS": theta_hcs("HD", **PARAMS),
                   "eps=0.45": theta_st("HD", eps=0.45, **PARAMS),
                   "eps=0.55": theta_st("HD", eps=0.55, **PARAMS)}
    for name, value in competitors.items():
        assert abs(st["mean"] - value) > win, (name, value, st)


def test_splitting_steady_temperature_matches_ma_and_rejects_competitors(steady):
    st = steady["T"]
    ma = T_st("HD", driving="splitting", eps=0.5, **PARAMS)
    win = _window(st, ma, GAP["T"])
    assert abs(st["mean"] - ma) <= win, (st, ma)
    for eps in (0.0, 1.0):
        value = T_st("HD", driving="splitting", eps=eps, **PARAMS)
        assert abs(st["mean"] - value) > win, (eps, value, st)


def test_quadratic_drag_steady_state_matches_sonine_and_rejects_ma_and_linear_drag(tmp_path):
    """Smooth disks alpha = 0.7 under quadratic drag (xi0 = 0.3, gamma = 0.5 > gamma_c = 1/12):
    the drag nonlinearity makes a2_st > 0 and lowers the cooling. DSMC (N = 4000 x 4, t <= 20 so
    that the MSER window is not at its limit) must
    match the extended Sonine scheme (window: 4 SEM + 1.5% in T for the Euler-Ito step bias,
    + 0.01 in a2 for the truncation, cf. Article 4) and reject the MA (a2 = 0) and linear drag
    (gamma = 0: T_st = 0.733, a2 = 0.0003)."""
    from kinetics_sym.numeric.driven import drag_state

    kw = {"alpha": 0.7, "xi0": 0.3}
    raw = {"particles": {"dims": "HD"}, "collisions": {"alpha": kw["alpha"], "beta": -1.0},
           "driving": {"type": "langevin", "xi0": kw["xi0"], "gamma": 0.5, "T_b": 1.0},
           "initial": {"type": "maxwellian", "T": 0.85},
           "run": {"N": 4000, "seed": 51, "replicas": 4, "time": 20,
                   "workers": 2},
           "observables": {"record": ["T", "a2"], "every_t": 0.5, "steady_from_t": 5}}
    st = run_scene(parse_scene(raw), tmp_path / "drag", progress=False)["steady"]
    son = drag_state("HD", approx="sonine_a3", gamma=0.5, **kw)
    lin = drag_state("HD", approx="sonine_a3", gamma=0.0, **kw)
    win_t = _window(st["T"], son["T_st"], 0.015)
    win_a = 4.0 * st["a2"]["sem"] + 0.01
    assert abs(st["T"]["mean"] - son["T_st"]) <= win_t, (st["T"], son)
    assert abs(st["a2"]["mean"] - son["a2"]) <= win_a, (st["a2"], son)
    assert abs(st["T"]["mean"] - lin["T_st"]) > win_t
    for competitor in (0.0, lin["a2"]):            # MA, linear drag
        assert abs(st["a2"]["mean"] - competitor) > win_a, (competitor, st["a2"])
