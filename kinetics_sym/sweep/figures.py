"""The standard figures of a sweep: one per pair of axes, theory lines with DSMC error bars.

For axes (x, series), each panel is one observable: DSMC steady means with their replica SEM
as error bars (markers, one colour per value of the series axis and of any further axes), and
the theory columns compared with that observable (``[[theory]] observable = ...``) as lines
through the same points (one line style per theory column). A sweep with a single numeric axis
gets one figure over that axis.
"""
from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np

__all__ = ["plot_sweep", "figure_pairs"]

LINESTYLES = ("-", "--", ":", "-.")
#: scene sections whose keys do not label a physical state (run length, N, recording)
RUN_SECTIONS = ("run", "observables")


def axis_columns(sweep, table) -> list[tuple[str, bool, list[str]]]:
    """One entry per axis that varies: (column, numeric, other varying columns of the axis).

    An axis setting several keys (a zip of alpha, beta, N, ...) is represented by its numeric
    key with the most distinct values (else its first key).
    """
    cols = []
    for ax in sweep.axes:
        names = [sweep.column(k) for k in ax.keys]
        names = [c for c in names if c in table and table[c].nunique() > 1]
        numeric = sorted((c for c in names if _numeric(table[c])),
                         key=lambda c: -table[c].nunique())
        physical = {sweep.column(k) for k in ax.keys if k.split(".")[0] not in RUN_SECTIONS}
        if numeric:   # companions: the other physical parameters (not N, run lengths, ...)
            cols.append((numeric[0], True, [c for c in numeric[1:] if c in physical]))
        elif names:
            cols.append((names[0], False, []))
    return cols


def figure_pairs(sweep, table) -> list[tuple[str, str | None]]:
    """(x column, series column or None) for every pair of axes.

    x is numeric; of two numeric axes, the one with more distinct values is x.
    """
    cols = axis_columns(sweep, table)
    if len(cols) == 1:
        return [(cols[0][0], None)] if cols[0][1] else []
    pairs = []
    for (a, na, _), (b, nb, _) in itertools.combinations(cols, 2):
        if na and (not nb or table[a].nunique() >= table[b].nunique()):
            pairs.append((a, b))
        elif nb:
            pairs.append((b, a))
    return pairs


def _numeric(series) -> bool:
    import pandas as pd

    return pd.api.types.is_numeric_dtype(series) and not pd.api.types.is_bool_dtype(series)


def _panels(sweep, table) -> list[tuple[str, list]]:
    """(observable, [theory specs]) for every observable with DSMC data or a theory column."""
    panels = {}
    for c in table.columns:
        if c.endswith("_dsmc"):
            panels.setdefault(c[:-5], [])
    for spec in sweep.theory:
        if spec.column in table:
            panels.setdefault(spec.observable or spec.column, []).append(spec)
    if any(panels.values()):   # observables without theory (e.g. a decaying T) are left out
        panels = {k: v for k, v in panels.items() if v}
    return list(panels.items())


def plot_sweep(sweep, table, outdir) -> list[Path]:
    """Draw the standard figures of a sweep into ``outdir``; returns the files written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    ok = table[table["status"] == "ok"]
    panels = _panels(sweep, ok)
    if ok.empty or not panels:
        return []
    axes = axis_columns(sweep, ok)
    axis_cols = [c for c, _, _ in axes]
    companions = {c: extra for c, _, extra in axes}   # e.g. alpha zipped with beta
    written = []
    for x, series in figure_pairs(sweep, ok):
        rest = [c for c in axis_cols if c not in (x, series)]
        slices = list(ok.groupby(rest, sort=True)) if rest else [((), ok)]
        for skey, part in slices:
            skey = skey if isinstance(skey, tuple) else (skey,)
            tag = "_".join(f"{c}={_fmt(v)}" for c, v in zip(rest, skey))
            name = f"{x}__{series}" if series else x
            path = outdir / (f"{name}__{tag}.png" if tag else f"{name}.png")
            _draw(plt, sweep, part, panels, x, [series] * bool(series) + companions[x], path,
                  ", ".join(f"{c}={_fmt(v)}" for c, v in zip(rest, skey)))
            written.append(path)
    return written


def _fmt(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def _draw(plt, sweep, part, panels, x, series: list, path: Path, fixed: str) -> None:
    n = len(panels)
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.6 * nrows),
                             constrained_layout=True, squeeze=False)
    groups = list(part.groupby(series, sort=True)) if series else [((), part)]
    for (obs, specs), ax in zip(panels, axes.flat):
        for g, (gval, sub) in enumerate(groups):
            sub = sub.sort_values(x)
            colour = f"C{g % 10}"
            gval = gval if isinstance(gval, tuple) else (gval,)
            label = "".join(f" {c}={_fmt(v)}" for c, v in zip(series, gval))
            if f"{obs}_dsmc" in sub:
                ax.errorbar(sub[x], sub[f"{obs}_dsmc"], yerr=sub[f"{obs}_dsmc_sem"], fmt="o",
                            ms=4, capsize=2, color=colour, label=f"DSMC{label}")
            for s, spec in enumerate(specs):
                ax.plot(sub[x], sub[spec.column], LINESTYLES[s % len(LINESTYLES)],
                        color=colour, lw=1.2, label=spec.column if g == 0 else None)
        ax.set_xlabel(x)
        ax.set_title(obs)
        vals = part[[c for c in (f"{obs}_dsmc", *(sp.column for sp in specs)) if c in part]]
        vals = vals.to_numpy(dtype=float)
        vals = vals[np.isfinite(vals)]
        if len(vals) and vals.min() > 0 and vals.max() > 100 * vals.min():
            ax.set_yscale("log")
        if ax is axes.flat[0]:
            ax.legend(fontsize=6)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle(f"sweep {sweep.name}: theory (lines) vs DSMC (replica SEM error bars)"
                 + (f"; {fixed}" if fixed else ""), fontsize=9)
    fig.savefig(path, dpi=100)
    plt.close(fig)
