"""Driven steady states and transients: splitting thermostat (Article 6), Langevin drag (1, 4).

Thin wrappers over ``kinetics_sym/generated/driven_ma.py`` (derivations in
:mod:`kinetics_sym.derive.splitting` and :mod:`kinetics_sym.derive.drag`). Conventions are those
of the DSMC scenes (docs/driven.md): temperatures in units of T_wn (splitting) or T_b (drag),
time t* = nu_wn t or nu_b t, ``xi0`` = xi0/nu_b. Registered quantities (``driving=`` selects the
thermostat): ``T_st`` (splitting: ma; drag: ma | sonine | sonine_a3), ``theta_st`` (splitting,
ma), ``a2_st`` / ``a3_st`` (drag: sonine, sonine_a3 / sonine_a3), ``eps_cr`` (splitting, ma;
``T0`` = T(0)/T_st, ``theta0`` = theta(0)) and ``thermal_distance`` (``T`` = T/T_st).

Array points where a steady state does not exist are NaN with one counted
:class:`DrivenStateWarning` (``errors="raise"``: ValueError); a scalar input raises. Documented values at the hard
inputs: for the splitting thermostat eps = 0 and eps = 1 are regular (theta_st finite for
beta > -1); no dissipation (alpha = 1 and |beta| = 1) gives T_st = inf; smooth particles
(beta = -1) are a smooth gas (T_st = T_t,st = ((1-eps) d_t/(2(1-alpha^2)))^(2/3), 0 at eps = 1,
inf at alpha = 1) with no steady theta (NaN + warning). For drag, gamma = 0 is linear drag and
alpha = 1 gives the bath's Maxwellian (T_st = 1, a2 = a3 = 0) exactly.

>>> round(T_st("HD", driving="drag", alpha=1.0, xi0=1.0, gamma=0.1), 12)
1.0
>>> theta_st("HD", driving="splitting", alpha=0.8, beta=0.0, kappa=0.5, eps=0.0)
0.25
"""
from __future__ import annotations

import warnings

import numpy as np

from kinetics_sym.model import check_param, get_dims
from kinetics_sym.numeric.registry import finish, generated, register_quantity

__all__ = ["DrivenStateWarning", "DRIVINGS", "T_st", "theta_st", "a2_st", "a3_st", "eps_cr",
           "thermal_distance", "splitting_rhs", "splitting_evolve", "overshoots",
           "drag_state", "drag_rhs", "drag_evolve", "kovacs_slope"]

DRIVINGS = ("splitting", "drag")
_DRAG_APPROX = ("ma", "sonine", "sonine_a3")
_CUMS = {"ma": (), "sonine": ("a2",), "sonine_a3": ("a2", "a3")}


class DrivenStateWarning(UserWarning):
    """Some points of an array have no steady state (they are NaN)."""


def _gen():
    return generated("driven_ma")


def _nan_points(value, bad, what: str, errors: str):
    bad = np.asarray(bad, dtype=bool)
    if np.any(bad):
        if errors == "raise" or bad.ndim == 0:
            raise ValueError(what)
        warnings.warn(f"{int(bad.sum())} point(s) set to NaN: {what}", DrivenStateWarning,
                      stacklevel=4)
        value = np.where(bad, np.nan, value)
    return value


def _check_errors(errors):
    if errors not in ("nan", "raise"):
        raise ValueError(f"errors={errors!r} is not allowed; allowed values: nan, raise")


def _need(driving, allowed, quantity):
    if driving not in allowed:
        raise ValueError(f"driving={driving!r} is not allowed for {quantity}; allowed values: "
                         f"{', '.join(allowed)}")


def _required(quantity, **params):
    for k, v in params.items():
        if v is None:
            raise ValueError(f"{k} is required for {quantity}")
    return {k: check_param(k, v) for k, v in params.items()}


