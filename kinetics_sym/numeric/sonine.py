"""Numeric API of the Sonine approximation (generated evaluators only; never imports SymPy).

Registers, under ``approx="sonine"`` in :data:`kinetics_sym.numeric.QUANTITIES`:
``theta_hcs``, ``a20_hcs``, ``a02_hcs``, ``a11_hcs``, ``a00_1_hcs`` (spheres only) for rough
particles, and ``a2_hcs``, ``a3_hcs`` for smooth particles (``dims`` HD | HS meaning d_t = 2 | 3).

Rough HCS (first-order Sonine truncation of Article 5), variant ``"linear"`` (default; see
:mod:`kinetics_sym.derive.rough_sonine` for why): at fixed theta the cumulant right-hand sides
of the generated ODEs are affine in the cumulants, so a(theta) is one small linear solve; theta
is the root of d ln theta/ds = 0 (xi_t* = xi_r* with Sonine-corrected rates) closest to the
Maxwellian-approximation theta. :mod:`kinetics_sym.numeric.sonine_root` does this vectorised
over parameter arrays, from one call of each generated right-hand side per call (a few ms per
scalar call, ~0.2 ms per point in arrays; docs/benchmarks.md). The ``"nonlinear"`` variant solves the full system per point with
``scipy.optimize.fsolve`` from the Maxwellian point (theta_MA, 0, ...), falling back to the
linear fixed point as the start. The homogeneous linear stability (:func:`hcs_state` only) is the
spectrum of the Jacobian of the full ODE system at the fixed point (central differences of the
generated right-hand sides, step 1e-6 relative).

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
from kinetics_sym.numeric.ma import theta_hcs as theta_hcs_ma
from kinetics_sym.numeric.ma import xi_r as xi_r_ma
from kinetics_sym.numeric.ma import xi_t as xi_t_ma
from kinetics_sym.numeric.registry import register_quantity
from kinetics_sym.numeric.sonine_root import linear_fixed_point, rhs_functions

__all__ = [
    "BREAKDOWN_LIMIT",
    "ROUGH_VARIANTS",
    "SMOOTH_VARIANTS",
    "SonineBreakdownWarning",
    "a00_1_hcs",
    "a02_hcs",
    "a2_hcs",
    "a3_hcs",
    "a11_hcs",
    "a20_hcs",
    "cumulant_names",
    "evolve",
    "hcs_state",
    "rhs",
    "theta_hcs",
]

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
    """Right-hand side d/ds of (theta, a20, a02, a11[, a00_1]) of the rough Sonine ODEs.

    ``state`` is a sequence or array of shape (1 + n, ...): one call per generated function,
    broadcast over the trailing axes and over array parameters. Returns shape (1 + n, ...).
    """
    _check(variant, ROUGH_VARIANTS)
    funcs = rhs_functions(get_dims(dims).name, variant)
    y = np.asarray(state, dtype=float)
    if y.shape[:1] != (len(funcs),):
        raise ValueError(f"state has {y.shape[:1]} entries; allowed: {len(funcs)} "
                         f"(theta, {', '.join(cumulant_names(dims))})")
    return np.stack(np.broadcast_arrays(*(f(alpha, beta, kappa, *y) for f in funcs)))


def _jacobian(d, x, alpha, beta, kappa, variant):
    """Central differences (step 1e-6 relative) of :func:`rhs` at x, all columns in one call."""
    x = np.asarray(x, dtype=float)
    h = 1e-6 * np.maximum(np.abs(x), 1.0)
    steps = np.diag(h)
    r = rhs(d, np.concatenate([x[:, None] + steps, x[:, None] - steps], axis=1),
            alpha=alpha, beta=beta, kappa=kappa, variant=variant)
    return (r[:, :x.size] - r[:, x.size:]) / (2 * h)


class SonineBreakdownWarning(UserWarning):
    """The Sonine fixed point has a cumulant of order one: the truncation is not reliable."""


#: |cumulant| above which the first-order Sonine truncation is flagged (docs/validation.md:
#: against DSMC the SA theta is worse than the MA one once a02 is of order one)
BREAKDOWN_LIMIT = 1.0


def _params(alpha, beta, kappa):
    """Validated, broadcast 1-D (alpha, beta, kappa) and their common shape; beta = -1 raises."""
    arrs = np.broadcast_arrays(*(np.asarray(check_param(n, v), float) for n, v in
                                 (("alpha", alpha), ("beta", beta), ("kappa", kappa))))
    if np.any(arrs[1] == -1.0):
        raise ValueError("beta=-1.0 is not allowed for the rough HCS (smooth particles: "
                         "theta -> inf); allowed range: (-1, 1]; use a2_hcs / a3_hcs")
    return tuple(x.ravel() for x in arrs), arrs[0].shape


def _states(d, a, b, k, variant):
    """HCS states x (P, 1 + n) = (theta, cumulants) and theta_MA (P,) for 1-D parameters.

    Linear variant: :func:`~kinetics_sym.numeric.sonine_root.linear_fixed_point`, vectorised.
    Nonlinear variant: ``fsolve`` per point from (theta_MA, 0, ...), then from the linear point.
    """
    one = (lambda v: float(v[0])) if a.size == 1 else (lambda v: v)   # scalar fast path
    th_ma = np.asarray(theta_hcs_ma(d, alpha=one(a), beta=one(b), kappa=one(k)),
                       dtype=float).reshape(a.shape)
    x = np.zeros((a.size, 1 + len(cumulant_names(d))))
    x[:, 0] = 1.0
    rough = ~((a == 1.0) & (b == 1.0))     # Pidduck: Maxwellian at equipartition, exactly
    if rough.any():
        theta, cums = linear_fixed_point(d, a[rough], b[rough], k[rough], th_ma[rough])
        x[rough, 0], x[rough, 1:] = theta, cums
    if variant == "nonlinear":
        from scipy.optimize import fsolve

        for i in np.nonzero(rough)[0]:
            def g(y, i=i):
                return rhs(d, y, alpha=a[i], beta=b[i], kappa=k[i], variant=variant)
            for start in (np.r_[th_ma[i], np.zeros(x.shape[1] - 1)], x[i].copy()):
                y, _, ier, _ = fsolve(g, start, xtol=1e-13, full_output=True)
                if ier == 1 and y[0] > 0:
                    x[i] = y
                    break
            else:
                raise ValueError(f"no Sonine HCS fixed point (nonlinear variant) for "
                                 f"alpha={float(a[i])}, beta={float(b[i])}, "
                                 f"kappa={float(k[i])}")
    return x, th_ma


def _warn_breakdown(d, x, a, b, k, stacklevel):
    """One SonineBreakdownWarning per call if some point has a cumulant |a| > BREAKDOWN_LIMIT."""
    names = cumulant_names(d)
    cums = np.abs(x[:, 1:])
    bad = np.nonzero((cums > BREAKDOWN_LIMIT).any(axis=1))[0]
    if not bad.size:
        return
    i = bad[0]
    j = int(np.argmax(cums[i]))
    where = f"alpha={float(a[i])}, beta={float(b[i])}, kappa={float(k[i])}"
    what = f"{names[j]}={x[i, 1 + j]:.3g} (|a| > {BREAKDOWN_LIMIT})"
    if a.size == 1:
        head = f"Sonine HCS at dims={d}, {where} has {what}"
    else:
        head = (f"Sonine HCS at dims={d}: {bad.size} of {a.size} points have a cumulant with "
                f"|a| > {BREAKDOWN_LIMIT} (first: {where}, {what})")
    warnings.warn(head + ": the first-order truncation has broken down; see docs/validation.md",
                  SonineBreakdownWarning, stacklevel=stacklevel + 1)


def hcs_state(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH) -> dict:
    """HCS fixed point of the rough Sonine ODEs and its homogeneous stability (scalars).

    Returns {"theta", "a20", "a02", "a11"[, "a00_1"], "theta_ma", "eigenvalues",
    "max_re_eig"}; the fixed point is linearly stable when max_re_eig < 0. Smooth particles
    (beta = -1) have no finite rough HCS: use :func:`a2_hcs`. For the fixed point alone (and
    arrays of parameters) use :func:`theta_hcs`, :func:`a20_hcs`, ...: they skip the Jacobian.
    """
    _check(variant, ROUGH_VARIANTS)
    d = get_dims(dims).name
    (a, b, k), shape = _params(alpha, beta, kappa)
    if a.size != 1:
        raise ValueError(f"hcs_state takes scalar parameters, got shape {shape}; allowed: "
                         "floats (use theta_hcs, a20_hcs, ... for arrays)")
    x, th_ma = _states(d, a, b, k, variant)
    eig = np.linalg.eigvals(_jacobian(d, x[0], a[0], b[0], k[0], variant))
    out = {"theta": float(x[0, 0]), **{n: float(v) for n, v in zip(cumulant_names(d), x[0, 1:])},
           "theta_ma": float(th_ma[0]), "eigenvalues": eig, "max_re_eig": float(np.max(eig.real))}
    _warn_breakdown(d, x, a, b, k, stacklevel=2)
    return out


def _rough(dims, name, alpha, beta, kappa, variant=DEFAULT_ROUGH):
    d = get_dims(dims).name
    if name == "a00_1" and d != "HS":
        raise ValueError(f"a00_1_hcs is not allowed for dims={dims!r} (c.w = 0 for disks); "
                         "allowed values: HS")
    _check(variant, ROUGH_VARIANTS)
    (a, b, k), shape = _params(alpha, beta, kappa)
    x, _ = _states(d, a, b, k, variant)
    _warn_breakdown(d, x, a, b, k, stacklevel=3)
    out = x[:, (("theta",) + cumulant_names(d)).index(name)].reshape(shape)
    return float(out) if out.ndim == 0 else out


@register_quantity("theta_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine")
def theta_hcs(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """HCS temperature ratio theta with Sonine-corrected rates (truncation a20, a02, a11
    [, a00_1]; Article 5)."""
    return _rough(dims, "theta", alpha, beta, kappa, variant)


@register_quantity("a20_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine", tags=("cumulant",))
def a20_hcs(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """HCS translational fourth cumulant a20 (Sonine approximation, Article 5)."""
    return _rough(dims, "a20", alpha, beta, kappa, variant)


@register_quantity("a02_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine", tags=("cumulant",))
def a02_hcs(dims: str, *, alpha, beta, kappa, variant: str = DEFAULT_ROUGH):
    """HCS rotational fourth cumulant a02 (Sonine approximation, Article 5)."""
    return _rough(dims, "a02", alpha, beta, kappa, variant)


@register_quantity("a11_hcs", params=("alpha", "beta", "kappa"), optional=("variant",),
                   approx="sonine", tags=("cumulant",))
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
