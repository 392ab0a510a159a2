"""The deterministic routes of the study: evaluators, ODE integrations, symbolic derivation.

Each function returns study rows (dicts, see :data:`kinetics_sym.accuracy.study.COLUMNS`)
without the reference columns, which :func:`kinetics_sym.accuracy.study.add_errors` fills in.

* **evaluators** (:func:`evaluator_rows`): ``kinetics_sym.evaluate`` with ``approx`` ``ma``,
  ``sonine`` (and ``sonine_a3`` for drag, the MA loss+gain tail for gamma_w); wall time per
  call, the median of repeated calls after a warm-up (:func:`~kinetics_sym.accuracy.single.
  time_call`). MA cumulants are 0 by construction (value 0, the time of the MA theta call).
  A Sonine value that does not exist at a point (no Sonine HCS fixed point near beta = -1, so
  no Sonine flux rates) is a row with value NaN and the evaluator's reason in ``note``.
* **ODE** (:func:`ode_rows`): the same theory integrated in time to its steady state
  (:func:`kinetics_sym.numeric.sonine.evolve` for the HCS, ``splitting_evolve`` /
  ``splitting_sonine_evolve`` and ``drag_evolve`` for driven states), from the DSMC initial
  state; the horizon doubles until the state changes by less than 1e-9 (relative) over its last
  fifth.
* **derivation** (:func:`derivation_rows`): :mod:`kinetics_sym.accuracy.derivation` in a
  subprocess, cold (an empty ``KINETICS_SYM_CACHE_DIR``) and then warm (the same, now filled,
  directory): one run per (family, dims) serves all points of that family, and its wall time is
  charged to each of them.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import time
import warnings

import numpy as np

from kinetics_sym.accuracy.single import time_call

__all__ = ["evaluator_rows", "ode_rows", "derivation_rows", "derivation_jobs", "base_row",
           "integrate_to_steady"]

#: evaluator routes: (route, approx, extra keyword arguments), per family
EVALUATORS = {
    "hcs": [("MA", "ma", {}), ("Sonine", "sonine", {})],
    "splitting": [("MA", "ma", {}), ("Sonine", "sonine", {})],
    "drag": [("MA", "ma", {}), ("Sonine", "sonine", {}), ("Sonine a3", "sonine_a3", {})],
    "flux": [("MA", "ma", {}), ("Sonine", "sonine", {})],
}
#: registry name of each study quantity
REGISTRY = {"theta": "theta_hcs", "a20": "a20_hcs", "a02": "a02_hcs", "a11": "a11_hcs",
            "a00_1": "a00_1_hcs"}
CUMULANTS = ("a20", "a02", "a11", "a00_1")
#: quantities that are 0 in the MA (a Maxwellian): HCS, splitting and drag cumulants
MA_ZERO = CUMULANTS + tuple(f"{c}_st" for c in CUMULANTS) + ("a2_st",)


def base_row(case, quantity, route, approx, value, *, sem=math.nan, wall=math.nan, repeats=1,
             note="", N=None, replicas=None) -> dict:
    """One study row before the reference columns."""
    p = case.params
    return {"case": case.key, "family": case.family, "dims": case.dims,
            "kappa": p.get("kappa", math.nan), "alpha": p.get("alpha", math.nan),
            "beta": p.get("beta", -1.0 if case.family == "drag" else math.nan),
            "eps": p.get("eps", math.nan), "xi0": p.get("xi0", math.nan),
            "gamma": p.get("gamma", math.nan), "quantity": quantity, "route": route,
            "approx": approx, "N": N, "replicas": replicas, "value": float(value),
            "value_sem": float(sem), "wall_time_s": float(wall), "timing_repeats": repeats,
            "note": note}


def _evaluate(case, quantity, approx, extra):
    from kinetics_sym.numeric import evaluate

    name = REGISTRY.get(quantity, quantity)
    kw = case.evaluator_params()
    if case.family == "drag":
        kw = {k: v for k, v in kw.items() if k in ("driving", "alpha", "xi0", "gamma")}
    return float(evaluate(name, case.dims, approx=approx, errors="raise", **kw, **extra))


def _timed(fn, budget):
    """(value, wall time, repeats, warnings): the median of repeated calls after a first one
    (:func:`time_call`) if that first call is within ``budget``; else the second call (the
    first pays the imports), or the first alone when it took over 10 s."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        t0 = time.perf_counter()
        value = fn()
        wall, n = time.perf_counter() - t0, 1
        if wall < budget:
            value, wall, n = time_call(fn, budget=budget, min_repeats=3)
        elif wall < 10.0:   # the first call also pays imports: time a second one
            t0 = time.perf_counter()
            value = fn()
            wall, n = time.perf_counter() - t0, 1
    note = "; ".join(sorted({str(w.message).split(";")[0][:160] for w in caught}))
    return value, wall, n, note


