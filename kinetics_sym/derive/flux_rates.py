"""Collisional relaxation rates of the flux moments in the Maxwellian approximation.

Stage "Chapman-Enskog transport coefficients", part 1. The first-Sonine solution of the
Chapman-Enskog integral equations (thesis Sec. "Nonhomogeneous states in the IRHS model") needs
the rates at which collisions relax a small first-Sonine perturbation of the two-temperature
Maxwellian f^(0) = n phi_M(c) phi_M(w) (T_t, T_r, theta = T_r/T_t):

* traceless pressure tensor, Pi_ij = c_i c_j - c^2 delta_ij / d_t:
  nu_eta* = -(I[Pi(1').Pi(1)] + I[Pi(1').Pi(2)]) / (K <Pi:Pi>);
* heat fluxes, with s_t = c (c^2 - (d_t+2)/2) and s_r = c (w^2 - d_r/2):
  M_ab = -(I[s_a(1').s_b(1)] + I[s_a(1').s_b(2)]) / (K <s_b.s_b>), which relaxes the reduced
  moments <s_a>. The physical fluxes q_t = n T_t v_th <s_t> and q_r = n T_r v_th <s_r> then obey
  (dq_a/dt)_coll = -nu sum_b nu_ab* q_b with nu_ab* = M_ab T_a / T_b, i.e.
  nu_tt* = M_tt, nu_tr* = M_tr / theta, nu_rt* = theta M_rt, nu_rr* = M_rr.

All rates are reduced by the collision frequency nu = K_{d_t} n sigma^{d_t-1} v_th of thesis
Eq. (nuwn), v_th = (2 T_t/m)^(1/2), like the production rates of :mod:`.production`. The weights
on particle 1 (J[f0 Phi, f0]) and particle 2 (J[f0, f0 Phi]) together are the linearised
operator L. The integrals come from :func:`.pair_moments.pair_integral` (pair invariants).

The temperature (scalar) perturbation needed by the bulk viscosity and the cooling-rate
coefficient is :func:`temperature_rates`: the response of the energy production to
T_t -> T_t (1 + e_t), T_r -> T_r (1 + e_r), computed directly from weights (c^2 - d_t/2) and
(w^2 - d_r/2) with the one-particle engine (the tests compare it with the theta derivative of
the production rates).
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.moments import collisional_integral
from kinetics_sym.derive.pair_moments import pair_integral, vdot
from kinetics_sym.derive.sonine import dims_dt_dr
from kinetics_sym.symbols import K_dt, c_sq, d_t, theta, w_sq

__all__ = ["shear_rate", "heat_flux_rates", "heat_flux_matrix", "temperature_rates",
           "flux_norms"]


def _tidy(expr):
    return sp.factor(sp.cancel(sp.together(sp.expand(expr))))


def _K(dims):
    dt, _ = dims_dt_dr(dims)
    return K_dt.subs(d_t, dt)


def flux_norms(dims: str = "general") -> dict:
    """Maxwellian norms <Pi:Pi>, <s_t.s_t>, <s_r.s_r> (exact Gaussian moments)."""
    dt, dr = dims_dt_dr(dims)
    return {"Pi": (dt - 1) * (dt + 2) / 4, "t": dt * (dt + 2) / 4, "r": dt * dr / 4}


def _both_particles(make):
    """I[F(weight on particle 1)] + I[F(weight on particle 2)] as one polynomial."""
    return make("c1", "w1") + make("c2", "w2")


@disk_cached
def shear_rate(dims: str = "general"):
    """nu_eta* of the traceless pressure tensor (see module notes), in units of nu."""
    dt, _ = dims_dt_dr(dims)

    def pi_pi(ck, _wk):
        return vdot("c1p", ck) ** 2 - vdot("c1p", "c1p") * vdot(ck, ck) / dt

    integral = pair_integral(_both_particles(pi_pi), dims)
    return _tidy(-integral / (_K(dims) * flux_norms(dims)["Pi"]))


def _heat_polys(dims):
    dt, dr = dims_dt_dr(dims)
    post = {"t": vdot("c1p", "c1p") - (dt + 2) / 2, "r": vdot("w1p", "w1p") - dr / 2}

    def weight(kind, ck, wk):
        return vdot(ck, ck) - (dt + 2) / 2 if kind == "t" else vdot(wk, wk) - dr / 2

    return post, weight


@disk_cached
def heat_flux_matrix(dims: str = "general") -> dict:
    """M_ab acting on the reduced moments <s_a> (see module notes): keys tt, tr, rt, rr."""
    post, weight = _heat_polys(dims)
    norms = flux_norms(dims)
    out = {}
    for a in "tr":
        for b in "tr":
            def poly(ck, wk, a=a, b=b):
                return vdot("c1p", ck) * post[a] * weight(b, ck, wk)

            integral = pair_integral(_both_particles(poly), dims)
            out[a + b] = _tidy(-integral / (_K(dims) * norms[b]))
    return out


@disk_cached
def heat_flux_rates(dims: str = "general") -> dict:
    """nu_tt*, nu_tr*, nu_rt*, nu_rr*: (dq_a/dt)_coll = -nu sum_b nu_ab* q_b (physical fluxes)."""
    m = heat_flux_matrix(dims)
    return {"nu_tt": m["tt"], "nu_tr": _tidy(m["tr"] / theta),
            "nu_rt": _tidy(m["rt"] * theta), "nu_rr": m["rr"]}


@disk_cached
def temperature_rates(dims: str = "general") -> dict:
    """Linear response of the reduced energy production to temperature perturbations.

    For f = f0 [1 + e_t (c^2 - d_t/2) + e_r (w^2 - d_r/2)] (i.e. T_t -> T_t (1 + e_t),
    T_r -> T_r (1 + e_r) to first order, at fixed v_th), returns ``{"tt", "tr", "rt", "rr"}``
    with (dT_a/dt)_coll = -nu T_a (xi_a* + sum_b R_ab e_b) to first order (nu, T_a of f0);
    R_ab = -(2/(d_a K)) (I[psi_a; Phi_b on 1]
    + I[psi_a; Phi_b on 2]), psi_t = c^2, psi_r = w^2, d_a the dimension of a.
    """
    dt, dr = dims_dt_dr(dims)
    psi = {"t": (c_sq, dt), "r": (w_sq, dr)}
    phi = {"t": c_sq - dt / 2, "r": w_sq - dr / 2}
    k = _K(dims)
    out = {}
    for a, (p, da) in psi.items():
        for b, wb in phi.items():
            integral = (collisional_integral(p, dims, weight1=wb)
                        + collisional_integral(p, dims, weight2=wb))
            out[a + b] = _tidy(-2 * integral / (da * k))
    return out
