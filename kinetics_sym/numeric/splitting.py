"""Splitting thermostat (Article 6), MA: steady state, transients, overshoot and eps_cr.

Thin wrappers over ``kinetics_sym/generated/driven_ma.py`` (derivation:
:mod:`kinetics_sym.derive.splitting`); temperatures in units of T_wn, time t* = nu_wn t.
Hard inputs and the overshoot criterion: docs/driven.md.

>>> theta_st("HD", alpha=0.8, beta=0.0, kappa=0.5, eps=0.0)
0.25
"""
from __future__ import annotations

import numpy as np

from kinetics_sym.model import check_param, get_dims
from kinetics_sym.numeric.registry import finish
from kinetics_sym.numeric.thermostat import (
    check_errors,
    driven_module,
    nan_points,
    need_driving,
    required,
)

__all__ = ["theta_st", "splitting_T_st", "splitting_rhs", "splitting_evolve", "overshoots",
           "eps_cr", "thermal_distance", "mpemba_splitting"]


def splitting_state(dims, alpha, beta, kappa, eps, errors):
    d = get_dims(dims)
    a, b, k, e = np.broadcast_arrays(alpha, beta, kappa, eps)
    g = driven_module()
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
    check_errors(errors)
    need_driving(driving, ("splitting",), "theta_st")
    p = required("theta_st", alpha=alpha, beta=beta, kappa=kappa, eps=eps)
    th, _, smooth = splitting_state(dims, p["alpha"], p["beta"], p["kappa"], p["eps"], errors)
    th = nan_points(th, smooth, "beta=-1 (smooth): rotations decouple, theta has no steady "
                     "value; allowed: beta in (-1, 1]", errors)
    return finish(th)


def splitting_rhs(dims: str, tau, theta, *, alpha, beta, kappa, eps):
    """(d tau/dt*, d theta/dt*) of the MA equations (Article 6 Eqs. 30), tau = T/T_wn."""
    d = get_dims(dims)
    g = driven_module()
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

    th_st, tau_st, _ = splitting_state(dims, alpha, beta, kappa, eps, "raise")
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
    check_errors(errors)
    need_driving(driving, ("splitting",), "eps_cr")
    p = required("eps_cr", T0=T0, theta0=theta0, alpha=alpha, beta=beta, kappa=kappa)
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
    return finish(getattr(driven_module(), f"thermal_distance_{d.name}")(r))




def splitting_T_st(dims: str, *, alpha, beta, kappa, eps):
    """T_st/T_wn of the splitting thermostat, MA (Article 6 Eqs. 26); see :func:`T_st`."""
    p = required("T_st", alpha=alpha, beta=beta, kappa=kappa, eps=eps)
    return finish(splitting_state(dims, p["alpha"], p["beta"], p["kappa"], p["eps"], "nan")[1])


def _crossings(t, diff, floor):
    s = np.sign(np.where(np.abs(diff) <= floor, 0.0, diff))
    s = s[s != 0]
    ts = t[np.abs(diff) > floor]
    idx = np.nonzero(np.diff(s))[0]
    return [float(0.5 * (ts[i] + ts[i + 1])) for i in idx]


def mpemba_splitting(dims: str, t, *, A, B, eps, alpha, beta, kappa) -> dict:
    """Mpemba prediction (MA) for two samples relaxing under the same splitting thermostat.

    ``A`` and ``B`` are (T(0)/T_wn, theta(0)), A initially further from T_st. Following
    Article 6 (Table phenom_ME of the thesis), the effect is read off the thermal distances
    D(T/T_st) (:func:`thermal_distance`): an odd number of crossings of D_A and D_B is a
    Mpemba effect; it is ``"standard"`` when T_A and T_B also cross an odd number of times and
    ``"overshoot"`` when they do not (B overshoots T_st). Crossings are located on the time
    grid ``t`` (differences below 1e-9 are ignored).

    Returns {"event": "standard" | "overshoot" | "none", "t_T": [...], "t_D": [...]} with the
    crossing times of the T curves and of the D curves (t* = nu_wn t).
    """
    t = np.asarray(t, dtype=float)
    tst = float(splitting_T_st(dims, alpha=alpha, beta=beta, kappa=kappa, eps=eps))
    kw = {"alpha": alpha, "beta": beta, "kappa": kappa, "eps": eps}
    ra = splitting_evolve(dims, t, T0=A[0], theta0=A[1], **kw)
    rb = splitting_evolve(dims, t, T0=B[0], theta0=B[1], **kw)
    t_T = _crossings(t, ra["T"] - rb["T"], 1e-9 * tst)
    da = thermal_distance(dims, T=ra["T"] / tst)
    db = thermal_distance(dims, T=rb["T"] / tst)
    t_D = _crossings(t, da - db, 1e-12)
    event = "none" if len(t_D) % 2 == 0 else ("standard" if len(t_T) % 2 else "overshoot")
    return {"event": event, "t_T": t_T, "t_D": t_D}
