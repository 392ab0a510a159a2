"""Langevin drag on smooth particles (Articles 1, 4): steady states, evolution, Kovacs slope.

Thin wrappers over ``kinetics_sym/generated/driven_ma.py`` (derivation:
:mod:`kinetics_sym.derive.drag`); temperatures in units of T_b, time t* = nu_b t,
``xi0`` = xi0/nu_b. ``dims`` HD/HS means d_t = 2/3.

>>> round(drag_state("HD", approx="ma", alpha=1.0, xi0=1.0, gamma=0.1)["T_st"], 12)
1.0
"""
from __future__ import annotations

import numpy as np

from kinetics_sym.model import get_dims
from kinetics_sym.numeric.registry import finish
from kinetics_sym.numeric.thermostat import check_errors, driven_module, nan_points, required

__all__ = ["DRAG_APPROX", "CUMULANTS", "drag_state", "drag_rhs", "drag_evolve", "kovacs_slope"]

DRAG_APPROX = ("ma", "sonine", "sonine_a3")
CUMULANTS = {"ma": (), "sonine": ("a2",), "sonine_a3": ("a2", "a3")}


def _drag_coeffs(d, scheme, x, a, x0, g):
    gen = driven_module()
    out = {}
    for f in ("tau",) + CUMULANTS[scheme]:
        for c in ("0",) + CUMULANTS[scheme]:
            out[f"{f}_{c}"] = np.asarray(getattr(gen, f"drag_{scheme}_{f}_{c}_{d}")(x, a, x0, g),
                                         dtype=float)
    return out


def _drag_cumulants(d, approx, x, a, x0, g):
    if approx == "ma":
        return {}, _drag_coeffs(d, "sonine", x, a, x0, g)["tau_0"]
    c = _drag_coeffs(d, approx, x, a, x0, g)
    if approx == "sonine":
        cums = {"a2": -c["a2_0"] / c["a2_a2"]}
    else:
        det = c["a2_a2"] * c["a3_a3"] - c["a2_a3"] * c["a3_a2"]
        cums = {"a2": (-c["a2_0"] * c["a3_a3"] + c["a3_0"] * c["a2_a3"]) / det,
                "a3": (-c["a3_0"] * c["a2_a2"] + c["a2_0"] * c["a3_a2"]) / det}
    res = c["tau_0"] + sum(c[f"tau_{k}"] * v for k, v in cums.items())
    return cums, res


def _bisect(func, lo, hi, n=60):
    flo = func(lo)
    for _ in range(n):
        mid = 0.5 * (lo + hi)
        fm = func(mid)
        left = np.sign(fm) == np.sign(flo)
        lo, flo, hi = np.where(left, mid, lo), np.where(left, fm, flo), np.where(left, hi, mid)
    return 0.5 * (lo + hi)


def drag_state(dims: str, *, approx: str = "sonine", alpha=None, xi0=None, gamma=None,
               errors: str = "nan") -> dict:
    """Steady state under Langevin drag (smooth particles, d_t of ``dims``): T_st/T_b, a2, a3.

    ``approx``: ``ma`` (a2 = a3 = 0), ``sonine`` (T, a2; Article 4's first Sonine
    approximation) or ``sonine_a3`` (T, a2, a3; Article 1's extended one). The steady x =
    (T/T_b)^(1/2) is the root in (0, 1] of the tau balance at the steady cumulants (an affine
    solve per x); the MA root is unique there (Descartes), and for the Sonine schemes the sign
    change nearest to it is taken (grid of 400 points, then 60 bisections).

    >>> s = drag_state("HD", approx="ma", alpha=0.6, xi0=0.89, gamma=0.0)
    >>> round(s["T_st"], 6)
    0.857299
    """
    check_errors(errors)
    if approx not in DRAG_APPROX:
        raise ValueError(f"approx={approx!r} is not allowed for driving=drag; allowed values: "
                         f"{', '.join(DRAG_APPROX)}")
    d = get_dims(dims).name
    p = required("drag steady state", alpha=alpha, xi0=xi0, gamma=gamma)
    a, x0, g = (np.asarray(v, dtype=float) for v in np.broadcast_arrays(
        p["alpha"], p["xi0"], p["gamma"]))
    shape = a.shape
    a, x0, g = a.ravel(), x0.ravel(), g.ravel()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        def ma(x):
            return _drag_cumulants(d, "ma", x, a, x0, g)[1]
        x_ma = _bisect(ma, np.full(a.shape, 1e-12), np.ones(a.shape))
        x = x_ma
        bad = np.zeros(a.shape, dtype=bool)
        if approx != "ma":
            grid = np.linspace(1e-3, 1.0, 400)[:, None]
            vals = _drag_cumulants(d, approx, grid, a, x0, g)[1]
            change = np.sign(vals[1:]) != np.sign(vals[:-1])
            dist = np.where(change, np.abs(grid[:-1] - x_ma), np.inf)
            k = np.argmin(dist, axis=0)
            bad = ~np.isfinite(dist[k, np.arange(a.size)])
            lo, hi = grid[k, 0], grid[k + 1, 0]
            x = _bisect(lambda z: _drag_cumulants(d, approx, z, a, x0, g)[1], lo, hi)
        elastic = a == 1.0
        bad &= ~elastic
        x = np.where(elastic, 1.0, x)
        cums, _ = _drag_cumulants(d, approx, x, a, x0, g)
    out = {"T_st": x * x}
    for name in ("a2", "a3"):
        v = np.where(elastic, 0.0, cums[name]) if name in cums else np.zeros(a.shape)
        out[name] = v
    for key in out:
        out[key] = nan_points(out[key], bad, f"no steady root of the {approx} tau balance in "
                               "(0, 1]", errors)
        out[key] = finish(np.reshape(out[key], shape))
    return out


