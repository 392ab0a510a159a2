"""High-statistics DSMC references of the study, with their standard errors.

* HCS (theta and the cumulants): ``tables/hcs_dsmc_validation.csv`` (N = 1e5 x 4 replicas,
  s = 8..20; N = 2e4 x 4 over s = 150..210 near beta = -1), ``<q>_dsmc`` and ``<q>_dsmc_sem``.
* HCS tail exponents: the same table's ``gamma_w_dsmc_fit`` and ``gamma_cw_dsmc_fit``
  (least-squares slopes of the long runs' histograms, docs/validation.md). A fit has no SEM
  (NaN here); its run-to-run spread, measured between two independent runs, is up to 10%
  (gamma_w) and 4% (gamma_cw). gamma_c is left out: the DSMC range is pre-asymptotic there.
* Driven steady states, T_st and theta_st (and a2_st under drag): the study's own
  ``reference`` runs (N = 5e4 x 4 replicas), stored as the ``route == "reference"`` rows of
  ``tables/accuracy_cost.csv``; a quick study, or one that refreshes some families only, reads
  them from the committed table.
* Splitting steady cumulants (a20_st, a02_st, a11_st, a00_1_st): ``tables/
  splitting_validation.csv`` (``derivations/validate_splitting.py``: N = 14000 x 4 replicas,
  t = 5..50 with an MSER start; the study's own runs record T and theta only), at the points it
  has (:func:`splitting_reference`); elsewhere no reference (NaN errors).
* Flux relaxation rates: ``tables/flux_rates_dsmc.csv`` (``derivations/validate_flux_rates.py``;
  one row per point and quantity: ``dims, kappa, alpha, beta, quantity, dsmc, dsmc_sem``, the
  rates extrapolated to zero amplitude, SEM over 8 replicas), for q in :data:`FLUX_QUANTITIES`
  (:func:`flux_reference`). Absent file: no flux rows (the study says so in its notes).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["ROOT", "FLUX_QUANTITIES", "hcs_reference", "stored_references", "flux_reference",
           "splitting_reference", "HCS_TABLE", "FLUX_TABLE", "SPLITTING_TABLE", "STUDY_TABLE"]

ROOT = Path(__file__).resolve().parents[2]
HCS_TABLE = ROOT / "tables" / "hcs_dsmc_validation.csv"
FLUX_TABLE = ROOT / "tables" / "flux_rates_dsmc.csv"
STUDY_TABLE = ROOT / "tables" / "accuracy_cost.csv"
SPLITTING_TABLE = ROOT / "tables" / "splitting_validation.csv"
FLUX_QUANTITIES = ("nu_eta", "nu_tt", "nu_tr", "nu_rt", "nu_rr")
TAIL_FIT = {"gamma_w": "gamma_w_dsmc_fit", "gamma_cw": "gamma_cw_dsmc_fit"}


def _match(df, case):
    p = case.params
    m = (df["dims"] == case.dims) & np.isclose(df["kappa"], p["kappa"])
    m &= np.isclose(df["alpha"], p["alpha"]) & np.isclose(df["beta"], p["beta"])
    return df[m]


def hcs_reference(case, path: Path = HCS_TABLE) -> dict:
    """{quantity: (value, sem, source)} at an HCS case; empty when the table has no such row."""
    import pandas as pd

    if not Path(path).exists():
        return {}
    hit = _match(pd.read_csv(path), case)
    if hit.empty:
        return {}
    row = hit.iloc[0]
    src = (f"{Path(path).name} (DSMC N={int(row['N'])} x {int(row['replicas'])}, "
           f"s={row['s_window']})")
    out = {}
    for q in case.quantities:
        if q in TAIL_FIT:
            out[q] = (float(row[TAIL_FIT[q]]), math.nan, f"{src}, histogram fit")
        elif f"{q}_dsmc" in row and np.isfinite(row[f"{q}_dsmc"]):
            out[q] = (float(row[f"{q}_dsmc"]), float(row[f"{q}_dsmc_sem"]), src)
    return out


def stored_references(path: Path = STUDY_TABLE) -> dict:
    """{(case key, quantity): (value, sem, source)} of the reference rows of a study table."""
    import pandas as pd

    if not Path(path).exists():
        return {}
    df = pd.read_csv(path)
    df = df[df["route"] == "reference"]
    return {(r.case, r.quantity): (float(r.value), float(r.value_sem), str(r.ref_source))
            for r in df.itertuples()}


def splitting_reference(case, path: Path = SPLITTING_TABLE) -> dict:
    """{quantity: (value, sem, source)} of the steady cumulants at a splitting case, from
    ``tables/splitting_validation.csv`` (columns ``<c>_dsmc``, ``<c>_dsmc_sem`` for the
    quantity ``<c>_st``); empty when the table has no row at (dims, kappa, alpha, beta, eps)."""
    import pandas as pd

    if not Path(path).exists():
        return {}
    df = pd.read_csv(path, comment="#")
    p = case.params
    m = (df["dims"] == case.dims) & np.isclose(df["kappa"], p["kappa"])
    m &= np.isclose(df["alpha"], p["alpha"]) & np.isclose(df["beta"], p["beta"])
    hit = df[m & np.isclose(df["eps"], p["eps"])]
    if hit.empty:
        return {}
    row = hit.iloc[0]
    src = (f"{Path(path).name} (DSMC N={int(row['N'])} x {int(row['replicas'])}, "
           f"t={row['t_window']})")
    out = {}
    for q in case.quantities:
        col = f"{q[:-3]}_dsmc" if q.endswith("_st") and q not in ("T_st", "theta_st") else None
        if col in row and np.isfinite(row[col]):
            out[q] = (float(row[col]), float(row[f"{col}_sem"]), src)
    return out


def flux_reference(path=None) -> list[dict]:
    """Points of the flux relaxation-rate DSMC table; [] when the file is absent.

    Each entry: {"dims", "kappa", "alpha", "beta", "quantities": {q: (value, sem)}, "source"}
    for the :data:`FLUX_QUANTITIES` with a finite ``dsmc`` value, in the table's order of
    points. The source names the table, N, replicas and repeats of the point.
    """
    import pandas as pd

    path = Path(FLUX_TABLE if path is None else path)
    if not path.exists():
        return []
    df = pd.read_csv(path)
    need = {"dims", "kappa", "alpha", "beta", "quantity", "dsmc", "dsmc_sem"}
    if need - set(df.columns):
        raise ValueError(f"{path.name}: missing column(s) {sorted(need - set(df.columns))}; "
                         "allowed layout: dims, kappa, alpha, beta, quantity, dsmc, dsmc_sem, "
                         "... (one row per point and quantity)")
    out = []
    for (dims, kappa, alpha, beta), g in df.groupby(["dims", "kappa", "alpha", "beta"],
                                                    sort=False):
        g = g[g["quantity"].isin(FLUX_QUANTITIES) & np.isfinite(g["dsmc"])]
        if g.empty:
            continue
        qs = {r.quantity: (float(r.dsmc), float(r.dsmc_sem)) for r in g.itertuples()}
        first = g.iloc[0]
        src = path.name
        if {"N", "replicas"} <= set(g.columns):
            src += f" (DSMC N={int(first['N'])} x {int(first['replicas'])}"
            src += (f" x {int(first['repeats'])} repeats" if "repeats" in g.columns else "")
            src += ", eps -> 0)"
        out.append({"dims": str(dims), "kappa": float(kappa), "alpha": float(alpha),
                    "beta": float(beta),
                    "quantities": {q: qs[q] for q in FLUX_QUANTITIES if q in qs},
                    "source": src})
    return out