# --------------------------------------------------------------------------- splitting
def _split(dims, alpha, beta, kappa, eps, errors):
    d = get_dims(dims)
    a, b, k, e = np.broadcast_arrays(alpha, beta, kappa, eps)
    g = _gen()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        th = np.asarray(getattr(g, f"split_theta_st_{d.name}")(a, b, k, e), dtype=float)
        p = np.asarray(getattr(g, f"split_P_st_{d.name}")(a, b, k, e), dtype=float)
        tau = p ** (2.0 / 3.0) * (d.d_t + d.d_r * th) / (d.d_t + d.d_r)
        lossless = (a == 1.0) & (np.abs(b) == 1.0)
        tau = np.where(lossless & (b == 1.0), np.inf, tau)
        th = np.where(lossless & (b == 1.0), 1.0, th)
        smooth = b == -1.0
        xt = ((1.0 - e) * d.d_t / (2.0 * (1.0 - a * a))) ** (2.0 / 3.0)
        tau = np.where(smooth, xt, tau)
    return th, tau, smooth


def theta_st(dims: str, *, driving: str = "splitting", alpha=None, beta=None, kappa=None,
             eps=None, errors: str = "nan"):
    """Steady theta = T_r/T_t under the splitting thermostat, MA (Article 6 Eqs. 26).

    A rational function of (alpha, beta, kappa, eps), derived in
    :func:`kinetics_sym.derive.splitting.splitting_steady_ma`; increasing in eps.

    >>> round(theta_st("HD", alpha=0.8, beta=0.0, kappa=0.5, eps=0.5), 6)
    1.348
    """
    _check_errors(errors)
    _need(driving, ("splitting",), "theta_st")
    p = _required("theta_st", alpha=alpha, beta=beta, kappa=kappa, eps=eps)
    th, _, smooth = _split(dims, p["alpha"], p["beta"], p["kappa"], p["eps"], errors)
    th = _nan_points(th, smooth, "beta=-1 (smooth): rotations decouple, theta has no steady "
                     "value; allowed: beta in (-1, 1]", errors)
    return finish(th)


def T_st(dims: str, *, driving: str, approx: str = "ma", alpha=None, beta=None, kappa=None,
         eps=None, xi0=None, gamma=None, errors: str = "nan"):
    """Steady temperature: T_st/T_wn (splitting, MA) or T_st/T_b (drag: ma|sonine|sonine_a3).

    Splitting: (T_t/T_wn)^(3/2) = d_t / (2 (d_t xi_t* + d_r theta xi_r*)) at theta_st.
    Drag: the physical root x^2 of the steady tau balance (MA: the unique positive root of a
    quartic in x = (T/T_b)^(1/2), Article 4 Eq. 18).

    >>> round(T_st("HD", driving="splitting", alpha=0.8, beta=0.0, kappa=0.5, eps=0.5), 6)
    1.134221
    """
    _check_errors(errors)
    _need(driving, DRIVINGS, "T_st")
    if driving == "splitting":
        if approx != "ma":
            raise ValueError(f"approx={approx!r} is not allowed for T_st with driving=splitting; "
                             "allowed values: ma")
        p = _required("T_st", alpha=alpha, beta=beta, kappa=kappa, eps=eps)
        return finish(_split(dims, p["alpha"], p["beta"], p["kappa"], p["eps"], errors)[1])
    return finish(drag_state(dims, approx=approx, alpha=alpha, xi0=xi0, gamma=gamma,
                             errors=errors)["T_st"])


def splitting_rhs(dims: str, tau, theta, *, alpha, beta, kappa, eps):
    """(d tau/dt*, d theta/dt*) of the MA equations (Article 6 Eqs. 30), tau = T/T_wn."""
    d = get_dims(dims)
    g = _gen()
    args = (tau, theta, alpha, beta, kappa, eps)
    return (np.asarray(getattr(g, f"split_rhs_tau_{d.name}")(*args), dtype=float),
            np.asarray(getattr(g, f"split_rhs_theta_{d.name}")(*args), dtype=float))


