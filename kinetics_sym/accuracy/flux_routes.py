"""The DSMC routes of the flux relaxation rates: the reference's measurement at smaller N.

The reference (``tables/flux_rates_dsmc.csv``) is the measurement of
:func:`kinetics_sym.studies.flux_rates.measure_point` (docs/transport.md "DSMC check of the
relaxation rates"): an HCS prepared by free cooling, three exactly perturbed starts (shear,
heat_t, heat_r) of every replica's state at two amplitudes, the decay laws fitted over
tau <= 1 and extrapolated to zero amplitude; N = 5e4 (1e5 at Pidduck's point) x 8 replicas x 2
repeats. A route here is the same measurement with N particles, R replicas and one repeat,
at the points and sizes of :data:`kinetics_sym.accuracy.cases.FLUX_DSMC` (quick:
``QUICK_FLUX_DSMC``), with another seed than the reference (2027, the study's sweep seed,
against 7), so that the route and the reference are independent.

Every run is kept in ``OUT/dsmc_flux/<case>_N<N>x<R>/`` (a rerun continues from the finished
runs, ``run_once``) and the fitted result with its wall time in ``.../result.json``: the wall
time is that of the whole measurement (preparation and the six perturbed runs, replicas in one
process), charged to each of the five rates, as for the other DSMC routes.
"""
from __future__ import annotations

import json
import math
import time
from pathlib import Path

from kinetics_sym.accuracy.routes import base_row

__all__ = ["SEED", "flux_settings", "flux_dsmc_rows"]

#: seed of the route runs (the reference used 7)
SEED = 2027


def flux_settings(case, N: int, replicas: int, quick: bool = False) -> dict:
    """Measurement settings of one route run at ``case``: those of the reference
    (``derivations/validate_flux_rates.py``: s_prep = 8, 24 near beta = -1, none at Pidduck's
    point; amplitudes 0.2 and 0.4; tau_window 1), with N x replicas, one repeat, :data:`SEED`;
    quick: s_prep = 2 (seconds, not minutes; its HCS carries part of the transient)."""
    from kinetics_sym.studies.flux_rates import DEFAULTS

    a, b = case.params["alpha"], case.params["beta"]
    s_prep = 0.0 if (a, b) == (1.0, 1.0) else (2.0 if quick else (24.0 if b < -0.5 else 8.0))
    return dict(DEFAULTS, N=int(N), replicas=int(replicas), repeats=1, amplitudes=[0.2, 0.4],
                s_prep=s_prep, seed=SEED)


def _theta_start(case) -> float | None:
    """The start theta of the reference: the stored DSMC theta_HCS where the HCS validation
    table has the point, 1 at Pidduck's point, else None (the MA theta_HCS)."""
    from kinetics_sym.accuracy.cases import Case
    from kinetics_sym.accuracy.reference import hcs_reference

    p = case.params
    if (p["alpha"], p["beta"]) == (1.0, 1.0):
        return 1.0
    ref = hcs_reference(Case("hcs", case.dims, dict(p), ("theta",)))
    return ref["theta"][0] if "theta" in ref else None


def _measure(case, N: int, replicas: int, work: Path, quick: bool) -> dict:
    """{"rates": {q: (mean, sem)}, "wall_s", "settings"}: stored in ``work/result.json``."""
    from kinetics_sym.studies.flux_rates import RATE_NAMES, measure_point, summarise

    result = work / "result.json"
    st = flux_settings(case, N, replicas, quick)
    if result.exists():
        rec = json.loads(result.read_text())
        if rec.get("settings") == st:
            return rec
    p = case.params
    t0 = time.perf_counter()
    raw = measure_point(case.dims, p["alpha"], p["beta"], p["kappa"], work, st,
                        theta0=_theta_start(case), workers=1)
    wall = time.perf_counter() - t0
    s = summarise(raw)
    rec = {"settings": st, "wall_s": wall, "rates": {q: list(s[q]) for q in RATE_NAMES}}
    result.write_text(json.dumps(rec, indent=1) + "\n")
    return rec


def flux_dsmc_rows(cases, out, quick: bool = False) -> tuple[list[dict], list[str]]:
    """Rows of the flux DSMC routes at ``cases`` (only those listed in FLUX_DSMC), and notes.

    A failed measurement gives NaN rows with its error in ``note``.
    """
    from kinetics_sym.accuracy.cases import FLUX_DSMC, QUICK_FLUX_DSMC

    plan = QUICK_FLUX_DSMC if quick else FLUX_DSMC
    rows, notes = [], []
    for case in cases:
        if case.family != "flux":
            continue
        for N, R in plan.get(case.key, []):
            route = f"DSMC N=1e{len(str(N)) - 1} x{R}"
            work = Path(out) / "dsmc_flux" / f"{case.key}_N{N}x{R}"
            work.mkdir(parents=True, exist_ok=True)
            try:
                rec = _measure(case, N, R, work, quick)
            except (ValueError, OSError, RuntimeError) as exc:
                notes.append(f"{case.key} {route}: failed: {exc}")
                rec = {"rates": {}, "wall_s": math.nan, "error": str(exc)[:200]}
            st = rec.get("settings", {})
            note = (f"s_prep={st.get('s_prep', math.nan):g}, 3 starts x 2 amplitudes x 1 repeat,"
                    f" tau <= 1, eps -> 0" if "error" not in rec else f"failed: {rec['error']}")
            for q in case.quantities:
                mean, sem = rec["rates"].get(q, (math.nan, math.nan))
                rows.append(base_row(case, q, route, "dsmc", mean, sem=sem, wall=rec["wall_s"],
                                     note=note, N=N, replicas=R))
    return rows, notes
