"""The accuracy/cost study: every route to every homogeneous quantity, at the fixed points.

``kinetics-sym accuracy --study [--quick]`` calls :func:`run_study`. It

1. times the evaluators and the ODE integrations (:mod:`.routes`) at each case of
   :func:`kinetics_sym.accuracy.cases.cases`;
2. runs the symbolic derivations cold and warm in subprocesses (a background thread, while
   3. runs);
3. runs the DSMC routes and the driven-state reference runs through the sweep runner
   (:mod:`.dsmc_routes`; local processes or Dask; resumable in ``out``);
4. compares every value with the DSMC reference (:mod:`.reference`): ``abs_err = |value -
   ref|``, ``rel_err = abs_err/|ref|``, ``err_sem = sqrt(value_sem^2 + ref_sem^2)`` (a
   deterministic route has value_sem = 0, so its err_sem is the reference SEM), ``z = (value -
   ref)/err_sem``; an error below about 2 err_sem is not resolved. ``vs_evaluator`` cross-checks
   the ODE and derivation rows against the evaluator of the same theory;
5. writes the table (:data:`COLUMNS`) and the figure (:func:`.pareto.plot_accuracy_cost`).

``families`` runs some families only (``--family splitting,flux``): their rows are merged into
the existing table (:mod:`.merge`: by (case, quantity, route); every other row is kept byte for
byte) and the figure is drawn from the merged table. The driven-state references then come from
the table's own reference rows unless the DSMC routes run them again.
"""
from __future__ import annotations

import json
import math
import shutil
import threading
from pathlib import Path

import numpy as np

from kinetics_sym.accuracy import reference as refs
from kinetics_sym.accuracy.cases import QUICK_FLUX, Case, cases as study_cases, check_families
from kinetics_sym.accuracy.routes import (
    derivation_jobs,
    derivation_rows,
    evaluator_rows,
    ode_rows,
    run_derivation,
)

__all__ = ["COLUMNS", "ROUTE_GROUPS", "add_errors", "run_study", "flux_cases"]

#: columns of tables/accuracy_cost.csv, in order (docs/accuracy.md explains each)
COLUMNS = ["case", "family", "dims", "kappa", "alpha", "beta", "eps", "xi0", "gamma",
           "quantity", "route", "approx", "N", "replicas", "value", "value_sem", "ref",
           "ref_sem", "ref_source", "abs_err", "rel_err", "err_sem", "z", "vs_evaluator",
           "wall_time_s", "timing_repeats", "note"]
#: the route groups that ``routes=`` selects
ROUTE_GROUPS = ("evaluator", "ode", "derivation", "dsmc")


def flux_cases(path=None, quick: bool = False) -> list[Case]:
    """Cases of the flux relaxation rates: one per point of the DSMC table, if it exists
    (``quick``: the point :data:`~kinetics_sym.accuracy.cases.QUICK_FLUX` only)."""
    out = []
    for r in refs.flux_reference(path):
        if quick and (r["dims"], r["alpha"], r["beta"]) != QUICK_FLUX:
            continue
        out.append(Case("flux", r["dims"], {"alpha": r["alpha"], "beta": r["beta"],
                                            "kappa": r["kappa"]}, tuple(r["quantities"])))
    return out


