"""Driven steady states and transients: splitting thermostat (Article 6), Langevin drag (1, 4).

Registry entries over :mod:`.splitting` and :mod:`.drag` (generated evaluators
``kinetics_sym/generated/driven_ma.py``; derivations in :mod:`kinetics_sym.derive.splitting` and
:mod:`kinetics_sym.derive.drag`). Conventions are those
of the DSMC scenes (docs/driven.md): temperatures in units of T_wn (splitting) or T_b (drag),
time t* = nu_wn t or nu_b t, ``xi0`` = xi0/nu_b. Registered quantities (``driving=`` selects the
thermostat): ``T_st`` (splitting: ma; drag: ma | sonine | sonine_a3), ``theta_st`` (splitting,
ma), ``a2_st`` / ``a3_st`` (drag: sonine, sonine_a3 / sonine_a3), ``eps_cr`` (splitting, ma;
``T0`` = T(0)/T_st, ``theta0`` = theta(0)) and ``thermal_distance`` (``T`` = T/T_st).

Array points where a steady state does not exist are NaN with one counted
:class:`DrivenStateWarning` (``errors="raise"``: ValueError); a scalar input raises. Documented
values at the hard inputs: for the splitting thermostat eps = 0 and eps = 1 are regular
(theta_st finite for beta > -1); no dissipation (alpha = 1 and |beta| = 1) gives T_st = inf;
smooth particles (beta = -1) are a smooth gas (T_st = T_t,st = ((1-eps)
d_t/(2(1-alpha^2)))^(2/3), 0 at eps = 1, inf at alpha = 1) with no steady theta (NaN + warning).
For drag, gamma = 0 is linear drag and alpha = 1 gives the bath's Maxwellian (T_st = 1, a2 = a3
= 0) exactly.

>>> round(T_st("HD", driving="drag", alpha=1.0, xi0=1.0, gamma=0.1), 12)
1.0
>>> theta_st("HD", driving="splitting", alpha=0.8, beta=0.0, kappa=0.5, eps=0.0)
0.25
"""
from __future__ import annotations

from kinetics_sym.numeric.drag import (
    DRAG_APPROX,
    drag_evolve,
    drag_rhs,
    drag_state,
    kovacs_slope,
)
from kinetics_sym.numeric.registry import register_quantity
from kinetics_sym.numeric.splitting import (
    eps_cr,
    mpemba_splitting,
    overshoots,
    splitting_evolve,
    splitting_rhs,
    splitting_T_st,
    theta_st,
    thermal_distance,
)
from kinetics_sym.numeric.thermostat import DrivenStateWarning, check_errors, need_driving

__all__ = ["DrivenStateWarning", "DRIVINGS", "T_st", "theta_st", "a2_st", "a3_st", "eps_cr",
           "thermal_distance", "splitting_rhs", "splitting_evolve", "overshoots",
           "drag_state", "drag_rhs", "drag_evolve", "kovacs_slope", "mpemba_splitting"]

DRIVINGS = ("splitting", "drag")


def T_st(dims: str, *, driving: str, approx: str = "ma", alpha=None, beta=None, kappa=None,
         eps=None, xi0=None, gamma=None, errors: str = "nan"):
    """Steady temperature: T_st/T_wn (splitting, MA) or T_st/T_b (drag: ma|sonine|sonine_a3).

    Splitting: (T_t/T_wn)^(3/2) = d_t / (2 (d_t xi_t* + d_r theta xi_r*)) at theta_st.
    Drag: the physical root x^2 of the steady tau balance (MA: the unique positive root of a
    quartic in x = (T/T_b)^(1/2), Article 4 Eq. 18).

    >>> round(T_st("HD", driving="splitting", alpha=0.8, beta=0.0, kappa=0.5, eps=0.5), 6)
    1.134221
    """
    check_errors(errors)
    need_driving(driving, DRIVINGS, "T_st")
    if driving == "splitting":
        if approx != "ma":
            raise ValueError(f"approx={approx!r} is not allowed for T_st with driving=splitting; "
                             "allowed values: ma")
        return splitting_T_st(dims, alpha=alpha, beta=beta, kappa=kappa, eps=eps)
    return drag_state(dims, approx=approx, alpha=alpha, xi0=xi0, gamma=gamma,
                      errors=errors)["T_st"]


def a2_st(dims: str, *, driving: str = "drag", approx: str = "sonine", alpha=None, xi0=None,
          gamma=None, errors: str = "nan"):
    """Steady excess kurtosis a2 under Langevin drag (Sonine; positive for gamma > gamma_c
    = 1/(3(d_t+2)) near alpha = 1, Article 4)."""
    need_driving(driving, ("drag",), "a2_st")
    return drag_state(dims, approx=approx, alpha=alpha, xi0=xi0, gamma=gamma,
                      errors=errors)["a2"]


def a3_st(dims: str, *, driving: str = "drag", approx: str = "sonine_a3", alpha=None,
          xi0=None, gamma=None, errors: str = "nan"):
    """Steady sixth cumulant a3 under Langevin drag (extended Sonine scheme)."""
    need_driving(driving, ("drag",), "a3_st")
    return drag_state(dims, approx=approx, alpha=alpha, xi0=xi0, gamma=gamma,
                      errors=errors)["a3"]


# --------------------------------------------------------------------------- registry
_ALL = ("driving", "alpha", "beta", "kappa", "eps", "xi0", "gamma", "errors")


def _registered(name, approx, func, optional=_ALL):
    def entry(dims, **params):
        return func(dims, approx=approx, **params) if "approx" in func.__code__.co_varnames \
            else func(dims, **params)
    register_quantity(name, params=(), optional=optional, approx=approx,
                      summary=(func.__doc__ or "").split("\n")[0])(entry)


for _approx in DRAG_APPROX:
    _registered("T_st", _approx, T_st)
_registered("theta_st", "ma", theta_st)
for _approx in ("sonine", "sonine_a3"):
    _registered("a2_st", _approx, a2_st, ("driving", "alpha", "xi0", "gamma", "errors"))
_registered("a3_st", "sonine_a3", a3_st, ("driving", "alpha", "xi0", "gamma", "errors"))
_registered("eps_cr", "ma", eps_cr, ("driving", "T0", "theta0", "alpha", "beta", "kappa",
                                     "errors"))
_registered("thermal_distance", "ma", thermal_distance, ("T",))