def splitting_evolve(dims: str, t, *, T0, theta0, alpha, beta, kappa, eps):
    """Integrate the MA equations from T(0)/T_wn = T0, theta(0) = theta0; t* = nu_wn t.

    Returns {"t", "T", "theta"} at the requested times (scipy's LSODA, rtol 1e-10).
    """
    from scipy.integrate import solve_ivp

    p = {k: check_param(k, v) for k, v in (("alpha", alpha), ("beta", beta), ("kappa", kappa),
                                           ("eps", eps), ("T", T0), ("theta", theta0))}
    t = np.asarray(t, dtype=float)

    def f(_, y):
        return [float(v) for v in splitting_rhs(dims, y[0], y[1], alpha=p["alpha"],
                                                beta=p["beta"], kappa=p["kappa"], eps=p["eps"])]
    sol = solve_ivp(f, (0.0, float(t.max())), [p["T"], p["theta"]], t_eval=t, method="LSODA",
                    rtol=1e-10, atol=1e-12)
    return {"t": sol.t, "T": sol.y[0], "theta": sol.y[1]}


def _fixed_point_modes(dims, th_st, tau_st, args):
    """Jacobian eigen-decomposition of the MA equations at the steady state (central diffs)."""
    def f(y):
        return np.array([float(v) for v in splitting_rhs(dims, y[0], y[1], **args)])
    y0 = np.array([tau_st, th_st])
    jac = np.empty((2, 2))
    for j in range(2):
        h = np.zeros(2)
        h[j] = 1e-6 * y0[j]
        jac[:, j] = (f(y0 + h) - f(y0 - h)) / (2 * h[j])
    return np.linalg.eig(jac)


def overshoots(dims: str, *, T0, theta0, alpha, beta, kappa, eps) -> bool:
    """Whether T(t) crosses T_st at a finite time (MA), from T(0) = T0 T_st and theta0.

    * If the steady state is a focus (complex eigenvalues of the Jacobian), every trajectory
      winds around it: True.
    * Otherwise (a node) the trajectory is integrated, with an event on a sign change of
      T - T_st, until its deviation has decayed by e^-14 on the slow rate; the rest of the
      approach is the linear one, delta(t) = c_s v_s e^(lambda_s t) + c_f v_f e^(lambda_f t),
      which ends on the side of c_s v_s: opposite to the start means a crossing.
    """
    from scipy.integrate import solve_ivp

    th_st, tau_st, _ = _split(dims, alpha, beta, kappa, eps, "raise")
    th_st, tau_st = float(th_st), float(tau_st)
    args = {"alpha": alpha, "beta": beta, "kappa": kappa, "eps": eps}
    lam, vec = _fixed_point_modes(dims, th_st, tau_st, args)
    if np.any(np.abs(lam.imag) > 1e-12 * np.abs(lam.real)):
        return True
    lam, vec = lam.real, vec.real
    y0 = [T0 * tau_st, theta0]
    side = np.sign(y0[0] - tau_st)

    def f(_, y):
        return [float(v) for v in splitting_rhs(dims, y[0], y[1], **args)]

    def cross(_, y):
        return side * (y[0] - tau_st) + 1e-9 * tau_st
    cross.terminal = True
    slow = int(np.argmin(np.abs(lam)))
    sol = solve_ivp(f, (0.0, 14.0 / abs(lam[slow])), y0, events=cross, method="LSODA",
                    rtol=1e-10, atol=1e-13)
    if len(sol.t_events[0]):
        return True
    coef = np.linalg.solve(vec, sol.y[:, -1] - [tau_st, th_st])
    return bool(np.sign(coef[slow] * vec[0, slow]) == -side)