def evaluator_rows(case, budget: float = 0.3) -> tuple[list[dict], list[str]]:
    """Rows of the evaluator routes at ``case``; and notes on the routes that do not exist."""
    rows, notes = [], []
    for route, approx, extra in EVALUATORS[case.family]:
        ma_time = None
        for q in case.quantities:
            if approx == "ma" and q in MA_ZERO:
                rows.append(base_row(case, q, route, approx, 0.0, wall=ma_time or math.nan,
                                     note="0 by construction (Maxwellian)"))
                continue
            try:
                v, wall, n, note = _timed(lambda: _evaluate(case, q, approx, extra), budget)
            except (ValueError, KeyError) as exc:
                msg = str(exc).split(";")[0][:200]
                if "not allowed" in msg or isinstance(exc, KeyError):
                    notes.append(f"{case.key} {q}: no {route} evaluator ({msg})")
                    continue
                rows.append(base_row(case, q, route, approx, math.nan, note=msg))
                continue
            ma_time = wall if (approx == "ma" and q in ("theta", "T_st")) else ma_time
            rows.append(base_row(case, q, route, approx, v, wall=wall, repeats=n, note=note))
        if approx == "ma" and ma_time is not None:
            for r in rows:
                if r["route"] == route and r["note"].startswith("0 by construction"):
                    r["wall_time_s"] = ma_time
    if case.family == "hcs" and "gamma_w" in case.quantities:
        extra = {"tail_model": "loss_gain"}
        v, wall, n, note = _timed(lambda: _evaluate(case, "gamma_w", "ma", extra), budget)
        rows.append(base_row(case, "gamma_w", "MA loss+gain", "ma", v, wall=wall, repeats=n,
                             note=note))
    return rows, notes


def integrate_to_steady(step, horizon: float, tol: float = 1e-9, doublings: int = 6,
                        guard=None):
    """Integrate ``step(horizon) -> (times, states)`` with the horizon doubled until steady.

    Steady: every state component changes by less than ``tol`` (relative, floor 1e-6) over the
    last fifth of the horizon. Returns (final state, horizon); raises ValueError if not steady
    after ``doublings`` doublings, if the state leaves the finite range, or if
    ``guard(state)`` returns a message (a state outside the theory's range).
    """
    for _ in range(doublings + 1):
        t, y = step(horizon)
        y = np.atleast_2d(y)
        if not np.isfinite(y[:, -1]).all():
            raise ValueError(f"the integration diverged before t={horizon:g}")
        msg = guard(y[:, -1]) if guard is not None else None
        if msg:
            raise ValueError(f"{msg} at t={horizon:g}")
        k = int(np.searchsorted(t, 0.8 * t[-1]))
        change = np.abs(y[:, -1] - y[:, k]) / np.maximum(np.abs(y[:, -1]), 1e-6)
        if (change < tol).all():
            return y[:, -1], horizon
        horizon *= 2.0
    raise ValueError(f"no steady state within t={horizon / 2:g} (relative change "
                     f"{change.max():.2g} over the last fifth)")


#: |cumulant| at which the HCS Sonine integration stops: far outside the truncation's range
#: (its breakdown limit is |a| ~ 1, kinetics_sym.numeric.sonine.BREAKDOWN_LIMIT); near beta = -1
#: the ODEs otherwise settle, slowly, on a state with a02 ~ 2e3-3e3 (no physical fixed point)
GUARD_CUMULANT = 20.0


def _ode_hcs(case, approx):
    from kinetics_sym.numeric import evaluate
    from kinetics_sym.numeric.sonine import cumulant_names, evolve

    p = case.params
    th0 = float(evaluate("theta_hcs", case.dims, approx="ma", alpha=p["alpha"],
                         beta=p["beta"], kappa=p["kappa"]))
    names = ("theta",) + (cumulant_names(case.dims) if approx == "sonine" else ())

    def step(s_max):
        out = evolve(case.dims, alpha=p["alpha"], beta=p["beta"], kappa=p["kappa"],
                     theta0=th0, s_max=s_max, approx=approx, n_points=201)
        return out["s"], np.array([out[n] for n in names])

    def guard(y):   # the cumulants of a first-order Sonine truncation are small
        big = np.abs(y[1:]) > GUARD_CUMULANT
        if big.any():
            i = int(np.argmax(np.abs(y[1:])))
            return (f"no Sonine steady state: {names[1 + i]}={y[1 + i]:.3g} left the "
                    f"truncation's range (|a| > {GUARD_CUMULANT:g})")
        return None

    y, _ = integrate_to_steady(step, 40.0 / (1.0 + p["beta"]), doublings=2, guard=guard)
    return dict(zip(names, y))


def _ode_splitting(case, approx):
    """MA (``splitting_evolve``: T, theta) or Sonine (``splitting_sonine_evolve``: T, theta and
    the cumulants, from a Maxwellian) from the DSMC start T = T_wn, theta = 1."""
    from kinetics_sym.numeric.driven import splitting_evolve, splitting_sonine_evolve
    from kinetics_sym.numeric.splitting_sonine import cumulants

    p = case.params
    evolve = splitting_sonine_evolve if approx == "sonine" else splitting_evolve
    names = ("T", "theta") + (cumulants(case.dims) if approx == "sonine" else ())

    def step(t_max):
        out = evolve(case.dims, np.linspace(0, t_max, 201), T0=1.0, theta0=1.0,
                     alpha=p["alpha"], beta=p["beta"], kappa=p["kappa"], eps=p["eps"])
        return out["t"], np.array([out[n] for n in names])

    y, _ = integrate_to_steady(step, 40.0)
    return {f"{n}_st": v for n, v in zip(names, y)}