def drag_rhs(dims: str, state, *, approx: str, alpha, xi0, gamma):
    """Right-hand sides in t* = nu_b t of the linearised drag equations at ``state``.

    ``state`` = (tau, a2[, a3]) with tau = T/T_b (MA: (tau,)); returns an array of the same
    length (generated affine coefficients at x = tau^(1/2)).
    """
    d = get_dims(dims).name
    if approx not in DRAG_APPROX:
        raise ValueError(f"approx={approx!r} is not allowed for driving=drag; allowed values: "
                         f"{', '.join(DRAG_APPROX)}")
    scheme = "sonine" if approx == "ma" else approx
    x = np.sqrt(state[0])
    c = _drag_coeffs(d, scheme, x, alpha, xi0, gamma)
    cums = dict(zip(CUMULANTS[approx], state[1:]))
    return np.array([c[f"{f}_0"] + sum(c[f"{f}_{k}"] * v for k, v in cums.items())
                     for f in ("tau",) + CUMULANTS[approx]], dtype=float)


def drag_evolve(dims: str, t, *, approx: str = "sonine", T0, a20=0.0, a30=0.0, alpha, xi0,
                gamma):
    """Integrate the drag equations from T(0)/T_b = T0, a2(0), a3(0) (LSODA, rtol 1e-10).

    Returns {"t", "T", "a2"[, "a3"]}; t* = nu_b t.
    """
    from scipy.integrate import solve_ivp

    p = required("drag_evolve", T=T0, alpha=alpha, xi0=xi0, gamma=gamma)
    y0 = [p["T"]] + [float(v) for v in (a20, a30)[:len(CUMULANTS[approx])]]
    t = np.asarray(t, dtype=float)
    sol = solve_ivp(lambda _, y: drag_rhs(dims, y, approx=approx, alpha=p["alpha"],
                                          xi0=p["xi0"], gamma=p["gamma"]),
                    (0.0, float(t.max())), y0, t_eval=t, method="LSODA", rtol=1e-10, atol=1e-12)
    out = {"t": sol.t, "T": sol.y[0]}
    out.update({k: sol.y[i + 1] for i, k in enumerate(CUMULANTS[approx])})
    return out


def kovacs_slope(dims: str, *, approx: str = "sonine", alpha, xi0, gamma, a2_K, a3_K=0.0):
    """d(T/T_b)/dt* right after a Kovacs jump that puts T at the new T_st (Article 4 Eq. 29).

    The tau row is affine in the cumulants and vanishes at the steady state, so the slope is
    tau_a2 (a2_K - a2_st) [+ tau_a3 (a3_K - a3_st)]. tau_a2 < 0, so its sign (the hump's:
    upward if > 0) is that of a2_st - a2_K.
    """
    if approx == "ma":
        raise ValueError("approx='ma' has no cumulants, hence no Kovacs hump; allowed values: "
                         "sonine, sonine_a3")
    st = drag_state(dims, approx=approx, alpha=alpha, xi0=xi0, gamma=gamma, errors="raise")
    state = [st["T_st"], a2_K] + ([a3_K] if approx == "sonine_a3" else [])
    return float(drag_rhs(dims, state, approx=approx, alpha=alpha, xi0=xi0, gamma=gamma)[0])


