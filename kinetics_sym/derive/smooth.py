"""Smooth inelastic hard d_t-spheres (IHS): Sonine-linearised moments, evolution, HCS a2 and a3.

Stage "Sonine linear system" (smooth part). Everything comes from the engine
(:func:`kinetics_sym.derive.moments.collisional_integral`) at beta = -1, where the rotational
degrees of freedom decouple, with phi = phi_M [1 + a2 S_2(c^2) + a3 S_3(c^2)]:

    mu_k = -I[c^k]  (thesis Eq. coll_mom_IHS_def),
    mu_k ~ mu_k^M + sum_j a_j (-I[c^k; S_j on particle 1] - I[c^k; S_j on particle 2])
           [+ a2^2 (-I[c^k; S_2 on both])  for the quadratic variant].

Moment hierarchy (derived from the reduced BE, Eq. red_BE_IHS_free, multiplied by c^2k and
integrated by parts: -<c . d/dc c^2k> = -2k <c^2k>):

    (K/2) d<c^2k>/ds = (2k/d_t) mu_2 <c^2k> - mu_2k,

whose steady version is Eq. hierarchy_moms_IHS, mu_2 <c^2k> = d_t mu_2k / (2k). With
<c^4> = <c^4>_M (1 + a2) and <c^6> = <c^6>_M (1 + 3 a2 - a3) (Eq. comp_moments_ck_Max, derived
in :mod:`.sonine`) this gives d a2/ds and d a3/ds; temperature: d ln T/ds = -2 zeta* with
zeta* = 2 mu_2 / (d_t K) (Haff's law in s, Eq. Haffs_law_coll).

Linearisation variants (:data:`VARIANTS`):

* ``"linear"`` (default): truncation at a3, right-hand sides fully linear in (a2, a3),
  including the products mu_2 <c^2k>. This is the scheme of Article 2 (whose evolution equations
  are built so that their steady state is the (a2, a3) linear HCS estimate of Santos & Montanero
  2009), and the HCS values are closed-form rational functions of alpha and d_t.
* ``"linear_a2"``: first Sonine approximation, a3 = 0, linear in a2 (van Noije & Ernst 1998);
  its HCS a2 is the classic closed form (tested as an oracle).
* ``"quadratic_a2"``: a3 = 0, keeping every a2^2 term (the S_2 x S_2 term of the collisional
  moments and of the product mu_2 <c^4>); its HCS a2 is the root of a quadratic continuously
  connected to a2 = 0 at alpha = 1.

Default: ``"linear"``, because retaining a3 corrects the a2 estimate at strong inelasticity
(the first-Sonine a2 is known to deteriorate for alpha below ~0.6) while keeping a unique,
closed-form HCS, and it is the variant the thesis (Article 2) uses for the transient equations.
"""
from __future__ import annotations

import sympy as sp

from kinetics_sym.cache import disk_cached
from kinetics_sym.derive.moments import collisional_integral
from kinetics_sym.derive.sonine import smooth_moment_from_cumulants, sonine_S
from kinetics_sym.symbols import K_dt, a2, a3, alpha, beta, c_sq, d_t

__all__ = ["VARIANTS", "DEFAULT_VARIANT", "smooth_moment_terms", "smooth_moments",
           "smooth_evolution", "smooth_hcs", "smooth_hcs_quadratic_coefficients"]

VARIANTS = ("linear", "linear_a2", "quadratic_a2")
DEFAULT_VARIANT = "linear"


def _tidy(expr):
    return sp.factor(sp.cancel(sp.together(sp.expand(expr))))


def _dt(dims: str):
    if dims == "general":
        return d_t
    if dims in ("HD", "HD-explicit"):
        return sp.Integer(2)
    if dims in ("HS", "HS-explicit"):
        return sp.Integer(3)
    raise ValueError(f"dims={dims!r} is not allowed; allowed values: general, HD, HS, "
                     "HD-explicit, HS-explicit")


def _route(dims: str) -> str:
    # the smooth moments depend on d_t only; "HD"/"HS" specialise the general result
    return "general" if dims in ("general", "HD", "HS") else dims


def _smooth(expr, dims):
    out = expr.subs(beta, -1)
    if dims in ("HD", "HS"):
        out = out.subs(d_t, _dt(dims))
    return _tidy(out)