def _reference_map(cases, dsmc_rows, stored_path, own_table: bool = False,
                   from_stored: set | None = None) -> dict:
    """{(case key, quantity): (ref, ref_sem, source)} for every case.

    ``stored_path``: the table whose reference rows give the driven-state references (the
    quantities the study's own reference runs measure: T_st, theta_st, a2_st) that this run
    does not measure again. ``own_table``: that is the table being merged into, so their source
    is kept as it stands there ("this study ..."), not renamed to the table's file.
    ``from_stored``: a set that receives the keys taken from ``stored_path``.
    """
    from kinetics_sym.accuracy.dsmc_routes import OBSERVABLE

    out = {}
    for c in cases:
        if c.family == "hcs":
            out.update({(c.key, q): v for q, v in refs.hcs_reference(c).items()})
        if c.family == "splitting":
            out.update({(c.key, q): v for q, v in refs.splitting_reference(c).items()})
    for r in refs.flux_reference():
        for c in cases:
            if c.family == "flux" and (c.dims, c.params["alpha"], c.params["beta"]) == \
                    (r["dims"], r["alpha"], r["beta"]):
                for q, (v, s) in r["quantities"].items():
                    out[(c.key, q)] = (v, s, r["source"])
    fresh = {(r["case"], r["quantity"]): (r["value"], r["value_sem"],
                                          f"this study (DSMC N={r['N']:.0e} x {r['replicas']})")
             for r in dsmc_rows if r["route"] == "reference" and math.isfinite(r["value"])}
    stored = refs.stored_references(stored_path)
    for c in cases:
        if c.family in ("splitting", "drag"):
            for q in (q for q in c.quantities if q in OBSERVABLE[c.family]):
                if (c.key, q) in fresh:
                    out[(c.key, q)] = fresh[(c.key, q)]
                elif (c.key, q) in stored:
                    v, s, src = stored[(c.key, q)]
                    out[(c.key, q)] = (v, s, src if own_table else
                                       src.replace("this study", refs.STUDY_TABLE.name))
                    if from_stored is not None:
                        from_stored.add((c.key, q))
    return out


def add_errors(rows: list[dict], ref_map: dict):
    """The study table: rows with the reference, errors, z and cross-check columns.

    ``err_sem`` uses the reference SEM (and the route's own SEM for DSMC rows); rows without a
    reference keep NaN errors. Returns a DataFrame with :data:`COLUMNS`.
    """
    import pandas as pd

    evaluator = {(r["case"], r["quantity"], r["approx"]): r["value"] for r in rows
                 if r["route"] in ("MA", "Sonine", "Sonine a3")}
    out = []
    for r in rows:
        r = dict(r)
        ref, ref_sem, src = ref_map.get((r["case"], r["quantity"]), (math.nan, math.nan, ""))
        if r["route"] == "reference":
            r.update(ref=r["value"], ref_sem=r["value_sem"], ref_source=src, abs_err=math.nan,
                     rel_err=math.nan, err_sem=math.nan, z=math.nan, vs_evaluator=math.nan)
            out.append(r)
            continue
        own = r["value_sem"] if math.isfinite(r["value_sem"]) else 0.0
        err_sem = math.hypot(own, ref_sem) if math.isfinite(ref_sem) else math.nan
        diff = r["value"] - ref
        r.update(ref=ref, ref_sem=ref_sem, ref_source=src, abs_err=abs(diff),
                 rel_err=abs(diff) / abs(ref) if ref else math.nan, err_sem=err_sem,
                 z=diff / err_sem if err_sem else math.nan)
        ev = evaluator.get((r["case"], r["quantity"], r["approx"]), math.nan)
        derived = r["route"].startswith(("ODE", "derivation"))
        r["vs_evaluator"] = r["value"] - ev if derived else math.nan
        out.append(r)
    df = pd.DataFrame(out, columns=COLUMNS)
    df["N"] = df["N"].astype("Int64")
    df["replicas"] = df["replicas"].astype("Int64")
    return df


def reference_rows(cases, ref_map: dict, rows: list[dict]) -> list[dict]:
    """``route == "reference"`` rows for every reference not already run by this study (the
    HCS validation table, stored driven-state references), so that the table is complete."""
    from kinetics_sym.accuracy.routes import base_row

    have = {(r["case"], r["quantity"]) for r in rows if r["route"] == "reference"}
    out = []
    for c in cases:
        for q in c.quantities:
            if (c.key, q) in ref_map and (c.key, q) not in have:
                v, sem, src = ref_map[(c.key, q)]
                out.append(base_row(c, q, "reference", "dsmc", v, sem=sem, note=src))
    return out


