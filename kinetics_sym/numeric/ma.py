"""Maxwellian-approximation (MA) quantities: production rates, h_theta, theta_HCS.

Thin wrappers over ``kinetics_sym/generated/production_ma.py`` (thesis Table
energy_production_rates and Eq. expr_theta_M): keyword parameters, broadcasting over arrays,
ranges validated by :func:`kinetics_sym.model.check_param`, floats or arrays returned.

>>> theta_hcs("HS", alpha=1.0, beta=1.0, kappa=0.4)   # Pidduck: equipartition
1.0
"""
from __future__ import annotations

import numpy as np

from kinetics_sym.model import check_param, get_dims
from kinetics_sym.numeric.registry import finish, generated, register_quantity

__all__ = ["h_theta", "theta_hcs", "xi_r", "xi_t", "zeta", "zeta_Omega"]


def _production(name: str, dims: str, **params):
    d = get_dims(dims)
    values = {k: check_param(k, v) for k, v in params.items()}
    func = getattr(generated("production_ma"), f"{name}_{d.name}")
    with np.errstate(divide="ignore", invalid="ignore"):
        return finish(func(**values))


# --------------------------------------------------------------------------- quantities
@register_quantity("zeta_Omega", params=("alpha", "beta", "kappa"))
def zeta_Omega(dims: str, *, alpha, beta, kappa):
    """Reduced mean-spin production rate zeta_Omega* (thesis Table energy_production_rates, MA).

    >>> zeta_Omega("HS", alpha=0.5, beta=1.0, kappa=1.0)   # 2/d_t (1+beta)/(1+kappa)
    0.6666666666666666
    """
    return _production("zeta_Omega", dims, alpha=alpha, beta=beta, kappa=kappa)


@register_quantity("xi_t", params=("alpha", "beta", "kappa", "theta"), optional=("X",))
def xi_t(dims: str, *, alpha, beta, kappa, theta, X=0.0):
    """Reduced translational energy production rate xi_t* (Table energy_production_rates, MA).

    ``X`` is the mean-spin fraction X-tilde = I Omega_bar^2 / (d_r T_r) (0 in the HCS).
    """
    return _production("xi_t", dims, alpha=alpha, beta=beta, kappa=kappa, theta=theta, X=X)


@register_quantity("xi_r", params=("alpha", "beta", "kappa", "theta"), optional=("X",))
def xi_r(dims: str, *, alpha, beta, kappa, theta, X=0.0):
    """Reduced rotational energy production rate xi_r* (Table energy_production_rates, MA)."""
    return _production("xi_r", dims, alpha=alpha, beta=beta, kappa=kappa, theta=theta, X=X)


@register_quantity("zeta", params=("alpha", "beta", "kappa", "theta"), optional=("X",))
def zeta(dims: str, *, alpha, beta, kappa, theta, X=0.0):
    """Reduced cooling rate zeta* = zeta/nu (Table energy_production_rates, MA)."""
    return _production("zeta", dims, alpha=alpha, beta=beta, kappa=kappa, theta=theta, X=X)


@register_quantity("h_theta", params=("alpha", "beta", "kappa"))
def h_theta(dims: str, *, alpha, beta, kappa):
    """h_theta of thesis Eq. (expr_theta_M); +inf at beta = -1 (alpha < 1), NaN at alpha=1=-beta.

    Evaluated in the telescoped form written by the code generator (explicit factors
    (1 - alpha) and (1 - beta), pole (1 + beta)^-2 never cancelled against large terms).
    """
    d = get_dims(dims)
    a, b, k = (check_param(n, v) for n, v in (("alpha", alpha), ("beta", beta), ("kappa", kappa)))
    func = getattr(generated("production_ma"), f"h_theta_{d.name}")
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        h = np.asarray(func(alpha=a, beta=b, kappa=k), dtype=float)
        h = np.where(np.asarray(b) == -1.0, np.where(np.asarray(a) < 1.0, np.inf, np.nan), h)
    return finish(h)


@register_quantity("theta_hcs", params=("alpha", "beta", "kappa"))
def theta_hcs(dims: str, *, alpha, beta, kappa):
    """HCS rotational-to-translational temperature ratio, MA, thesis Eq. (expr_theta_M).

    theta = sqrt(h^2 + d_t/d_r) + h with h = h_theta(alpha, beta, kappa), evaluated without
    cancellation: for h < 0 as (d_t/d_r) / (sqrt(h^2 + d_t/d_r) - h), and with sqrt(h^2 + r)
    computed as |h| sqrt(1 + r/h^2) for huge |h|.

    Hard corners
    ------------
    * beta -> -1 (quasi-smooth): h ~ (1 - alpha^2)/(1 + beta)^2 -> +inf, so theta -> inf.
      At exactly beta = -1 (smooth particles) collisions never touch the rotational energy,
      T_r stays constant while T_t decays, and no finite HCS ratio exists: **inf** is returned
      (for alpha < 1). For alpha = 1, beta = -1 (elastic smooth) nothing is dissipated and
      every theta is stationary: there is no HCS, and a ValueError says so (the limit
      beta -> -1 at alpha = 1 is 0, the limit alpha -> 1 at beta = -1 is inf).
    * kappa -> 0: h ~ (beta^2 - alpha^2)/kappa diverges; float evaluation follows the limit
      (theta -> inf or -> 0) for any kappa representable above ~1e-300.
    * Pidduck (alpha = beta = 1): theta = 1 exactly (equipartition).

    >>> theta_hcs("HD", alpha=1.0, beta=1.0, kappa=0.5)
    1.0
    >>> theta_hcs("HS", alpha=0.9, beta=-1.0, kappa=0.4)
    inf
    """
    d = get_dims(dims)
    r = d.d_t / d.d_r
    a, b = np.broadcast_arrays(check_param("alpha", alpha), check_param("beta", beta))
    if np.any((a == 1.0) & (b == -1.0)):
        raise ValueError("alpha=1.0, beta=-1.0 (elastic smooth) has no HCS: every theta is "
                         "stationary; allowed: alpha < 1 or beta > -1")
    h = np.asarray(h_theta(dims, alpha=alpha, beta=beta, kappa=kappa), dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        big = np.abs(h) > 1e100
        s = np.where(big, np.abs(h) * np.sqrt(1.0 + r / np.where(big, h, 1.0) ** 2),
                     np.sqrt(h * h + r))
        theta = np.where(h >= 0, s + h, r / (s - h))
        theta = np.where(np.isposinf(h), np.inf, np.where(np.isneginf(h), 0.0, theta))
    return finish(theta)

