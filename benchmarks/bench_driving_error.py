"""Splitting error of driven DSMC scenes against the driving step ``run.dt_drive`` (a study).

Run ``OPENBLAS_NUM_THREADS=1 python benchmarks/bench_driving_error.py [--quick] [--out DIR]``.
For each system, steady T_st, theta_st and cumulants are measured at several dt_drive (4
replicas each, errors are replica SEMs), fitted by weighted least squares to m0 + c2 h^2 (the
Strang splitting is second order) and to m0 + c1 h + c2 h^2 (to show c1 = 0 within errors), and
the bias at the default step is reported relative to the extrapolated m0. Prints Markdown tables
for ``docs/dsmc.md`` and writes the raw numbers to ``DIR/driving_error.json``.

Systems (uniform disks, kappa = 1/2, unless smooth):

* ``splitting``: rough HD alpha = 0.8, beta = 0, eps = 0.5 (docs/scenes/splitting.toml);
* ``langevin``: smooth HD alpha = 0.6, linear drag xi0 = 0.445 (docs/scenes/langevin_linear.toml);
* ``quadratic``: smooth HD alpha = 0.8, xi0 = 1, gamma = 0.1 with one integrator sub-step per
  driving step, so that the first-order bias of the drag integrator shows.
"""
from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path

import numpy as np

from kinetics_sym.dsmc import driving as driving_mod
from kinetics_sym.dsmc import parse_scene, run_scene

__all__ = ["SYSTEMS", "fit_step", "main", "measure"]

SYSTEMS = {
    "splitting": ({"alpha": 0.8, "beta": 0.0}, {"type": "splitting", "T_wn": 1.0, "eps": 0.5},
                  ["T", "theta", "a20", "a02", "a11"]),
    "langevin": ({"alpha": 0.6, "beta": -1.0}, {"type": "langevin", "xi0": 0.445, "T_b": 1.0},
                 ["T", "a2"]),
    "quadratic": ({"alpha": 0.8, "beta": -1.0},
                  {"type": "langevin", "xi0": 1.0, "gamma": 0.1, "T_b": 1.0}, ["T", "a2"]),
}


def measure(system: str, dt: float | None, out: Path, n: int, time: float, replicas: int,
            seed: int = 11) -> dict:
    """Steady averages {obs: {mean, sem}} of one system at driving step ``dt`` (None: default)."""
    coll, drv, rec = SYSTEMS[system]
    run = {"N": n, "time": time, "seed": seed, "replicas": replicas}
    if dt is not None:
        run["dt_drive"] = dt
    sc = parse_scene({"particles": {"dims": "HD", "kappa": 0.5}, "collisions": coll,
                      "driving": drv, "initial": {"type": "maxwellian", "T": 1.0},
                      "run": run, "observables": {"record": rec, "every_t": 0.5,
                                                  "steady_from_t": 15.0}})
    summ = run_scene(sc, out / f"{system}_{dt}", progress=False)
    return {k: summ["steady"][k] for k in rec} | {"violations": summ["bound_violations"]}


def fit_step(h, m, e, linear: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Weighted fit of m(h) = m0 + c2 h^2 (or m0 + c1 h + c2 h^2); (coefficients, errors)."""
    h, m, e = map(np.asarray, (h, m, e))
    cols = [np.ones_like(h)] + ([h] if linear else []) + [h * h]
    a = np.stack(cols, axis=1) / e[:, None]
    cov = np.linalg.inv(a.T @ a)
    coef = cov @ a.T @ (m / e)
    return coef, np.sqrt(np.diag(cov))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default="runs/driving_error")
    ap.add_argument("--systems", default="splitting,langevin,quadratic")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    n, time, reps = (10000, 40.0, 4) if args.quick else (20000, 75.0, 4)
    steps = [0.8, 0.4, 0.2, 0.1, 0.05]
    raw = {}
    for system in args.systems.split(","):
        if system == "quadratic":  # one integrator sub-step per driving step
            driving_mod.QUADRATIC_BIAS_TARGET = math.inf
            grid = [0.4, 0.2, 0.1, 0.05]
        else:
            driving_mod.QUADRATIC_BIAS_TARGET = 1e-3
            grid = steps
        res = {h: measure(system, h, out, n, time, reps) for h in grid}
        if system != "quadratic":
            res["default"] = measure(system, None, out, n, time, reps)
        raw[system] = {str(k): v for k, v in res.items()}
        (out / "driving_error.json").write_text(json.dumps(raw, indent=1))
        rec = SYSTEMS[system][2]
        print(f"\n### {system} (N = {n}, {reps} replicas, t <= {time:g}, window t >= 15, "
              f"load {os.getloadavg()[0]:.1f})\n")
        print("| dt_drive | " + " | ".join(rec) + " |")
        print("|---|" + "---|" * len(rec))
        for k, v in res.items():
            print(f"| {k} | " + " | ".join(f"{v[o]['mean']:.5f} ± {v[o]['sem']:.5f}"
                                           for o in rec) + " |")
        hs = [h for h in grid if h <= 0.4]
        for o in rec:
            m = [res[h][o]["mean"] for h in hs]
            e = [res[h][o]["sem"] for h in hs]
            if system == "quadratic":
                c, ce = fit_step(hs, m, e, linear=True)
                print(f"- {o}: m0 = {c[0]:.5f} ± {ce[0]:.5f}, c1 = {c[1]:+.4f} ± {ce[1]:.4f}, "
                      f"c2 = {c[2]:+.4f} ± {ce[2]:.4f}")
                continue
            c, ce = fit_step(hs, m, e)
            cl, cle = fit_step(hs, m, e, linear=True)
            d = res["default"][o]
            rel = (d["mean"] - c[0]) / c[0] if o in ("T", "theta") else d["mean"] - c[0]
            print(f"- {o}: m0 = {c[0]:.5f} ± {ce[0]:.5f}, c2 = {c[1]:+.4f} ± {ce[1]:.4f}; "
                  f"with a linear term c1 = {cl[1]:+.4f} ± {cle[1]:.4f}; default - m0 = "
                  f"{rel:+.2e}" + (" (relative)" if o in ("T", "theta") else ""))


if __name__ == "__main__":
    main()