def _derivations(jobs, out: Path, results: dict, quiet: bool, timeout: float = 1200.0):
    """Cold then warm subprocess per job; results stored in out/derivation/ (resumable).

    A cold run that fails or exceeds ``timeout`` seconds is recorded with its reason (and
    retried by the next run of the study); its warm run is then skipped.
    """
    ddir = out / "derivation"
    ddir.mkdir(parents=True, exist_ok=True)
    for job in jobs:
        fam, dims, _ = job
        cache = ddir / f"cache_{fam}_{dims}"
        for temp in ("cold", "warm"):
            path = ddir / f"{fam}_{dims}_{temp}.json"
            if path.exists():
                results[(fam, dims, temp)] = json.loads(path.read_text())
                continue
            if temp == "cold":
                shutil.rmtree(cache, ignore_errors=True)
                cache.mkdir()
            elif "error" in results[(fam, dims, "cold")]:   # nothing cached to be warm from
                results[(fam, dims, temp)] = {"error": "not run: the cold derivation did not "
                                              "finish", "wall_s": math.nan}
                continue
            res = run_derivation(fam, dims, job[2], cache, timeout=timeout)
            if not quiet:
                print(f"derivation {fam} {dims} {temp}: {res.get('wall_s', math.nan):.1f} s "
                      f"{res.get('error', '')}", flush=True)
            results[(fam, dims, temp)] = res
            if "error" not in res:
                path.write_text(json.dumps(res))


def _evaluators(cases, budget):
    rows, notes = [], []
    for c in cases:
        r, n = evaluator_rows(c, budget)
        rows += r
        notes += n
    return rows, notes


def _cache_name(kind: str, families) -> str:
    """rows_<kind>.json for the whole study, rows_<kind>_<families>.json for a part of it."""
    full = families is None or tuple(families) == check_families(None)
    return f"rows_{kind}.json" if full else f"rows_{kind}_{'_'.join(families)}.json"


def _cached(path: Path, cases, compute):
    """(rows, notes) stored in ``path`` for the same cases, else computed and stored."""
    keys = [c.key for c in cases]
    try:
        rec = json.loads(path.read_text())
        if rec["cases"] == keys:
            return rec["rows"], rec["notes"]
    except (OSError, ValueError, KeyError):
        pass
    rows, notes = compute()
    path.write_text(json.dumps({"cases": keys, "rows": rows, "notes": notes}))
    return rows, notes


def _check_routes(routes):
    routes = tuple(ROUTE_GROUPS if routes is None else routes)
    bad = [r for r in routes if r not in ROUTE_GROUPS]
    if bad or not routes:
        raise ValueError(f"routes={list(routes)!r} is not allowed; allowed values: "
                         f"{', '.join(ROUTE_GROUPS)} (one or more)")
    return routes


