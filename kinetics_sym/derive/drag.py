"""Langevin drag, linear and quadratic (smooth IHS / elastic gases, Articles 1 and 4), derived.

Stage "thermostats" of the pipeline. The homogeneous BFPE (thesis Eq. BFPE_NLD),

    df/dt - d/dv . [xi(v) (v + (T_b/m) d/dv) f] = J[f, f],   xi(v) = xi0 (1 + gamma m v^2/T_b),

gives, for the isotropic moments M_k = <v^2k> (units m = 1, reference temperature T_ref = 1,
time t* = nu_ref t with nu_ref = K n sigma^(d-1) sqrt(2 T_ref/m), xi0 in units of nu_ref),

    dM_k/dt* = <L^dagger v^2k> - (2 tau)^k tau^(1/2) mu_2k / K,

where L^dagger is the drag adjoint of :mod:`.fokker_planck` and mu_2k = -I[c^2k] the reduced
collisional moment (thesis Eq. coll_mom_IHS_def; <v^2k J> = -n sigma^(d-1) v_th^(2k+1) mu_2k
with v_th^2 = 2 tau). The scenes use T_ref = T_b, so the evaluators set T_b = 1 and t* = nu_b t;
the symbol T_b stays free here so that the no-drag limit (xi0 -> 0 at fixed xi0 T_b) can be
taken. With M_k = (2 tau)^k (d/2)_k [1 + sum_j r_kj a_j] (r_kj from
:func:`.sonine.smooth_moment_from_cumulants`, Eq. comp_moments_ck_Max):

* k = 1 gives d tau/dt* = (1/d) dM_1/dt*, coupled to a2 through the drag term
  -2 xi0 gamma (d+2) tau^2 a2/T_b (Article 4 Eq. 8, Article 1 for alpha = 1);
* k = 2 (3) gives d a2/dt* (d a3/dt*) from d ln M_k/dt* - k d ln tau/dt*.

Schemes (:data:`SCHEMES`):

* ``"ma"``: a_j = 0 (Maxwellian approximation; Article 4 Eq. 18: the steady x = (T/T_b)^(1/2)
  is the unique positive root of a quartic, :func:`drag_ma_quartic`);
* ``"sonine"``: (tau, a2), collisional moments linear in a2, a3 = 0, equations linearised in
  a2 (Article 1's basic Sonine approximation, Article 4's first Sonine approximation);
* ``"sonine_a3"``: (tau, a2, a3), moments linear in (a2, a3), a4 = 0, equations linearised in
  (a2, a3) (Article 1's extended Sonine approximation).

The tau equation is kept exact in the cumulants (it is linear in a2 already).
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.fokker_planck import drag_adjoint, moment_average, moment_symbol, u_sq
from kinetics_sym.derive.smooth import smooth_moment_terms
from kinetics_sym.derive.sonine import smooth_moment_from_cumulants
from kinetics_sym.symbols import K_dt, T_b, a2, a3, d_t, gamma_drag, tau, xi0

__all__ = ["SCHEMES", "x_sqrt", "drag_bath_rates", "drag_evolution", "drag_ma_quartic",
           "drag_cumulant_system", "drag_steady_cumulants", "drag_steady_residual",
           "drag_a2_source", "drag_gamma_critical"]

SCHEMES = ("ma", "sonine", "sonine_a3")
#: x = (T/T_ref)^(1/2): the steady-state unknown (polynomial equations in x).
x_sqrt = sp.Symbol("x", positive=True)


def _tidy(expr):
    return sp.factor(sp.cancel(sp.together(sp.expand(expr))))


def _dt(dims: str):
    if dims == "general":
        return d_t
    if dims == "HD":
        return sp.Integer(2)
    if dims == "HS":
        return sp.Integer(3)
    raise ValueError(f"dims={dims!r} is not allowed; allowed values: general, HD, HS")


def _check_scheme(scheme: str):
    if scheme not in SCHEMES:
        raise ValueError(f"scheme={scheme!r} is not allowed; allowed values: {', '.join(SCHEMES)}")


def _cumulants(scheme: str):
    return {"ma": [], "sonine": [a2], "sonine_a3": [a2, a3]}[scheme]


def drag_bath_rates(k: int, d=d_t) -> sp.Expr:
    """<L^dagger v^2k> in terms of the moments M_{k-1}, M_k, M_{k+1} (placeholders M_j)."""
    return sp.expand(moment_average(drag_adjoint(u_sq**k, d, xi0, gamma_drag, T_b)))


def _moment_values(d, kmax: int, cums) -> dict:
    """{M_j: (2 tau)^j (d/2)_j [1 + sum r_jl a_l]} for j <= kmax."""
    jmax = 1 + len(cums)
    out = {}
    for j in range(1, kmax + 1):
        m_j, ratios = smooth_moment_from_cumulants(j, max(jmax, 2), d)
        x = 1 + sp.Add(*[ratios[i + 2] * c for i, c in enumerate(cums)])
        out[moment_symbol(j)] = (2 * tau) ** j * m_j * x
    return out


def _linearise(expr, cums):
    if not cums:
        return sp.expand(expr)
    poly = sp.Poly(sp.expand(expr), *cums)
    return sp.Add(*[c * sp.Mul(*[s**e for s, e in zip(cums, m)]) for m, c in poly.terms()
                    if sum(m) <= 1])


@disk_cached
def drag_evolution(dims: str = "general", scheme: str = "sonine") -> dict:
    """Right-hand sides in t*: {"tau": ..., "a2": ...[, "a3": ...]} (module notes).

    Free symbols: tau, a2 (a3), alpha, xi0, gamma, T_b (and d_t for "general").
    """
    _check_scheme(scheme)
    d = _dt(dims)
    k_const = K_dt.subs(d_t, d)
    cums = _cumulants(scheme)
    nmom = 1 + len(cums)                    # moment equations k = 1..nmom
    values = _moment_values(d, nmom + 1, cums)
    route = "general" if dims == "general" else dims
    rates = {}
    for k in range(1, nmom + 1):
        terms = smooth_moment_terms(2 * k, route)
        mu = terms["M"] + sp.Add(*[terms[str(c)] * c for c in cums])
        coll = (2 * tau) ** k * sp.sqrt(tau) * mu / k_const
        rates[k] = sp.expand(drag_bath_rates(k, d).subs(values) - coll)
    d_tau = _tidy(rates[1] / d)
    out = {"tau": sp.expand(d_tau)}
    d_x = {}
    for k in range(2, nmom + 1):
        m_k = values[moment_symbol(k)]
        d_x[k] = _linearise((rates[k] - k * m_k * d_tau / tau) / ((2 * tau) ** k
                                                                    * sp.rf(d / 2, k)), cums)
    if nmom >= 2:
        _, r2 = smooth_moment_from_cumulants(2, 2, d)
        out["a2"] = _linearise(sp.expand(d_x[2] / r2[2]), cums)
    if nmom >= 3:
        _, r3 = smooth_moment_from_cumulants(3, 3, d)
        out["a3"] = _linearise(sp.expand((d_x[3] - r3[2] * out["a2"]) / r3[3]), cums)
    return out


def _at_x(expr):
    return sp.expand(expr.subs(tau, x_sqrt**2))


@disk_cached
def drag_ma_quartic(dims: str = "general") -> tuple:
    """Coefficients (c4, c3, c2, c1, c0) of the MA steady condition in x = (T_st/T_b)^(1/2).

    d tau/dt* = 0 at a2 = 0, T_b = 1, times a positive factor: 2 xi0 (1 - x^2)(1 + gamma (d+2)
    x^2) - zeta*_M x^3 (Article 4 Eq. 18). Its signs (-, -, +-, 0, +) have one change, so by
    Descartes' rule there is exactly one positive root (the physical one), in (0, 1].
    """
    rhs = _at_x(drag_evolution(dims, "ma")["tau"].subs(T_b, 1))
    poly = sp.Poly(rhs, x_sqrt)
    if poly.degree() != 4:
        raise RuntimeError(f"MA steady condition has degree {poly.degree()} in x, not 4")
    return tuple(_tidy(poly.coeff_monomial(x_sqrt**i)) for i in range(4, -1, -1))


@disk_cached
def drag_cumulant_system(dims: str = "general", scheme: str = "sonine") -> dict:
    """Affine coefficients, at fixed x = (T/T_b)^(1/2) and T_b = 1, of the linearised equations.

    Keys ``"<f>_0"`` and ``"<f>_<c>"`` for f in tau, a2 (a3) and c a cumulant: d f/dt* =
    <f>_0 + sum_c <f>_<c> c. The steady cumulants solve the small linear system of the
    cumulant rows (the evaluators do this numerically per point; :func:`drag_steady_cumulants`
    gives the closed form); then the tau row at those cumulants fixes x.
    """
    _check_scheme(scheme)
    rhs = drag_evolution(dims, scheme)
    cums = _cumulants(scheme)
    out = {}
    for f, expr in rhs.items():
        e = _at_x(expr.subs(T_b, 1))
        zero = {c: 0 for c in cums}
        out[f"{f}_0"] = sp.expand(e.subs(zero))
        for c in cums:
            out[f"{f}_{c}"] = sp.expand(sp.diff(e, c).subs(zero))
    return out


@disk_cached
def drag_steady_cumulants(dims: str = "general", scheme: str = "sonine") -> dict:
    """Steady cumulants as functions of x = (T/T_b)^(1/2): {"a2": ...[, "a3": ...]} (T_b = 1).

    Cramer's rule on :func:`drag_cumulant_system` (the system is affine in the cumulants at
    fixed x). Only the one-cumulant scheme is put in canonical (factored) form; the (a2, a3)
    one is left as a ratio of polynomials, since factoring it costs minutes.
    """
    if scheme == "ma":
        return {}
    sysc = drag_cumulant_system(dims, scheme)
    if scheme == "sonine":
        return {"a2": _tidy(-sysc["a2_0"] / sysc["a2_a2"])}
    a11, a12, a21, a22 = (sysc["a2_a2"], sysc["a2_a3"], sysc["a3_a2"], sysc["a3_a3"])
    b1, b2 = -sysc["a2_0"], -sysc["a3_0"]
    det = a11 * a22 - a12 * a21
    return {"a2": sp.together((b1 * a22 - b2 * a12) / det),
            "a3": sp.together((a11 * b2 - a21 * b1) / det)}


@disk_cached
def drag_steady_residual(dims: str = "general", scheme: str = "sonine") -> sp.Expr:
    """d tau/dt* at the steady cumulants, as a function of x (T_b = 1); T_st is its root."""
    sysc = drag_cumulant_system(dims, scheme)
    cums = drag_steady_cumulants(dims, scheme)
    return sysc["tau_0"] + sp.Add(*[sysc[f"tau_{c}"] * v for c, v in cums.items()])


@disk_cached
def drag_a2_source(dims: str = "general") -> sp.Expr:
    """d a2/dt* at a2 = 0 (the Maxwellian's drift towards non-Gaussianity), at T_b = 1.

    Its sign at the steady state is the sign of a2_st (scheme "sonine"; the a2 coefficient of
    d a2/dt* is negative, the steady state being stable).
    """
    return _tidy(drag_evolution(dims, "sonine")["a2"].subs({a2: 0, T_b: 1}))


@disk_cached
def drag_gamma_critical(dims: str = "general") -> sp.Expr:
    """gamma_c: for gamma > gamma_c, a2_st > 0 as alpha -> 1 (Article 4's critical gamma).

    The Maxwellian's drift :func:`drag_a2_source` has a collisional part proportional to
    (1 - alpha^2)(1 - 2 alpha^2) and a drag part 8 gamma xi0 (1 - tau). At the steady state
    xi0 (1 - tau) = zeta*_M tau^(3/2) / (2 (1 + gamma (d+2) tau)) (the MA balance), so both
    parts carry the factor (1 - alpha^2); the sign of the rest at alpha = 1 (where tau = 1)
    changes at gamma_c, the root of a linear equation.
    """
    d = _dt(dims)
    src = drag_a2_source(dims)
    c = drag_ma_quartic(dims)          # c4 x^4 + c3 x^3 + c2 x^2 + c0, c3 = -zeta*_M
    zeta_m = -c[1]
    xi_st = zeta_m * tau ** sp.Rational(3, 2) / (2 * (1 - tau) * (1 + gamma_drag * (d + 2) * tau))
    reduced = _tidy(src.subs(xi0, xi_st) / zeta_m)
    at_elastic = _tidy(reduced.subs(tau, 1).subs(sp.Symbol("alpha", real=True), 1))
    A, b = sp.linear_eq_to_matrix([sp.numer(sp.together(at_elastic))], [gamma_drag])
    return _tidy(A.LUsolve(b)[0])
