"""Rough particles (IRHS): Sonine truncation, linearised moments, ODEs in s, HCS and stability.

Stage "Sonine linear system" (rough part, Article 5). Truncation at the first non-trivial
cumulants, phi = phi_M [1 + a20 Psi_20 + a02 Psi_02 + a11 Psi_11 (+ a00_1 Psi_00^(1), spheres)].

Linearised collisional moments (engine, exact coefficients):

    mu_pq^(r) ~ mu^M + sum_a a (-I[psi; Psi_a on particle 1] - I[psi; Psi_a on particle 2]),

for psi in c^2, w^2 (second order) and c^4, w^4, c^2 w^2 (+ (c.w)^2 for spheres, from which
mu_00^(2) follows). The general (d_t, d_r) route gives the r = 0 set; "HD"/"HS" specialise it
(HS also with a00_1) and the explicit routes check it.

Moment equations, derived from the reduced BE (Eq. red_BE_IRHS_free) multiplied by
psi = c^2i w^2j (c.w)^k and integrated by parts (c.d/dc psi = (2i+k) psi,
w.d/dw psi = (2j+k) psi):

    (K/2) d<psi>/ds = [(2i+k) mu_20/d_t + (2j+k) mu_02/d_r] <psi> - mu[psi],

with <psi> linear in the cumulants (:func:`.sonine.moment_from_cumulants`, e.g.
<c^4> = <c^4>_M (1 + a20)); the constant matrix d<psi>/d(a) turns these into d a/ds. The
temperatures obey d ln T_t/ds = -2 xi_t* and d ln T_r/ds = -2 xi_r* with xi_t* = 2 mu_20/(d_t K),
xi_r* = 2 mu_02/(d_r K) (the scaling terms of the reduced BE; Haff's law Eq. Haffs_law_coll has
d ln T/ds = -2 zeta*), hence

    d theta/ds = 2 theta (xi_t* - xi_r*) = (4 theta/K) (mu_20/d_t - mu_02/d_r).

Variants (:data:`VARIANTS`):

* ``"nonlinear"``: only the collisional moments are linearised in the cumulants (the
  thesis's "proper linearization of the relevant collisional moments"); the products
  mu_20 <psi> keep their bilinear terms, so the HCS is a small nonlinear system (Newton from the
  Maxwellian point in the numeric layer).
* ``"linear"`` (default): the products are linearised too (the consistent first-order scheme),
  so at fixed theta the cumulant equations are affine and the HCS reduces to a 1-D root in theta.

Why the default: both agree (and are linearly stable) close to the Maxwellian. Against DSMC
(tables/hcs_dsmc_validation.csv, 18 points) the linear scheme is closer wherever both have a
fixed point (e.g. HD kappa = 1/2, (0.7, 0): theta 0.904 vs 0.885, DSMC 0.926; a02 0.67 vs 0.96,
DSMC 0.53), and it keeps a stable fixed point at points where the nonlinear one has none (e.g.
(0.5, -0.8): theta 123.4, DSMC 124.3; (0.5, 0)). Where a02 is of order one (e.g. (0.7, -0.5))
its fixed point is unphysical (a02 ~ 20): the truncation breaks down there. The homogeneous
stability of each (Jacobian at the fixed point, :func:`rough_jacobian`; eigenvalues in
:mod:`kinetics_sym.numeric.sonine`) is the thesis's criterion to choose;
``tables/sonine_hcs.csv`` lists max Re(eigenvalue).
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.moments import collisional_integral
from kinetics_sym.derive.sonine import (dims_dt_dr, moment_from_cumulants,
                                        rough_cumulants, sonine_psi)
from kinetics_sym.symbols import K_dt, c_dot_w, c_sq, d_t, theta, w_sq

__all__ = ["VARIANTS", "DEFAULT_VARIANT", "moment_functions", "linearised_moments",
           "rough_evolution", "rough_jacobian", "state_symbols"]

VARIANTS = ("linear", "nonlinear")
DEFAULT_VARIANT = "linear"


def _tidy(expr):
    return sp.factor(sp.cancel(sp.together(sp.expand(expr))))


def moment_functions(dims: str) -> dict:
    """{name: (psi, (i, j, k))}: the moment functions whose equations close the truncation."""
    out = {"mu_2_0_0": (c_sq, (1, 0, 0)), "mu_0_2_0": (w_sq, (0, 1, 0)),
           "mu_4_0_0": (c_sq**2, (2, 0, 0)), "mu_0_4_0": (w_sq**2, (0, 2, 0)),
           "mu_2_2_0": (c_sq * w_sq, (1, 1, 0))}
    if dims.startswith("HS"):
        out["mu_0_0_2"] = (c_dot_w**2, (0, 0, 2))
    return out


@disk_cached
def linearised_moments(dims: str = "general") -> dict:
    """{"mu_p_q_r": {"M": ..., "a20": ..., ...}}: coefficients of the linearised moments.

    For "general" only the r = 0 cumulants enter (a00_1 needs spheres).
    """
    cums = rough_cumulants(dims)
    out = {}
    for name, (psi, _) in moment_functions(dims).items():
        terms = {"M": _tidy(-collisional_integral(psi, dims))}
        for cname, (_, pqr) in cums.items():
            weight = sonine_psi(*pqr, dims=dims)
            terms[cname] = _tidy(-collisional_integral(psi, dims, weight1=weight)
                                 - collisional_integral(psi, dims, weight2=weight))
        out[name] = terms
    return out


def state_symbols(dims: str) -> tuple:
    """(theta, a20, a02, a11[, a00_1]): the ODE state."""
    return (theta,) + tuple(sym for sym, _ in rough_cumulants(dims).values())


def _check_variant(variant: str):
    if variant not in VARIANTS:
        raise ValueError(f"variant={variant!r} is not allowed; allowed values: "
                         f"{', '.join(VARIANTS)}")


def _truncate_linear(expr, syms):
    poly = sp.Poly(sp.expand(expr), *syms)
    return sp.Add(*[c * sp.Mul(*[s**e for s, e in zip(syms, m)]) for m, c in poly.terms()
                    if sum(m) <= 1])


@disk_cached
def rough_evolution(dims: str = "general", variant: str = DEFAULT_VARIANT) -> dict:
    """Right-hand sides {"theta": d theta/ds, "a20": d a20/ds, ...} of the Sonine ODEs in s."""
    _check_variant(variant)
    dt, dr = dims_dt_dr(dims)
    k = K_dt.subs(d_t, dt)
    cums = rough_cumulants(dims)
    csyms = [sym for sym, _ in cums.values()]
    lin = linearised_moments(dims)
    mu = {n: t["M"] + sp.Add(*[t[c] * sym for c, (sym, _) in cums.items()])
          for n, t in lin.items()}
    rows, rhs = [], []
    for name, (psi, (i, j, kk)) in moment_functions(dims).items():
        if name in ("mu_2_0_0", "mu_0_2_0"):
            continue
        avg = moment_from_cumulants(psi, dims)
        rows.append([sp.diff(avg, s) for s in csyms])
        r = (2 / k) * (((2 * i + kk) * mu["mu_2_0_0"] / dt + (2 * j + kk) * mu["mu_0_2_0"] / dr)
                       * avg - mu[name])
        rhs.append(_truncate_linear(r, csyms) if variant == "linear" else sp.expand(r))
    A = sp.Matrix(rows)
    rates = A.LUsolve(sp.Matrix(rhs))
    out = {"theta": _tidy(4 * theta / k * (mu["mu_2_0_0"] / dt - mu["mu_0_2_0"] / dr))}
    for sym, v in zip(csyms, rates):
        out[str(sym)] = sp.expand(v)
    return out


def rough_jacobian(dims: str = "general", variant: str = DEFAULT_VARIANT) -> sp.Matrix:
    """Jacobian d(rhs)/d(state) of :func:`rough_evolution` (homogeneous linear stability)."""
    rhs = rough_evolution(dims, variant)
    state = state_symbols(dims)
    return sp.Matrix([[sp.diff(rhs[str(f)], s) for s in state] for f in state])

