"""Numeric API of the Sonine approximation (generated evaluators only; never imports SymPy).

Registers, under ``approx="sonine"`` in :data:`kinetics_sym.numeric.QUANTITIES`:
``theta_hcs``, ``a20_hcs``, ``a02_hcs``, ``a11_hcs``, ``a00_1_hcs`` (spheres only) for rough
particles, and ``a2_hcs``, ``a3_hcs`` for smooth particles (``dims`` HD | HS meaning d_t = 2 | 3).

Rough HCS, variant ``"linear"`` (default; see :mod:`kinetics_sym.derive.rough_sonine` for why): at
fixed theta the cumulant right-hand sides of the
generated ODEs are affine in the cumulants, so a(theta) is one small linear solve; theta is then
the root of d ln theta/ds = 0 (xi_t* = xi_r* with Sonine-corrected rates), found by bracketing
around the Maxwellian-approximation theta and ``scipy.optimize.brentq``. The ``"nonlinear"``
variant solves the full system
with ``scipy.optimize.fsolve`` from the Maxwellian point (theta_MA, 0, ...), falling back to the
linear fixed point as the start. The homogeneous
linear stability is the spectrum of the Jacobian of the full ODE system at the fixed point
(central differences of the generated right-hand sides, step 1e-6 relative).

>>> round(a2_hcs("HS", alpha=1.0), 12)
0.0
>>> h = hcs_state("HD", alpha=1.0, beta=1.0, kappa=0.5)   # Pidduck: Maxwellian, theta = 1
>>> round(h["theta"], 9), round(abs(h["a20"]), 9)
(1.0, 0.0)
"""
from __future__ import annotations

import importlib
import warnings

import numpy as np

from kinetics_sym.model import check_param, get_dims
from kinetics_sym.numeric import register_quantity, theta_hcs as theta_hcs_ma
from kinetics_sym.numeric import xi_r as xi_r_ma, xi_t as xi_t_ma

__all__ = ["SMOOTH_VARIANTS", "ROUGH_VARIANTS", "SonineBreakdownWarning", "BREAKDOWN_LIMIT",
           "cumulant_names", "rhs", "hcs_state",
           "a2_hcs", "a3_hcs", "theta_hcs", "a20_hcs", "a02_hcs", "a11_hcs", "a00_1_hcs",
           "evolve"]

SMOOTH_VARIANTS = ("linear", "linear_a2", "quadratic_a2")
ROUGH_VARIANTS = ("nonlinear", "linear")
DEFAULT_ROUGH = "linear"


def _gen():
    return importlib.import_module("kinetics_sym.generated.sonine_hcs")


def cumulant_names(dims: str) -> tuple:
    """("a20", "a02", "a11"[, "a00_1"]): the cumulants of the truncation for ``dims``."""
    return ("a20", "a02", "a11") + (("a00_1",) if get_dims(dims).name == "HS" else ())


def _check(choice, allowed, name="variant"):
    if choice not in allowed:
        raise ValueError(f"{name}={choice!r} is not allowed; allowed values: {', '.join(allowed)}")


# --------------------------------------------------------------------------- smooth
def _smooth_scalar(dims, alpha, variant, which):
    d = get_dims(dims).name
    g = _gen()
    if which == "a3":
        if variant != "linear":
            return 0.0
        return float(getattr(g, f"a3_hcs_linear_{d}")(alpha))
    if variant in ("linear", "linear_a2"):
        return float(getattr(g, f"a2_hcs_{variant}_{d}")(alpha))
    c0, c1, c2 = (float(getattr(g, f"a2_quad_c{i}_{d}")(alpha)) for i in range(3))
    if c2 == 0.0:
        return -c0 / c1 if c1 else 0.0
    disc = c1 * c1 - 4 * c0 * c2
    if disc < 0:
        return float("nan")
    # the root continuously connected to a2 = 0 at alpha = 1 (c0 -> 0), cancellation-free
    return -2 * c0 / (c1 + np.copysign(np.sqrt(disc), c1))