def eps_cr(dims: str, *, driving: str = "splitting", T0=None, theta0=None, alpha=None,
           beta=None, kappa=None, errors: str = "nan"):
    """Critical eps: for eps > eps_cr, T overshoots T_st (Article 6, Fig. 7), MA.

    ``T0`` = T(0)/T_st(eps) and ``theta0`` = theta(0). Found by bisection on eps in [0, 1]
    (tolerance 1e-5) of :func:`overshoots`. Documented values: 0 when T overshoots already at
    eps = 0, inf when it does not overshoot for any eps in [0, 1]. T0 = 1 raises (T starts at
    T_st; overshoot is not defined). Scalar loop over broadcast arrays (~0.1-1 s per point).
    """
    _check_errors(errors)
    _need(driving, ("splitting",), "eps_cr")
    p = _required("eps_cr", T0=T0, theta0=theta0, alpha=alpha, beta=beta, kappa=kappa)
    if np.any(np.asarray(p["T0"]) == 1.0):
        raise ValueError("T0=1.0 starts at T_st, where overshoot is not defined; allowed: "
                         "T0 in (0, 1) or (1, inf) (T0 = T(0)/T_st)")
    if np.any(np.asarray(p["beta"]) == -1.0):
        raise ValueError("beta=-1.0 (smooth) has no steady theta; allowed: beta in (-1, 1]")
    arrs = np.broadcast_arrays(p["T0"], p["theta0"], p["alpha"], p["beta"], p["kappa"])
    out = np.empty(arrs[0].shape)
    for idx in np.ndindex(out.shape):
        r0, th0, a, b, k = (float(x[idx]) for x in arrs)
        kw = {"T0": r0, "theta0": th0, "alpha": a, "beta": b, "kappa": k}
        if overshoots(dims, eps=0.0, **kw):
            out[idx] = 0.0
        elif not overshoots(dims, eps=1.0, **kw):
            out[idx] = np.inf
        else:
            lo, hi = 0.0, 1.0
            while hi - lo > 1e-5:
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if overshoots(dims, eps=mid, **kw) else (mid, hi)
            out[idx] = 0.5 * (lo + hi)
    return finish(out)


def thermal_distance(dims: str, *, T):
    """Thermal distance D(T/T_st) = ((d_t+d_r)/2) (r - 1 - ln r), r = T/T_st (Article 6 Eq. 32).

    The Kullback-Leibler divergence of the Maxwellian at T from the one at T_st over the
    d_t + d_r degrees of freedom (:func:`kinetics_sym.derive.entropy.thermal_distance`):
    positive, convex, zero only at r = 1.

    >>> thermal_distance("HD", T=1.0)
    0.0
    """
    d = get_dims(dims)
    r = check_param("T", T)
    return finish(getattr(_gen(), f"thermal_distance_{d.name}")(r))


# --------------------------------------------------------------------------- drag
def _drag_coeffs(d, scheme, x, a, x0, g):
    gen = _gen()
    out = {}
    for f in ("tau",) + _CUMS[scheme]:
        for c in ("0",) + _CUMS[scheme]:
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
    _check_errors(errors)
    if approx not in _DRAG_APPROX:
        raise ValueError(f"approx={approx!r} is not allowed for driving=drag; allowed values: "
                         f"{', '.join(_DRAG_APPROX)}")
    d = get_dims(dims).name
    p = _required("drag steady state", alpha=alpha, xi0=xi0, gamma=gamma)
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
        out[key] = _nan_points(out[key], bad, f"no steady root of the {approx} tau balance in "
                               "(0, 1]", errors)
        out[key] = finish(np.reshape(out[key], shape))
    return out


def a2_st(dims: str, *, driving: str = "drag", approx: str = "sonine", alpha=None, xi0=None,
          gamma=None, errors: str = "nan"):
    """Steady excess kurtosis a2 under Langevin drag (Sonine; positive for gamma > gamma_c
    = 1/(3(d_t+2)) near alpha = 1, Article 4)."""
    _need(driving, ("drag",), "a2_st")
    return drag_state(dims, approx=approx, alpha=alpha, xi0=xi0, gamma=gamma,
                      errors=errors)["a2"]