def run_study(out, *, quick: bool = False, table=None, figure=None, routes=None,
              workers=None, scheduler=None, quiet: bool = True, serial=None,
              timing_budget: float | None = None, derivation_families=None,
              derivation_timeout: float = 1200.0, families=None):
    """Run the accuracy/cost study; returns the table (DataFrame, :data:`COLUMNS`).

    Parameters
    ----------
    out : path
        Working directory (DSMC sweeps, derivation caches and results): rerun to resume.
    quick : bool
        One point a family, disks only, N <= 1e4, the MA HCS derivation only (the CI check).
    table, figure : path, optional
        Where to write the CSV and the PNG (None: not written).
    routes : sequence of str, optional
        Route groups to run (default all): ``evaluator``, ``ode``, ``derivation``, ``dsmc``.
    workers, scheduler, serial
        Passed to :func:`kinetics_sym.sweep.run_sweep` (local processes by default; Dask with
        ``scheduler``).
    timing_budget : float, optional
        Seconds of repeated timing per evaluator/ODE route (default 0.3; 0.02 when quick).
    derivation_families : sequence of str, optional
        Derivation families to run (default: all; quick: ``hcs_ma``).
    derivation_timeout : float
        Seconds after which a derivation subprocess is stopped (its rows then say so).
    families : sequence of str, optional
        Families to run (default: all): ``hcs``, ``splitting``, ``drag``, ``flux``. A part of
        them is merged into ``table`` when it exists (module notes); the returned DataFrame
        holds the rows of this run only.

    A rerun into the same ``out`` resumes: the evaluator and ODE rows (``rows_*.json``), the
    finished derivations and the finished DSMC points are reused, the rest is run.
    """
    import time

    routes = _check_routes(routes)
    if workers is not None and (isinstance(workers, bool) or int(workers) != workers
                                or workers < 1):
        raise ValueError(f"workers={workers!r} is out of range; allowed: integers >= 1")
    run_fams = check_families(families)
    partial = run_fams != check_families(None)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    machine = _machine()
    t_start = time.perf_counter()
    budget = timing_budget if timing_budget is not None else (0.02 if quick else 0.3)
    cases = study_cases(quick, run_fams) + (flux_cases(quick=quick) if "flux" in run_fams
                                            else [])
    rows, notes = [], []
    if "evaluator" in routes:
        r, n = _cached(out / _cache_name("evaluator", run_fams), cases,
                       lambda: _evaluators(cases, budget))
        rows += r
        notes += n
    if "ode" in routes:
        rows += _cached(out / _cache_name("ode", run_fams), cases,
                        lambda: ([r for c in cases for r in ode_rows(c, budget)], []))[0]
    results, thread = {}, None
    if "derivation" in routes:
        fams = derivation_families or (("hcs_ma",) if quick else None)
        jobs = derivation_jobs(cases, fams)
        thread = threading.Thread(target=_derivations,
                                  args=(jobs, out, results, quiet, derivation_timeout))
        thread.start()
    dsmc = []
    try:
        if "dsmc" in routes:
            from kinetics_sym.accuracy.dsmc_routes import run_dsmc

            from kinetics_sym.accuracy.flux_routes import flux_dsmc_rows

            dsmc, n = run_dsmc(cases, out, quick=quick, workers=workers, scheduler=scheduler,
                               quiet=quiet, serial=serial if serial is not None else
                               (quick and workers is None and scheduler is None))
            notes += n
            r, n = flux_dsmc_rows(cases, out, quick=quick)
            dsmc += r
            notes += n
    finally:
        if thread is not None:
            thread.join()
    if thread is not None:
        for job in jobs:
            for temp in ("cold", "warm"):
                rows += derivation_rows(job, results[(job[0], job[1], temp)], temp)
    rows += dsmc
    if "flux" in run_fams and not any(c.family == "flux" for c in cases):
        notes.append(f"flux relaxation rates: no DSMC table {refs.FLUX_TABLE.name}; rows "
                     "skipped (kinetics_sym.accuracy.reference.flux_reference)")
    notes += [f"{r['case']} {r['quantity']}: no {r['route']} value ({r['note'][:120]})"
              for r in rows if r["route"] != "reference" and not math.isfinite(r["value"])]
    merging = partial and table is not None and Path(table).exists()
    # merging: the stored driven-state references are the table's own reference rows, whose
    # lines are kept as they are; references copied from the other tables are refreshed
    own_refs = set()
    ref_map = _reference_map(cases, dsmc, Path(table) if merging else refs.STUDY_TABLE,
                             own_table=merging, from_stored=own_refs)
    copied = reference_rows(cases, ref_map, rows)
    rows += copied
    df = add_errors(rows, ref_map)
    df.attrs["notes"] = notes
    full = df
    if table is not None:
        if merging:
            import pandas as pd

            from kinetics_sym.accuracy.merge import merge_into

            merge_into(table, df, keep=[(r["case"], r["quantity"], "reference")
                                        for r in copied if (r["case"], r["quantity"]) in own_refs])
            full = pd.read_csv(table)
        else:
            Path(table).parent.mkdir(parents=True, exist_ok=True)
            df.to_csv(table, index=False, float_format="%.6g")
    if figure is not None:
        from kinetics_sym.accuracy.pareto import plot_accuracy_cost

        Path(figure).parent.mkdir(parents=True, exist_ok=True)
        plot_accuracy_cost(full, figure, title="kinetics-sym accuracy --study"
                           + (" --quick" if quick else ""))
    (out / _cache_name("notes", run_fams).replace("rows_", "")).write_text(
        json.dumps(notes, indent=1) + "\n")
    machine.update(load_after=_machine()["load_before"], total_wall_s=round(
        time.perf_counter() - t_start, 1), quick=quick, routes=list(routes),
        families=list(run_fams))
    (out / _cache_name("machine", run_fams).replace("rows_", "")).write_text(
        json.dumps(machine, indent=1) + "\n")
    df.attrs["machine"] = machine
    return df


def _machine() -> dict:
    """Where and when the study ran: the timings mean nothing without it (docs/accuracy.md)."""
    import datetime as dt
    import os
    import platform

    try:
        load = [round(x, 2) for x in os.getloadavg()]
    except OSError:
        load = None
    return {"date_utc": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M"),
            "platform": platform.platform(), "python": platform.python_version(),
            "cpu_count": os.cpu_count(), "load_before": load}
