"""Fokker-Planck terms of the thermostats: their action on isotropic moments, derived.

Stage "thermostats" of the pipeline, part 1. A Langevin-like free flight adds a Fokker-Planck
operator to the homogeneous Boltzmann equation (thesis App. app_FPLE). Multiplying by a test
function psi and integrating by parts moves the operator onto psi (its adjoint L^dagger), so

    d<psi>/dt |_bath = <L^dagger psi>.

For the two thermostats of thesis Sec. therm_models_KTGG (units m = 1):

* white noise of intensity chi^2 (splitting thermostat, Eq. FPE_ST_first; one copy per set of
  degrees of freedom): L^dagger psi = (chi^2/2) nabla^2 psi;
* drag with fluctuation-dissipation (Eq. BFPE_NLD, xi(v) = xi0 (1 + gamma v^2/T_b),
  Eq. xi_QR_gamma): the operator d/dv . [xi (v + T_b d/dv) f] has the adjoint
  L^dagger psi = -xi v . grad psi + T_b div(xi grad psi).

For an isotropic psi(u) of u = |v|^2 in d dimensions the chain rule gives
grad psi = 2 v psi'(u), v . grad psi = 2 u psi' and nabla^2 psi = 2 d psi' + 4 u psi''
(:func:`laplacian_isotropic`; the tests check it against explicit coordinates for d = 1, 2, 3).
Polynomials in u then map to the moments M_j = <u^j> (:func:`moment_average`).
"""
from __future__ import annotations

import sympy as sp

__all__ = ["u_sq", "laplacian_isotropic", "white_noise_adjoint", "drag_adjoint",
           "moment_symbol", "moment_average"]

#: u = |v|^2 (or |omega|^2): the argument of isotropic test functions.
u_sq = sp.Symbol("u", nonnegative=True)


def laplacian_isotropic(psi, d, u=u_sq):
    """nabla^2 psi(|v|^2) in d dimensions: 2 d psi'(u) + 4 u psi''(u).

    >>> laplacian_isotropic(u_sq**2, 3)
    20*u
    """
    return sp.expand(2 * d * sp.diff(psi, u) + 4 * u * sp.diff(psi, u, 2))


def white_noise_adjoint(psi, d, intensity, u=u_sq):
    """L^dagger psi = (chi^2/2) nabla^2 psi for a white noise of intensity chi^2 (per unit mass).

    Thesis Eq. FPE_ST_first: the term -(chi_t^2/2) (d/dv)^2 f of the BFPE.
    """
    return sp.expand(intensity / 2 * laplacian_isotropic(psi, d, u))


def drag_adjoint(psi, d, xi0, gamma, T_b, u=u_sq):
    """L^dagger psi = -xi v.grad psi + T_b div(xi grad psi), xi = xi0 (1 + gamma u/T_b), m = 1.

    Thesis Eq. BFPE_NLD with the drag of Eq. xi_QR_gamma; div(xi grad psi) = xi nabla^2 psi +
    grad xi . grad psi, and grad xi . grad psi = 4 u xi'(u) psi'(u) for isotropic xi and psi.
    """
    xi = xi0 * (1 + gamma * u / T_b)
    dpsi = sp.diff(psi, u)
    out = -xi * 2 * u * dpsi + T_b * (xi * laplacian_isotropic(psi, d, u)
                                      + 4 * u * sp.diff(xi, u) * dpsi)
    return sp.expand(out)


def moment_symbol(j: int, name: str = "M"):
    """Placeholder M_j = <u^j> of an isotropic moment."""
    return sp.Symbol(f"{name}_{j}", real=True)


def moment_average(poly, u=u_sq, name: str = "M"):
    """Average of a polynomial in u: sum_j coef_j M_j (M_0 = 1)."""
    p = sp.Poly(sp.expand(poly), u)
    return sp.Add(*[coef * (1 if j == 0 else moment_symbol(j, name))
                    for (j,), coef in p.terms()])