def a3_st(dims: str, *, driving: str = "drag", approx: str = "sonine_a3", alpha=None,
          xi0=None, gamma=None, errors: str = "nan"):
    """Steady sixth cumulant a3 under Langevin drag (extended Sonine scheme)."""
    _need(driving, ("drag",), "a3_st")
    return drag_state(dims, approx=approx, alpha=alpha, xi0=xi0, gamma=gamma,
                      errors=errors)["a3"]


def drag_rhs(dims: str, state, *, approx: str, alpha, xi0, gamma):
    """Right-hand sides in t* = nu_b t of the linearised drag equations at ``state``.

    ``state`` = (tau, a2[, a3]) with tau = T/T_b (MA: (tau,)); returns an array of the same
    length (generated affine coefficients at x = tau^(1/2)).
    """
    d = get_dims(dims).name
    if approx not in _DRAG_APPROX:
        raise ValueError(f"approx={approx!r} is not allowed for driving=drag; allowed values: "
                         f"{', '.join(_DRAG_APPROX)}")
    scheme = "sonine" if approx == "ma" else approx
    x = np.sqrt(state[0])
    c = _drag_coeffs(d, scheme, x, alpha, xi0, gamma)
    cums = dict(zip(_CUMS[approx], state[1:]))
    return np.array([c[f"{f}_0"] + sum(c[f"{f}_{k}"] * v for k, v in cums.items())
                     for f in ("tau",) + _CUMS[approx]], dtype=float)


def drag_evolve(dims: str, t, *, approx: str = "sonine", T0, a20=0.0, a30=0.0, alpha, xi0,
                gamma):
    """Integrate the drag equations from T(0)/T_b = T0, a2(0), a3(0) (LSODA, rtol 1e-10).

    Returns {"t", "T", "a2"[, "a3"]}; t* = nu_b t.
    """
    from scipy.integrate import solve_ivp

    p = _required("drag_evolve", T=T0, alpha=alpha, xi0=xi0, gamma=gamma)
    y0 = [p["T"]] + [float(v) for v in (a20, a30)[:len(_CUMS[approx])]]
    t = np.asarray(t, dtype=float)
    sol = solve_ivp(lambda _, y: drag_rhs(dims, y, approx=approx, alpha=p["alpha"],
                                          xi0=p["xi0"], gamma=p["gamma"]),
                    (0.0, float(t.max())), y0, t_eval=t, method="LSODA", rtol=1e-10, atol=1e-12)
    out = {"t": sol.t, "T": sol.y[0]}
    out.update({k: sol.y[i + 1] for i, k in enumerate(_CUMS[approx])})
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


# --------------------------------------------------------------------------- registry
_ALL = ("driving", "alpha", "beta", "kappa", "eps", "xi0", "gamma", "errors")


def _registered(name, approx, func, optional=_ALL):
    def entry(dims, **params):
        return func(dims, approx=approx, **params) if "approx" in func.__code__.co_varnames \
            else func(dims, **params)
    register_quantity(name, params=(), optional=optional, approx=approx,
                      summary=(func.__doc__ or "").split("\n")[0])(entry)


for _approx in _DRAG_APPROX:
    _registered("T_st", _approx, T_st)
_registered("theta_st", "ma", theta_st)
for _approx in ("sonine", "sonine_a3"):
    _registered("a2_st", _approx, a2_st, ("driving", "alpha", "xi0", "gamma", "errors"))
_registered("a3_st", "sonine_a3", a3_st, ("driving", "alpha", "xi0", "gamma", "errors"))
_registered("eps_cr", "ma", eps_cr, ("driving", "T0", "theta0", "alpha", "beta", "kappa",
                                     "errors"))
_registered("thermal_distance", "ma", thermal_distance, ("T",))