@disk_cached
def smooth_moment_terms(k: int, dims: str = "general") -> dict:
    """Coefficients of mu_k = -I[c^k] in the cumulants, beta = -1 (smooth), exact.

    Returns {"M": mu_k^M, "a2": ..., "a3": ..., "a2a2": ...}: the Maxwellian value, the linear
    coefficients (S_j on particle 1 plus S_j on particle 2) and the a2^2 coefficient.
    """
    dt = _dt(dims)
    route = _route(dims)
    psi = c_sq ** (k // 2)
    s = {2: sonine_S(2, d_t), 3: sonine_S(3, d_t)}
    if route != "general":
        s = {j: v.subs(d_t, dt) for j, v in s.items()}
    out = {"M": _smooth(-collisional_integral(psi, route), dims)}
    for j in (2, 3):
        out[f"a{j}"] = _smooth(-collisional_integral(psi, route, weight1=s[j])
                               - collisional_integral(psi, route, weight2=s[j]), dims)
    out["a2a2"] = _smooth(-collisional_integral(psi, route, weight1=s[2], weight2=s[2]), dims)
    return out


def smooth_moments(dims: str = "general", variant: str = DEFAULT_VARIANT) -> dict:
    """{"mu2", "mu4", "mu6"}: the collisional moments in the chosen truncation."""
    _check_variant(variant)
    out = {}
    for k in (2, 4, 6):
        t = smooth_moment_terms(k, dims)
        if variant == "linear":
            out[f"mu{k}"] = t["M"] + t["a2"] * a2 + t["a3"] * a3
        elif variant == "linear_a2":
            out[f"mu{k}"] = t["M"] + t["a2"] * a2
        else:
            out[f"mu{k}"] = t["M"] + t["a2"] * a2 + t["a2a2"] * a2**2
    return out


def _check_variant(variant: str):
    if variant not in VARIANTS:
        raise ValueError(f"variant={variant!r} is not allowed; allowed values: "
                         f"{', '.join(VARIANTS)}")


def _truncate(expr, variant: str):
    poly = sp.Poly(sp.expand(expr), a2, a3)
    keep = 1 if variant.startswith("linear") else 2
    return sp.Add(*[c * a2**i * a3**j for (i, j), c in poly.terms()
                    if i + j <= keep and (variant == "linear" or j == 0)])


@disk_cached
def smooth_evolution(dims: str = "general", variant: str = DEFAULT_VARIANT) -> dict:
    """Right-hand sides in s: {"lnT": d ln T/ds, "a2": d a2/ds[, "a3": d a3/ds]}.

    Derived from the moment hierarchy (module notes) with the variant's truncation.
    """
    _check_variant(variant)
    dt = _dt(dims)
    k = K_dt.subs(d_t, dt)
    mu = smooth_moments(dims, variant)
    m4, r4 = smooth_moment_from_cumulants(2, 3, dt)
    m6, r6 = smooth_moment_from_cumulants(3, 3, dt)
    x4 = 1 + r4[2] * a2 + r4[3] * a3      # <c^4>/<c^4>_M
    x6 = 1 + r6[2] * a2 + r6[3] * a3      # <c^6>/<c^6>_M
    if variant != "linear":
        x4, x6 = x4.subs(a3, 0), x6.subs(a3, 0)
    # (K/2) <c^2k>_M dx/ds = (2k/d) mu2 <c^2k>_M x - mu_2k
    dx4 = _truncate((2 / k) * (4 / dt * mu["mu2"] * x4 - mu["mu4"] / m4), variant)
    out = {"lnT": _tidy(-4 * mu["mu2"] / (k * dt)), "a2": _tidy(dx4 / r4[2])}
    if variant == "linear":
        dx6 = _truncate((2 / k) * (6 / dt * mu["mu2"] * x6 - mu["mu6"] / m6), variant)
        # dx6/ds = r6[2] da2/ds + r6[3] da3/ds
        out["a3"] = _tidy((dx6 - r6[2] * out["a2"]) / r6[3])
    return out


@disk_cached
def smooth_hcs(dims: str = "general", variant: str = DEFAULT_VARIANT) -> dict:
    """Closed-form HCS cumulants {"a2": ..., "a3": ...} of a linear variant (steady state).

    Solved with linear_eq_to_matrix + LU (never ``solve``).
    """
    if variant not in ("linear", "linear_a2"):
        raise ValueError(f"variant={variant!r} has no closed form; allowed values: linear, "
                         "linear_a2 (use smooth_hcs_quadratic_coefficients for quadratic_a2)")
    rhs = smooth_evolution(dims, variant)
    unknowns = [a2, a3] if variant == "linear" else [a2]
    eqs = [sp.numer(sp.together(rhs[str(u)])) for u in unknowns]
    A, b = sp.linear_eq_to_matrix([sp.expand(e) for e in eqs], unknowns)
    sol = A.LUsolve(b)
    out = {str(u): _tidy(v) for u, v in zip(unknowns, sol)}
    if variant == "linear_a2":
        out["a3"] = sp.Integer(0)
    return out


@disk_cached
def smooth_hcs_quadratic_coefficients(dims: str = "general") -> tuple:
    """(c0, c1, c2) with c0 + c1 a2 + c2 a2^2 proportional to d a2/ds (variant quadratic_a2)."""
    rhs = smooth_evolution(dims, "quadratic_a2")["a2"]
    poly = sp.Poly(sp.expand(rhs * 1), a2)
    c = [poly.coeff_monomial(a2**i) for i in range(3)]
    return tuple(_tidy(x) for x in c)


_ = alpha
