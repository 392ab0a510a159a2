"""Splitting thermostat (rough HD/HS, Article 6): exact energy balance, MA closure, steady state.

Stage "thermostats" of the pipeline. The homogeneous BFPE of thesis Eq. BFPE_epsilon_ST,

    df/dt - (nu_wn T_wn/4m) [(1-eps) (d/dv)^2 + eps (d_t m/(d_r I)) (d/domega)^2] f = J[f, f],

is a white noise of intensity chi_t^2 = nu_wn T_wn (1-eps)/(2m) on v and chi_r^2 =
nu_wn T_wn eps d_t/(2 d_r I) on omega (:mod:`.fokker_planck`). Reduced units: T_wn = m = 1,
time t* = nu_wn t, x_t = T_t/T_wn, x_r = T_r/T_wn, tau = T/T_wn, theta = T_r/T_t. The collision
frequency nu = K n sigma^(d_t-1) sqrt(2 T_t/m) (thesis Eq. freq_coll with v_th built on T_t)
is nu = nu_wn sqrt(x_t), and the energy production rates are xi_{t,r} = xi_{t,r}* nu
(Eqs. ev_eqs_Tt_Tr). Moments of v^2 and omega^2 then give, exactly (no closure yet),

    dx_t/dt* = -xi_t* x_t^(3/2) + (1-eps)/2,
    dx_r/dt* = -xi_r* x_t^(1/2) x_r + eps d_t/(2 d_r),

and from them d tau/dt* = -zeta* x_t^(1/2) tau + d_t/(2(d_t+d_r)) (the total injection does not
depend on eps) and d theta/dt* = (dx_r/dt* - theta dx_t/dt*)/x_t, with
x_t = tau (d_t+d_r)/(d_t+d_r theta) (thesis Eq. theta_equip_def). These are the exact
equations of Article 6 (its Eqs. 23); :func:`splitting_evolution` returns them with the
production rates as free symbols ``Xi_t``, ``Xi_r`` ("exact") or closed with the Maxwellian rates
of :func:`kinetics_sym.derive.production.production_rates_ma` at zero mean spin ("ma", Article 6
Eqs. 30; the thermostat's torque has zero mean, so X-tilde decays as in the HCS).

Steady state (MA). With P = x_t^(3/2): xi_t* P = (1-eps)/2 and theta xi_r* P = eps d_t/(2 d_r).
Their d_t/d_r-weighted sum fixes P = d_t / (2 (d_t xi_t* + d_r theta xi_r*)) for every eps, and
the ratio gives eps d_t xi_t* = (1-eps) d_r theta xi_r*. Since xi_t* is affine in theta and
theta xi_r* is affine in theta (Table energy_production_rates), theta_st is the root of a
*linear* equation: a rational function of (alpha, beta, kappa, eps), derived here by
``linear_eq_to_matrix`` (the tests check the degree). Then tau_st = P^(2/3) (d_t + d_r theta_st)
/(d_t + d_r). At eps = 0 it reduces to kappa (1+beta)/(1 + 2 kappa - beta) (independent of
alpha: the classic translationally driven value), at eps = 1 to the root of xi_t* = 0.
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.fokker_planck import moment_average, u_sq, white_noise_adjoint
from kinetics_sym.derive.production import dims_values, production_rates_ma
from kinetics_sym.symbols import X, eps, kappa, tau, theta

__all__ = ["Xi_t", "Xi_r", "x_t", "splitting_injection", "splitting_partial_evolution",
           "splitting_evolution", "splitting_steady_ma", "translational_temperature"]

#: Exact reduced production rates xi_t*, xi_r* of the actual distribution (unclosed).
Xi_t = sp.Symbol("Xi_t", real=True)
Xi_r = sp.Symbol("Xi_r", real=True)
#: x_t = T_t/T_wn
x_t = sp.Symbol("x_t", positive=True)


def _tidy(expr):
    return sp.factor(sp.cancel(sp.together(sp.expand(expr))))


def splitting_injection(dims: str = "general") -> dict:
    """{"T_t": dT_t/dt*, "T_r": dT_r/dt*}: energy injected by the noise alone, derived.

    From the BFPE coefficients of thesis Eq. BFPE_epsilon_ST in units m = T_wn = 1, t* = nu_wn t
    (I = kappa/4 in units m sigma^2): T_t = <v^2>/d_t, T_r = I <omega^2>/d_r and
    d<psi>/dt* = <(chi^2/2) nabla^2 psi> (:func:`.fokker_planck.white_noise_adjoint`).

    >>> splitting_injection("HD")
    {'T_t': -(eps - 1)/2, 'T_r': eps}
    """
    dt, dr = dims_values(dims)
    inertia = kappa / 4
    chi_t2 = 2 * (1 - eps) / 4                      # chi^2/2 = nu_wn T_wn (1-eps)/(4m)
    chi_r2 = 2 * eps * dt / (4 * dr * inertia)      # chi^2/2 = nu_wn T_wn eps d_t/(4 d_r I)
    d_v2 = moment_average(white_noise_adjoint(u_sq, dt, chi_t2))
    d_w2 = moment_average(white_noise_adjoint(u_sq, dr, chi_r2))
    return {"T_t": _tidy(d_v2 / dt), "T_r": _tidy(inertia * d_w2 / dr)}


def translational_temperature(dims: str = "general"):
    """x_t = T_t/T_wn in terms of tau = T/T_wn and theta (thesis Eq. theta_equip_def)."""
    dt, dr = dims_values(dims)
    return tau * (dt + dr) / (dt + dr * theta)


def _rates(dims: str, closure: str):
    if closure == "exact":
        return Xi_t, Xi_r
    if closure == "ma":
        rates = production_rates_ma(dims)
        return rates["xi_t"].subs(X, 0), rates["xi_r"].subs(X, 0)
    raise ValueError(f"closure={closure!r} is not allowed; allowed values: exact, ma")


def splitting_partial_evolution(dims: str = "general", closure: str = "exact") -> dict:
    """{"x_t": dx_t/dt*, "x_r": dx_r/dt*} in the state (x_t, x_r = theta x_t); module notes."""
    xt, xr = _rates(dims, closure)
    inj = splitting_injection(dims)
    x_r = theta * x_t
    return {"x_t": -xt * x_t ** sp.Rational(3, 2) + inj["T_t"],
            "x_r": -xr * sp.sqrt(x_t) * x_r + inj["T_r"]}


@disk_cached
def splitting_evolution(dims: str = "general", closure: str = "ma") -> dict:
    """{"tau": d tau/dt*, "theta": d theta/dt*}: Article 6's Eqs. (23) ("exact") / (30) ("ma").

    tau = T/T_wn, t* = nu_wn t. The right-hand sides are written in (tau, theta) with
    x_t = tau (d_t+d_r)/(d_t+d_r theta).
    """
    dt, dr = dims_values(dims)
    part = splitting_partial_evolution(dims, closure)
    d_tau = (dt * part["x_t"] + dr * part["x_r"]) / (dt + dr)
    d_theta = (part["x_r"] - theta * part["x_t"]) / x_t
    xt_of = translational_temperature(dims)
    return {"tau": sp.expand(d_tau).subs(x_t, xt_of), "theta": sp.expand(d_theta).subs(x_t, xt_of)}


@disk_cached
def splitting_steady_ma(dims: str = "general") -> dict:
    """Steady state of the MA equations: {"theta_st", "P_st", "tau_st"} (module notes).

    ``P_st`` = (T_t/T_wn)^(3/2) = d_t / (2 (d_t xi_t* + d_r theta xi_r*)) at theta_st and
    ``tau_st`` = T_st/T_wn = P_st^(2/3) (d_t + d_r theta_st)/(d_t + d_r).
    """
    dt, dr = dims_values(dims)
    xt, xr = _rates(dims, "ma")
    # eps d_t xi_t* = (1-eps) d_r theta xi_r*: both sides affine in theta (checked below)
    balance = sp.numer(sp.together(eps * dt * xt - (1 - eps) * dr * theta * xr))
    poly = sp.Poly(sp.expand(balance), theta)
    if poly.degree() != 1:
        raise RuntimeError(f"steady theta balance has degree {poly.degree()} in theta, not 1")
    A, b = sp.linear_eq_to_matrix([poly.as_expr()], [theta])
    theta_st = _tidy(A.LUsolve(b)[0])
    total = _tidy((dt * xt + dr * theta * xr).subs(theta, theta_st))
    p_st = _tidy(dt / (2 * total))
    tau_st = p_st ** sp.Rational(2, 3) * _tidy((dt + dr * theta_st) / (dt + dr))
    return {"theta_st": theta_st, "P_st": p_st, "tau_st": tau_st}