def _ode_drag(case, approx):
    from kinetics_sym.numeric.driven import drag_evolve

    p = case.params

    def step(t_max):
        out = drag_evolve(case.dims, np.linspace(0, t_max, 201), approx=approx, T0=0.5,
                          alpha=p["alpha"], xi0=p["xi0"], gamma=p["gamma"])
        return out["t"], np.array([out["T"]] + ([out["a2"]] if "a2" in out else []))

    y, _ = integrate_to_steady(step, 30.0)
    return {"T_st": y[0], "a2_st": y[1] if len(y) > 1 else 0.0}


ODES = {"hcs": (_ode_hcs, [("ODE MA", "ma"), ("ODE Sonine", "sonine")]),
        "splitting": (_ode_splitting, [("ODE MA", "ma"), ("ODE Sonine", "sonine")]),
        "drag": (_ode_drag, [("ODE MA", "ma"), ("ODE Sonine", "sonine")])}


def ode_rows(case, budget: float = 0.3) -> list[dict]:
    """Rows of the ODE routes at ``case`` (one timed integration serves all its quantities)."""
    if case.family not in ODES:
        return []
    func, routes = ODES[case.family]
    rows = []
    for route, approx in routes:
        try:
            state, wall, n, note = _timed(lambda: func(case, approx), budget)
        except ValueError as exc:
            rows += [base_row(case, q, route, approx, math.nan, note=str(exc)[:200])
                     for q in case.quantities if not q.startswith("gamma")]
            continue
        for q in case.quantities:
            if q in state:
                rows.append(base_row(case, q, route, approx, state[q], wall=wall, repeats=n,
                                     note=note))
    return rows


# --------------------------------------------------------------------------- derivation
#: (derivation family, study family, {derived value: (quantity, approx, route)})
DERIVATIONS = [
    ("hcs_ma", "hcs", {"theta": ("theta", "ma", "MA")}),
    ("hcs_sonine", "hcs", {q: (q, "sonine", "Sonine") for q in ("theta",) + CUMULANTS}),
    ("splitting", "splitting", {"T_st": ("T_st", "ma", "MA"),
                                "theta_st": ("theta_st", "ma", "MA")}),
    ("drag", "drag", {"T_st_ma": ("T_st", "ma", "MA"), "T_st": ("T_st", "sonine", "Sonine"),
                      "a2_st": ("a2_st", "sonine", "Sonine")}),
]


def derivation_jobs(cases, families=None) -> list[tuple]:
    """(derivation family, dims, [cases]) of every subprocess the study runs."""
    jobs = []
    for fam, study_fam, _ in DERIVATIONS:
        if families is not None and fam not in families:
            continue
        for dims in ("HD", "HS"):
            sel = [c for c in cases if c.family == study_fam and c.dims == dims]
            if sel:
                jobs.append((fam, dims, sel))
    return jobs


def run_derivation(fam: str, dims: str, cases, cache_dir, timeout: float = 1200.0) -> dict:
    """One derivation subprocess; {"values", "derive_s", "eval_s", "wall_s"} or {"error"}."""
    env = dict(os.environ, KINETICS_SYM_CACHE_DIR=str(cache_dir), KINETICS_SYM_QUIET="1")
    points = json.dumps([c.params for c in cases])
    cmd = [sys.executable, "-m", "kinetics_sym.accuracy.derivation", fam, dims, points]
    t0 = time.perf_counter()
    try:
        res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"error": f"not finished within {timeout:g} s", "wall_s": timeout}
    wall = time.perf_counter() - t0
    if res.returncode != 0:
        tail = (res.stderr.strip().splitlines() or ["?"])[-1]
        return {"error": f"exit status {res.returncode}: {tail}", "wall_s": wall}
    out = json.loads(res.stdout.strip().splitlines()[-1])
    out["wall_s"] = wall
    return out


def derivation_rows(job, result: dict, temperature: str) -> list[dict]:
    """Rows of one derivation run (``temperature`` "cold" or "warm")."""
    fam, _, cases = job
    mapping = next(m for f, _, m in DERIVATIONS if f == fam)
    rows = []
    for i, case in enumerate(cases):
        vals = result["values"][i] if "values" in result else {}
        for key, (q, approx, base) in mapping.items():
            if q not in case.quantities:
                continue
            note = (result.get("error") or
                    f"derive {result['derive_s']:.3g} s + SymPy evaluation "
                    f"{result['eval_s']:.3g} s for {len(cases)} point(s), in a subprocess")
            rows.append(base_row(case, q, f"derivation {base} {temperature}", approx,
                                 vals.get(key, math.nan), wall=result["wall_s"], note=note))
    return rows
