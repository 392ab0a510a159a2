"""``kinetics-sym latex QUANTITY [--dims general|HD|HS]``: the derived expression as LaTeX.

Goes through the derive layer (SymPy is imported lazily, only by this command). Quantities:
``zeta_Omega``, ``xi_t``, ``xi_r``, ``zeta`` (Table energy_production_rates, MA), ``h_theta``,
``theta_hcs`` (Eq. expr_theta_M), ``mu_P_Q_R`` (collisional moment mu_PQ^(R), Maxwellian) and the
tail exponents ``gamma_c``, ``gamma_w``, ``gamma_cw`` (in the HCS moments mu20, mu02).
"""
from __future__ import annotations

import re

__all__ = ["register", "run", "derived_expression", "LATEX_QUANTITIES"]

LATEX_QUANTITIES = ("zeta_Omega", "xi_t", "xi_r", "zeta", "h_theta", "theta_hcs", "mu_P_Q_R",
                    "gamma_c", "gamma_w", "gamma_cw")
_DIMS = ("general", "HD", "HS")


def register(subparsers) -> None:
    p = subparsers.add_parser("latex", help="print a derived expression as LaTeX")
    p.add_argument("quantity", help=f"one of {', '.join(LATEX_QUANTITIES)}")
    p.add_argument("--dims", default="general", help="general (default), HD or HS")
    p.set_defaults(func=run)


def derived_expression(quantity: str, dims: str = "general"):
    """The derived SymPy expression of ``quantity`` for ``dims`` (ValueError if unknown)."""
    if dims not in _DIMS:
        raise ValueError(f"dims={dims!r} is not allowed; allowed values: {', '.join(_DIMS)}")
    from kinetics_sym.derive import production

    match = re.fullmatch(r"mu_(\d+)_(\d+)_(\d+)", quantity)
    if match:
        from kinetics_sym.derive import moments

        p, q, r = map(int, match.groups())
        if dims == "general" and r:
            raise ValueError(f"r={r} is not allowed for dims=general; allowed: r=0")
        return moments.collisional_moment(p, q, r, dims)
    if quantity in ("zeta_Omega", "xi_t", "xi_r", "zeta"):
        return production.production_rates_ma(dims)[quantity]
    if quantity == "h_theta":
        return production.h_theta(dims)
    if quantity == "theta_hcs":
        return production.theta_hcs_ma(dims)
    if quantity in ("gamma_c", "gamma_w", "gamma_cw"):   # tail exponents, in mu20 and mu02
        from kinetics_sym.derive import tails

        return tails.tail_exponents(dims)[quantity]
    raise ValueError(f"quantity={quantity!r} is not allowed; allowed values: "
                     f"{', '.join(LATEX_QUANTITIES)}")


def run(args) -> int:
    import sympy as sp

    print(sp.latex(derived_expression(args.quantity, args.dims)))
    return 0