def _smooth(dims, alpha, variant, which):
    _check(variant, SMOOTH_VARIANTS)
    a = check_param("alpha", alpha)
    out = np.vectorize(lambda x: _smooth_scalar(dims, x, variant, which), otypes=[float])(a)
    return float(out) if np.ndim(out) == 0 else out


@register_quantity("a2_hcs", params=("alpha",), optional=("variant",), approx="sonine")
def a2_hcs(dims: str, *, alpha, variant: str = "linear"):
    """Smooth (IHS) HCS fourth cumulant a2, Sonine approximation (d_t = 2 | 3 for HD | HS).

    variant: "linear" (default; a2, a3 linear), "linear_a2" (a3 = 0, van Noije-Ernst),
    "quadratic_a2" (a3 = 0, a2^2 kept).
    """
    return _smooth(dims, alpha, variant, "a2")


@register_quantity("a3_hcs", params=("alpha",), optional=("variant",), approx="sonine")
def a3_hcs(dims: str, *, alpha, variant: str = "linear"):
    """Smooth (IHS) HCS sixth cumulant a3 (variant "linear"; 0 in the a3 = 0 variants)."""
    return _smooth(dims, alpha, variant, "a3")


# --------------------------------------------------------------------------- rough
def rhs(dims: str, state, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """Right-hand side d/ds of (theta, a20, a02, a11[, a00_1]) of the rough Sonine ODEs."""
    _check(variant, ROUGH_VARIANTS)
    d = get_dims(dims).name
    g = _gen()
    names = ("theta",) + cumulant_names(d)
    state = [float(x) for x in state]
    return np.array([float(getattr(g, f"rhs_{variant}_{d}_{n}")(alpha, beta, kappa, *state))
                     for n in names])


def _cumulants_at(d, theta, alpha, beta, kappa):
    n = len(cumulant_names(d))
    base = rhs(d, [theta] + [0.0] * n, alpha=alpha, beta=beta, kappa=kappa,
               variant="linear")[1:]
    cols = []
    for j in range(n):
        e = [0.0] * n
        e[j] = 1.0
        cols.append(rhs(d, [theta] + e, alpha=alpha, beta=beta, kappa=kappa,
                        variant="linear")[1:] - base)
    return np.linalg.solve(np.array(cols).T, -base)


def _balance(d, theta, alpha, beta, kappa):
    a = _cumulants_at(d, theta, alpha, beta, kappa)
    return rhs(d, [theta, *a], alpha=alpha, beta=beta, kappa=kappa, variant="linear")[0] / theta


def _jacobian(d, x, alpha, beta, kappa, variant):
    n = len(x)
    jac = np.empty((n, n))
    for j in range(n):
        h = 1e-6 * max(abs(x[j]), 1.0)
        xp, xm = np.array(x, float), np.array(x, float)
        xp[j] += h
        xm[j] -= h
        jac[:, j] = (rhs(d, xp, alpha=alpha, beta=beta, kappa=kappa, variant=variant)
                     - rhs(d, xm, alpha=alpha, beta=beta, kappa=kappa, variant=variant)) / (2 * h)
    return jac


def _theta_root(d, th_ma, a, b, k):
    """Root of the theta balance closest (in log theta) to theta_MA.

    a(theta) has poles where the cumulant system is singular; sign changes across a pole are
    rejected by requiring a small residual at the bracketed root.
    """
    from scipy.optimize import brentq

    grid = th_ma * np.logspace(-1.5, 1.5, 121)
    vals = np.array([_balance(d, t, a, b, k) for t in grid])
    roots = []
    for i in range(len(grid) - 1):
        if np.isfinite(vals[i]) and np.isfinite(vals[i + 1]) and vals[i] * vals[i + 1] <= 0:
            t = brentq(lambda x: _balance(d, x, a, b, k), grid[i], grid[i + 1], xtol=1e-14,
                       rtol=1e-13)
            scale = max(abs(vals[i]), abs(vals[i + 1]), 1e-300)
            if abs(_balance(d, t, a, b, k)) <= 1e-6 * scale + 1e-12:
                roots.append(t)
    if not roots:
        raise ValueError(f"no Sonine HCS theta found near theta_MA={th_ma:.6g} for "
                         f"alpha={a}, beta={b}, kappa={k}")
    return min(roots, key=lambda t: abs(np.log(t / th_ma)))


class SonineBreakdownWarning(UserWarning):
    """The Sonine fixed point has a cumulant of order one: the truncation is not reliable."""


#: |cumulant| above which the first-order Sonine truncation is flagged (docs/validation.md:
#: against DSMC the SA theta is worse than the MA one once a02 is of order one)
BREAKDOWN_LIMIT = 1.0


def hcs_state(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH) -> dict:
    """HCS fixed point of the rough Sonine ODEs and its homogeneous stability (scalars).

    Returns {"theta", "a20", "a02", "a11"[, "a00_1"], "theta_ma", "eigenvalues",
    "max_re_eig"}; the fixed point is linearly stable when max_re_eig < 0. Smooth particles
    (beta = -1) have no finite rough HCS: use :func:`a2_hcs`.
    """
    from scipy.optimize import fsolve

    _check(variant, ROUGH_VARIANTS)
    d = get_dims(dims).name
    a, b, k = (check_param(n, v) for n, v in (("alpha", alpha), ("beta", beta), ("kappa", kappa)))
    if b == -1.0:
        raise ValueError("beta=-1.0 is not allowed for the rough HCS (smooth particles: "
                         "theta -> inf); allowed range: (-1, 1]; use a2_hcs / a3_hcs")
    th_ma = float(theta_hcs_ma(d, alpha=a, beta=b, kappa=k))
    names = cumulant_names(d)
    if a == 1.0 and b == 1.0:
        theta, cums = 1.0, np.zeros(len(names))
    else:
        theta = _theta_root(d, th_ma, a, b, k)
        cums = _cumulants_at(d, theta, a, b, k)
    x = np.array([theta, *cums])
    if variant == "nonlinear" and not (a == 1.0 and b == 1.0):
        def g(y):
            return rhs(d, y, alpha=a, beta=b, kappa=k, variant=variant)
        best = None
        for start in (np.array([th_ma] + [0.0] * len(names)), x):
            y, info, ier, _ = fsolve(g, start, xtol=1e-13, full_output=True)
            if ier == 1 and y[0] > 0 and (best is None or
                                          abs(np.log(y[0] / th_ma)) < abs(np.log(best[0] / th_ma))):
                best = y
            if best is not None:
                break
        if best is None:
            raise ValueError(f"no Sonine HCS fixed point (nonlinear variant) for alpha={a}, "
                             f"beta={b}, kappa={k}")
        x = best
    eig = np.linalg.eigvals(_jacobian(d, x, a, b, k, variant))
    out = {"theta": float(x[0]), **{n: float(v) for n, v in zip(names, x[1:])},
           "theta_ma": th_ma, "eigenvalues": eig, "max_re_eig": float(np.max(eig.real))}
    worst = max(names, key=lambda n: abs(out[n]))
    if abs(out[worst]) > BREAKDOWN_LIMIT:
        warnings.warn(f"Sonine HCS at dims={d}, alpha={a}, beta={b}, kappa={k} has "
                      f"{worst}={out[worst]:.3g} (|a| > {BREAKDOWN_LIMIT}): the first-order "
                      "truncation has broken down; see docs/validation.md",
                      SonineBreakdownWarning, stacklevel=2)
    return out


def _rough(dims, name, alpha, beta, kappa, variant=DEFAULT_ROUGH):
    d = get_dims(dims).name
    if name == "a00_1" and d != "HS":
        raise ValueError(f"a00_1_hcs is not allowed for dims={dims!r} (c.w = 0 for disks); "
                         "allowed values: HS")
    arrs = np.broadcast_arrays(*(np.asarray(check_param(n, v), float) for n, v in
                                 (("alpha", alpha), ("beta", beta), ("kappa", kappa))))
    out = np.vectorize(lambda a, b, k: hcs_state(d, alpha=a, beta=b, kappa=k,
                                                 variant=variant)[name], otypes=[float])(*arrs)
    return float(out) if np.ndim(out) == 0 else out


@register_quantity("theta_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine")
def theta_hcs(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """HCS temperature ratio theta with Sonine-corrected rates (truncation a20, a02, a11
    [, a00_1]; Article 5)."""
    return _rough(dims, "theta", alpha, beta, kappa, variant)


@register_quantity("a20_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine")
def a20_hcs(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """HCS translational fourth cumulant a20 (Sonine approximation, Article 5)."""
    return _rough(dims, "a20", alpha, beta, kappa, variant)


@register_quantity("a02_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine")
def a02_hcs(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """HCS rotational fourth cumulant a02 (Sonine approximation, Article 5)."""
    return _rough(dims, "a02", alpha, beta, kappa, variant)


@register_quantity("a11_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine")
def a11_hcs(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """HCS translational-rotational energy correlation a11 (Sonine approximation)."""
    return _rough(dims, "a11", alpha, beta, kappa, variant)


@register_quantity("a00_1_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine")
def a00_1_hcs(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """HCS c.w orientational cumulant a00^(1), spheres only (ValueError for HD)."""
    return _rough(dims, "a00_1", alpha, beta, kappa, variant)


# --------------------------------------------------------------------------- evolution
def evolve(dims: str, *, alpha, beta, kappa, theta0, s_max, approx: str = "sonine",
           variant: str = DEFAULT_ROUGH, n_points: int = 101, **cumulants0):
    """Integrate the homogeneous ODEs in s (``scipy.integrate.solve_ivp``, LSODA, rtol 1e-10).

    approx="ma": d theta/ds = 2 theta (xi_t* - xi_r*) with the MA rates (cumulants 0);
    approx="sonine": the full Sonine ODE system of the chosen variant, initial cumulants from
    ``cumulants0`` (default 0). Returns {"s": array, "theta": array, "a20": array, ...}.
    """
    from scipy.integrate import solve_ivp

    _check(approx, ("ma", "sonine"), "approx")
    d = get_dims(dims).name
    a, b, k = (check_param(n, v) for n, v in (("alpha", alpha), ("beta", beta), ("kappa", kappa)))
    th0 = check_param("theta", theta0)
    s_max = check_param("time", s_max)
    names = cumulant_names(d)
    for key in cumulants0:
        if key not in names:
            raise ValueError(f"{key} is not a cumulant of dims={d}; allowed: {', '.join(names)}")
    s_eval = np.linspace(0.0, s_max, int(n_points))
    if approx == "ma":
        def f(_, y):
            t = y[0]
            return [2 * t * (xi_t_ma(d, alpha=a, beta=b, kappa=k, theta=t)
                             - xi_r_ma(d, alpha=a, beta=b, kappa=k, theta=t))]
        y0 = [th0]
    else:
        _check(variant, ROUGH_VARIANTS)

        def f(_, y):
            return rhs(d, y, alpha=a, beta=b, kappa=k, variant=variant)
        y0 = [th0] + [float(cumulants0.get(n, 0.0) or 0.0) for n in names]
    sol = solve_ivp(f, (0.0, s_max), y0, t_eval=s_eval, method="LSODA", rtol=1e-10, atol=1e-12)
    if not sol.success:
        raise ValueError(f"integration failed: {sol.message}")
    out = {"s": sol.t, "theta": sol.y[0]}
    for i, n in enumerate(names):
        out[n] = sol.y[i + 1] if approx == "sonine" else np.zeros_like(sol.t)
    return out
