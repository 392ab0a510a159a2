"""Thesis formulas transcribed as test oracles only (never used by library code).

Table "energy_production_rates" and Eq. (expr_theta_M) of the thesis, Maxwellian approximation.
"""
import sympy as sp

from kinetics_sym.symbols import X, alpha, beta, d_r, d_t, kappa, theta

__all__ = ["production_rates_thesis", "h_theta_thesis", "theta_hcs_thesis", "DIMS_VALUES"]

DIMS_VALUES = {"HD": (2, 1), "HS": (3, 3)}


def _specialise(expr, dims):
    if dims == "general":
        return expr
    dt, dr = DIMS_VALUES[dims]
    return expr.subs({d_t: dt, d_r: dr})


def production_rates_thesis(dims="general"):
    """Table energy_production_rates (thesis), as printed."""
    rates = {
        "zeta_Omega": 2 / d_t * (1 + beta) / (1 + kappa),
        "xi_t": (1 - alpha**2) / d_t + 2 * d_r * kappa * (1 + beta) / (d_t**2 * (1 + kappa) ** 2)
        * ((1 - beta) / 2 * (kappa + theta + X) + 1 - theta - X),
        "xi_r": 2 * kappa * (1 + beta) / (d_t * (1 + kappa) ** 2)
        * ((1 - beta) / (2 * kappa) * (kappa / theta + 1 + X) + 1 - 1 / theta + X),
        "zeta": (1 - alpha**2) / (d_t + d_r * theta) + (1 - beta**2) / (d_t * (1 + kappa))
        * (d_r / d_t) / (1 + d_r * theta / d_t) * (kappa + theta + X),
    }
    return {k: _specialise(v, dims) for k, v in rates.items()}


def h_theta_thesis(dims="general"):
    """h_theta of Eq. (expr_theta_M), as printed."""
    h = (d_t * (1 + kappa) ** 2 / (2 * d_r * kappa * (1 + beta) ** 2)
         * (1 - alpha**2 - (1 - d_r / d_t * kappa) / (1 + kappa) * (1 - beta**2))
         + sp.Rational(1, 2) * (1 - d_t / d_r))
    return _specialise(h, dims)


def theta_hcs_thesis(dims="general"):
    """theta_M^HCS of Eq. (expr_theta_M), as printed."""
    h = h_theta_thesis(dims)
    return sp.sqrt(h**2 + _specialise(d_t / d_r, dims)) + h
