"""Maxwellian-approximation production rates and the HCS temperature ratio theta.

Stage 3 of the pipeline: it takes the collisional integrals of :mod:`.moments` (stage 2) for the
two-temperature Maxwellian with a mean spin and returns the rates of thesis Table
"energy_production_rates", all reduced by the collision frequency nu = K_{d_t} n sigma^{d_t-1} v_th:

* xi_t* = -2 I[c^2] / (d_t K),  xi_r* = -2 I[w^2] / (d_r K)  (thesis: xi_t = 2 mu_20/d_t, ...),
* zeta_Omega* = -I[w.w0] / (K |w0|^2)  (Eq. ev_eq_Omega_zeta),
* zeta* = (d_t xi_t* + d_r theta xi_r*) / (d_t + d_r theta)  (Eq. Haffs_law_IRHS).

theta_HCS is the physical (positive) root of xi_t* = xi_r* at X = 0; writing the quadratic as
theta^2 - 2 h theta - d_t/d_r = 0 gives theta = h + sqrt(h^2 + d_t/d_r) (thesis Eq. expr_theta_M),
with h derived here, never typed in.
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.moments import ROUTES, collisional_integral, mean_spin_integral
from kinetics_sym.symbols import K_dt, X, c_sq, d_r, d_t, theta, w_sq

__all__ = ["production_rates_ma", "theta_quadratic", "h_theta", "theta_hcs_ma", "dims_values"]


def dims_values(dims: str):
    """(d_t, d_r) as SymPy objects for a route: symbols for "general", integers otherwise."""
    if dims not in ROUTES:
        raise ValueError(f"dims={dims!r} is not allowed; allowed values: {', '.join(ROUTES)}")
    if dims == "general":
        return d_t, d_r
    return (sp.Integer(2), sp.Integer(1)) if dims.startswith("HD") else (sp.Integer(3),
                                                                          sp.Integer(3))


def _tidy(expr):
    return sp.factor(sp.cancel(sp.together(sp.expand(expr))))


@disk_cached
def production_rates_ma(dims: str = "general") -> dict:
    """Reduced production rates of thesis Table "energy_production_rates", derived.

    Parameters
    ----------
    dims : {"general", "HD", "HS", "HD-explicit", "HS-explicit"}

    Returns
    -------
    dict
        ``zeta_Omega``, ``xi_t``, ``xi_r``, ``zeta`` as SymPy expressions in alpha, beta, kappa,
        theta, X (and d_t, d_r for "general").
    """
    dt, dr = dims_values(dims)
    k = K_dt.subs(d_t, dt)
    xi_t = _tidy(-2 * collisional_integral(c_sq, dims, mean_spin=True) / (dt * k))
    xi_r = _tidy(-2 * collisional_integral(w_sq, dims, mean_spin=True) / (dr * k))
    zeta_omega = _tidy(-mean_spin_integral(dims) / k)
    zeta = _tidy((dt * xi_t + dr * theta * xi_r) / (dt + dr * theta))
    return {"zeta_Omega": zeta_omega, "xi_t": xi_t, "xi_r": xi_r, "zeta": zeta}


@disk_cached
def theta_quadratic(dims: str = "general"):
    """Coefficients (a, b, c) of a theta^2 + b theta + c = 0, i.e. theta (xi_t* - xi_r*) = 0."""
    rates = production_rates_ma(dims)
    numer = sp.numer(sp.together(theta * (rates["xi_t"] - rates["xi_r"]).subs(X, 0)))
    poly = sp.Poly(sp.expand(numer), theta)
    if poly.degree() != 2:
        raise RuntimeError(f"theta balance is not quadratic (degree {poly.degree()})")
    a, b, c = poly.all_coeffs()
    return a, b, c


@disk_cached
def h_theta(dims: str = "general"):
    """h_theta of thesis Eq. (expr_theta_M), derived: h = -b/(2a) of :func:`theta_quadratic`."""
    a, b, _ = theta_quadratic(dims)
    return _tidy(-b / (2 * a))


@disk_cached
def theta_hcs_ma(dims: str = "general"):
    """theta_HCS in the Maxwellian approximation: the positive root h + sqrt(h^2 - c/a).

    The product of the roots c/a equals -d_t/d_r (checked in the tests), so exactly one root is
    positive for every alpha, beta, kappa.
    """
    a, _, c = theta_quadratic(dims)
    h = h_theta(dims)
    return h + sp.sqrt(h**2 + _tidy(-c / a))
