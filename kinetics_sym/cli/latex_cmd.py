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
    if quantity in _SONINE:  # Sonine approximation (kinetics_sym.derive.smooth / rough_sonine)
        return _sonine_expression(quantity, dims)
    raise ValueError(f"quantity={quantity!r} is not allowed; allowed values: "
                     f"{', '.join(LATEX_QUANTITIES)}")


def run(args) -> int:
    import sympy as sp

    print(sp.latex(derived_expression(args.quantity, args.dims)))
    return 0


_SONINE = ("a2_hcs", "a3_hcs", "theta_hcs_sonine", "a20_hcs", "a02_hcs", "a11_hcs", "a00_1_hcs")
LATEX_QUANTITIES = LATEX_QUANTITIES + _SONINE


def _sonine_expression(quantity: str, dims: str):
    """Smooth: closed-form HCS a2 / a3 (linear variant). Rough: the derived linear system
    d a/ds = M(theta) a + b(theta) of the linear variant, as the augmented matrix [M | b]
    (rows and columns a20, a02, a11[, a00_1]); theta_hcs_sonine: d theta/ds."""
    if quantity in ("a2_hcs", "a3_hcs"):
        from kinetics_sym.derive.smooth import smooth_hcs

        return smooth_hcs(dims, "linear")[quantity[:2]]
    if dims == "general" and quantity == "a00_1_hcs":
        raise ValueError("a00_1_hcs is not allowed for dims=general; allowed values: HS")
    if dims == "HD" and quantity == "a00_1_hcs":
        raise ValueError("a00_1_hcs is not allowed for dims=HD; allowed values: HS")
    import sympy as sp

    from kinetics_sym.derive.rough_sonine import rough_evolution, state_symbols

    rhs = rough_evolution(dims, "linear")
    if quantity == "theta_hcs_sonine":
        return rhs["theta"]
    cums = state_symbols(dims)[1:]
    zero = {c: 0 for c in cums}
    rows = [[sp.factor(sp.diff(rhs[str(f)], c)) for c in cums]
            + [sp.factor(rhs[str(f)].subs(zero))] for f in cums]
    return sp.Matrix(rows)
