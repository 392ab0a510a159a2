"""Linear stability of the HCS: the linearised NSF equations in Fourier space (Article 8).

Stage "stability". Perturb the HCS (n_H, T_H(t), u = 0) as n = n_H (1 + rho), T = T_H (1 + Th),
u = v_t(t) w with v_t = (2 T_t/m)^(1/2) the thermal speed of the HCS, in plane waves exp(i k x);
use the reduced time ds = nu_H dt (nu_H = nu at T_t,H) and k* = k ell with
ell = v_t/nu_H = 1/(K_{d_t} n sigma^{d_t-1}) the mean free path (thesis Eq. mean_free_path).
The balance equations (thesis appendix "Balance equations") with the NSF constitutive relations
of :mod:`.chapman_enskog`, linearised, give

* the (d_t - 1)-fold shear mode d w_perp/ds = lam_perp w_perp;
* the longitudinal 3 x 3 system d(rho, Th, w_par)/ds = M (rho, Th, w_par), a cubic in lam.

Every factor is derived here: the viscous, conductive and Dufour terms from the reference units
eta_0(T_t) = n T_t/(nu nu_eta,el*), lambda_0 (the elastic formulas of :mod:`.chapman_enskog`),
the pressure from p = n T_t = n tau_t T, the cooling term from zeta^(0) T ~ n T^(3/2)
(differentiated), the scaling terms from d ln T_H/dt = -zeta^(0) and v_t ~ T_H^(1/2).
k_perp is the zero of lam_perp; k_par the non-zero root of det M = 0 (an eigenvalue crossing
zero); it is infinite where its denominator lambda* - tau_t mu* vanishes and not real beyond
(the "highly unstable region" of Article 8). L_c = 2 pi / max(k_perp, k_par), in units of ell.
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.chapman_enskog import temperature_fractions, transport_ma
from kinetics_sym.derive.sonine import dims_dt_dr
from kinetics_sym.symbols import T_mean, growth, k_wave, n_dens

__all__ = ["COEFFICIENT_SYMBOLS", "hydrodynamic_units", "shear_mode", "longitudinal_matrix",
           "critical_wave_numbers", "stability_ma"]

#: placeholders for the reduced transport coefficients (substitute transport_ma's values)
COEFFICIENT_SYMBOLS = {name: sp.Symbol(f"{name}_s", real=True)
                       for name in ("eta", "eta_b", "lambda", "mu", "xi", "zeta")}


def hydrodynamic_units(dims: str) -> dict:
    """Reduced diffusivities: the factors D with eta k^2/(rho_m nu) = D_eta eta* k*^2, etc.

    With m = 1, v_t^2 = 2 T_t, nu = v_t/ell: eta_0 = (d_t + 2) n T_t/(4 nu) (elastic
    nu_eta* = 4/(d_t + 2), derived in :mod:`.flux_rates`), lambda_0 = d_t (d_t+2)/(2 (d_t-1))
    eta_0/m. Returned: ``eta`` (eta_0 k^2/(n nu)), ``lambda`` (lambda_0 k^2/(n nu)), both per
    k*^2, in terms of d_t only.
    """
    dt, _ = dims_dt_dr(dims)
    t_t, nu, ell = sp.symbols("T_t nu ell", positive=True)
    k = k_wave / ell
    v_t = sp.sqrt(2 * t_t)
    eta0 = (dt + 2) * n_dens * t_t / (4 * nu)
    lam0 = dt * (dt + 2) / (2 * (dt - 1)) * eta0
    sub = {nu: v_t / ell}
    out = {"eta": eta0 * k**2 / (n_dens * nu), "lambda": lam0 * k**2 / (n_dens * nu)}
    out = {key: sp.cancel(sp.powsimp(v.subs(sub) / k_wave**2, force=True))
           for key, v in out.items()}
    for key, v in out.items():
        if v.free_symbols - {sp.Symbol("d_t", positive=True, integer=True)}:
            raise RuntimeError(f"{key} unit is not dimensionless: {v}")
    return out


def shear_mode(dims: str):
    """lam_perp(k*) of the transverse velocity: zeta*/2 (scaling by v_t) minus viscous damping."""
    c = COEFFICIENT_SYMBOLS
    units = hydrodynamic_units(dims)
    # d w/ds = d(delta u / v_t)/ds = (1/v_t) d delta u/ds + (zeta*/2) w, v_t ~ T_H^(1/2)
    return c["zeta"] / 2 - units["eta"] * c["eta"] * k_wave**2


def _cooling_response():
    """delta(zeta^(0) T)/(zeta^(0) T) = a_rho rho + a_T Th, from zeta^(0) T ~ n T^(3/2)."""
    eps = sp.Symbol("eps")
    rho, th = sp.symbols("rho Th")
    cooling = n_dens * (1 + eps * rho) * sp.sqrt(T_mean * (1 + eps * th)) * T_mean * (1 + eps * th)
    first = sp.diff(cooling, eps).subs(eps, 0) / (n_dens * sp.sqrt(T_mean) * T_mean)
    first = sp.expand(first)
    return first.coeff(rho), first.coeff(th)


def longitudinal_matrix(dims: str) -> sp.Matrix:
    """M of d(rho, Th, w)/ds = M (rho, Th, w), k* = ``k_wave``, coefficients as placeholders.

    mass:     d rho/ds = -i k* w
    energy:   d Th/ds = -zeta* (a_rho rho + (a_T - 1) Th) - (2/((d_t + d_r)))
              [D_lambda k*^2 (lambda* Th + tau_t mu* rho)] - i k* (2 tau_t/(d_t + d_r) - xi) w
    momentum: d w/ds = -(i k*/2)(rho + Th) + [zeta*/2 - D_eta k*^2 (2 (d_t-1)/d_t eta*
              + eta_b*)] w
    (the -1 in a_T - 1 is d ln T_H/ds = -zeta*; the 1/2 of the pressure term is
    T_t/(m v_t^2); mu* carries n mu = mu* T_t lambda_0).
    """
    dt, dr = dims_dt_dr(dims)
    tau_t, _ = temperature_fractions(dims)
    c = COEFFICIENT_SYMBOLS
    units = hydrodynamic_units(dims)
    k = k_wave
    a_rho, a_T = _cooling_response()
    heat = 2 / (dt + dr) * units["lambda"] * k**2
    row_rho = [0, 0, -sp.I * k]
    row_T = [-c["zeta"] * a_rho - heat * tau_t * c["mu"],
             -c["zeta"] * (a_T - 1) - heat * c["lambda"],
             -sp.I * k * (2 * tau_t / (dt + dr) - c["xi"])]
    visc = units["eta"] * k**2 * (2 * (dt - 1) / dt * c["eta"] + c["eta_b"])
    row_w = [-sp.I * k / 2, -sp.I * k / 2, c["zeta"] / 2 - visc]
    return sp.Matrix([row_rho, row_T, row_w])


def critical_wave_numbers(dims: str) -> dict:
    """k_perp^2 and k_par^2 (reduced, k* = k ell) in the placeholder coefficients.

    k_perp^2: zero of :func:`shear_mode`. k_par^2: det M(k*) = k*^2 (c0 + c1 k*^2), so the
    non-trivial zero is k*^2 = -c0/c1, derived from the characteristic polynomial.
    Also returns the characteristic polynomial ``cubic`` in ``growth``.
    """
    k2 = sp.Symbol("k2", positive=True)
    shear = sp.Poly(sp.expand(shear_mode(dims).subs(k_wave, sp.sqrt(k2))), k2)
    k_perp2 = -shear.coeff_monomial(1) / shear.coeff_monomial(k2)
    M = longitudinal_matrix(dims)
    det = sp.expand(M.det(method="berkowitz").subs(k_wave, sp.sqrt(k2)))
    poly = sp.Poly(det, k2)
    if poly.degree() != 2 or poly.coeff_monomial(1) != 0:
        raise RuntimeError(f"det M is not k^2 (c0 + c1 k^2): {det}")
    c0, c1 = poly.coeff_monomial(k2), poly.coeff_monomial(k2**2)
    cubic = sp.expand((growth * sp.eye(3) - M).det(method="berkowitz"))
    return {"k_perp2": sp.factor(k_perp2), "k_par2": sp.factor(-c0 / c1), "cubic": cubic}


@disk_cached
def stability_ma(dims: str) -> dict:
    """k_perp^2 and k_par^2 with the MA transport coefficients of :func:`.transport_ma`
    substituted: functions of alpha, beta, kappa, theta (evaluate at theta_HCS)."""
    coeffs = transport_ma(dims)
    sub = {sym: coeffs[name] for name, sym in COEFFICIENT_SYMBOLS.items()}
    crit = critical_wave_numbers(dims)
    return {key: crit[key].subs(sub) for key in ("k_perp2", "k_par2")}
