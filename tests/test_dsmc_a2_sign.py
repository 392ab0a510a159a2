"""The sign of the steady a2 of driven smooth disks: DSMC against theory, with negative controls.

Two thermostats (docs/dsmc.md, "Units and time"):

* the stochastic (white-noise) thermostat, thesis Eq. ``Stochastic_st_SA``, whose printed a2 is
  positive for alpha < 1/sqrt(2);
* linear Langevin drag, thesis Eq. ``Langevin_st_SA``. Its printed a2 line has the wrong sign
  for alpha < 1/sqrt(2); the first-order Sonine a2 re-derived from the same moment hierarchy
  (same mu coefficients, the appendix's xi0* = 2 xi0/nu_b) has the sign DSMC shows.

Each check is 3 replica SEMs (4 replicas, MSER window) plus an allowance for the Sonine
truncation, and a negative control feeds it the competing value (the sign-flipped a2, and for
Langevin the printed line) and requires it to be rejected.
"""
import math

import pytest
from scipy import optimize

from kinetics_sym.dsmc import parse_scene, run_scene

D = 2


def _a2_stochastic(alpha, d=D):
    """Thesis Eq. Stochastic_st_SA (second equation), as printed."""
    return (4 * (1 - alpha) * (1 - 2 * alpha ** 2)
            / (19 + 14 * d - 3 * alpha * (9 + 2 * d) + 6 * (1 - alpha) * alpha ** 2))


def _langevin_sa(alpha, xi0, d=D):
    """(T_st/T_b, a2 re-derived, a2 printed) for linear drag; xi0 = xi0/nu_b (our units).

    mu coefficients of thesis Eq. Langevin_st_SA. First line as printed with xi0* = 2 xi0;
    re-derived a2 = [(d+2) mu2^(0) - mu4^(0)] / [2 d (d+2) xi0/sqrt(x) - (d+2) mu2^(1) + mu4^(1)]
    (the fourth-moment balance of the BFPE, linear in a2), against the printed
    a2 = [mu4^(0) - (d+2) mu2^(0)] / [mu2^(0) - (d+2)(mu2^(0) + mu2^(1) - d xi0* x^(-3/2))].
    """
    m20 = 1 - alpha ** 2
    m40 = (d + 1.5 + alpha ** 2) * m20
    m21 = 3 / 16 * m20
    m41 = 3 / 32 * (10 * d + 39 + 10 * alpha ** 2) * m20 + (d - 1) * (1 + alpha)
    xi_th = 2 * xi0

    def eqs(p):
        x, a2 = p
        return [1 / x - 1 - (m20 + m21 * a2) / (d * xi_th) * math.sqrt(x),
                a2 - ((d + 2) * m20 - m40) / (2 * d * (d + 2) * xi0 / math.sqrt(x)
                                              - (d + 2) * m21 + m41)]
    x, a2 = optimize.fsolve(eqs, [0.8, 0.0])
    printed = (m40 - (d + 2) * m20) / (m20 - (d + 2) * (m20 + m21 - d * xi_th * x ** -1.5))
    return float(x), float(a2), float(printed)


_RUNS = {}


def _steady_a2(kind, tmp_path_factory):
    """4 replicas of smooth disks; alpha = 0.3 (stochastic) or 0.4 (Langevin, xi0 = 0.89)."""
    if kind not in _RUNS:
        if kind == "stochastic":
            alpha, drv, T0, t_end = 0.3, {"type": "splitting", "T_wn": 1.0, "eps": 0.0}, \
                1.0, 20.0
        else:
            alpha, drv, T0, t_end = 0.4, {"type": "langevin", "xi0": 0.89, "gamma": 0.0,
                                          "T_b": 1.0}, 0.8, 12.0
        raw = {"particles": {"dims": "HD", "kappa": 0.5},
               "collisions": {"alpha": alpha, "beta": -1.0}, "driving": drv,
               "initial": {"type": "maxwellian", "T": T0},
               "run": {"N": 1000 if kind == "stochastic" else 2000, "seed": 2, "replicas": 4,
                       "time": t_end},
               "observables": {"record": ["T", "a2"], "every_t": 0.25, "steady_from_t": 3.0}}
        summ = run_scene(parse_scene(raw), tmp_path_factory.mktemp(kind), progress=False)
        _RUNS[kind] = (alpha, summ["steady"]["a2"])
    return _RUNS[kind]


def _accepted(stat, pred, allowance):
    return abs(stat["mean"] - pred) <= 3 * stat["sem"] + allowance


#: Sonine truncation allowance (absolute): 20% of the predicted |a2|
ALLOW = 0.2


def _theory(kind, alpha):
    if kind == "stochastic":
        return {"theory": _a2_stochastic(alpha)}
    _, a2, printed = _langevin_sa(alpha, 0.89)
    return {"theory": a2, "printed": printed}


@pytest.mark.parametrize("kind", ["stochastic", "langevin"])
def test_steady_a2_has_the_predicted_sign(kind, tmp_path_factory):
    """DSMC a2 > 0 at alpha < 1/sqrt(2), and equals the (re-derived) Sonine value within the
    window; the window is narrower than the gap to the sign-flipped value."""
    alpha, st = _steady_a2(kind, tmp_path_factory)
    pred = _theory(kind, alpha)["theory"]
    assert pred > 0
    assert st["mean"] - 3 * st["sem"] > 0, st
    assert _accepted(st, pred, ALLOW * abs(pred)), (st, pred)
    assert 3 * st["sem"] + ALLOW * abs(pred) < abs(pred), st


@pytest.mark.parametrize("kind,competitor", [("stochastic", "flipped"), ("langevin", "flipped"),
                                             ("langevin", "printed")])
def test_steady_a2_check_rejects_competitors(kind, competitor, tmp_path_factory):
    """Negative control: the sign-flipped a2, and the printed Langevin line (negative here),
    are rejected by the same window."""
    alpha, st = _steady_a2(kind, tmp_path_factory)
    th = _theory(kind, alpha)
    fake = -th["theory"] if competitor == "flipped" else th["printed"]
    assert fake < 0
    assert not _accepted(st, fake, ALLOW * abs(th["theory"]))
