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

__all__ = ["plot_sweep", "figure_pairs"]

LINESTYLES = ("-", "--", ":", "-.")


def figure_pairs(sweep, table) -> list[tuple[str, str | None]]:
    """(x column, series column or None): every pair of numeric axes with > 1 value."""
    cols = []
    for key in sweep.axis_keys:
        c = sweep.column(key)
        if c in table and table[c].nunique() > 1 and _numeric(table[c]):
            cols.append(c)
    if len(cols) == 1:
        return [(cols[0], None)]
    return list(itertools.combinations(cols, 2))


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
    axis_cols = [sweep.column(k) for k in sweep.axis_keys if sweep.column(k) in ok]
    written = []
    for x, series in figure_pairs(sweep, ok):
        rest = [c for c in axis_cols if c not in (x, series) and ok[c].nunique() > 1]
        slices = list(ok.groupby(rest, sort=True)) if rest else [((), ok)]
        for skey, part in slices:
            skey = skey if isinstance(skey, tuple) else (skey,)
            tag = "_".join(f"{c}={_fmt(v)}" for c, v in zip(rest, skey))
            name = f"{x}__{series}" if series else x
            path = outdir / (f"{name}__{tag}.png" if tag else f"{name}.png")
            _draw(plt, sweep, part, panels, x, series, path,
                  ", ".join(f"{c}={_fmt(v)}" for c, v in zip(rest, skey)))
            written.append(path)
    return written


def _fmt(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def _draw(plt, sweep, part, panels, x, series, path: Path, fixed: str) -> None:
    n = len(panels)
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 3.6 * nrows),
                             constrained_layout=True, squeeze=False)
    groups = list(part.groupby(series, sort=True)) if series else [(None, part)]
    for (obs, specs), ax in zip(panels, axes.flat):
        for g, (gval, sub) in enumerate(groups):
            sub = sub.sort_values(x)
            colour = f"C{g % 10}"
            label = "" if series is None else f" {series}={_fmt(gval)}"
            if f"{obs}_dsmc" in sub:
                ax.errorbar(sub[x], sub[f"{obs}_dsmc"], yerr=sub[f"{obs}_dsmc_sem"], fmt="o",
                            ms=4, capsize=2, color=colour, label=f"DSMC{label}")
            for s, spec in enumerate(specs):
                ax.plot(sub[x], sub[spec.column], LINESTYLES[s % len(LINESTYLES)],
                        color=colour, lw=1.2, label=spec.column if g == 0 else None)
        ax.set_xlabel(x)
        ax.set_title(obs)
        ax.legend(fontsize=6)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle(f"sweep {sweep.name}: theory (lines) vs DSMC (replica SEM error bars)"
                 + (f"; {fixed}" if fixed else ""), fontsize=9)
    fig.savefig(path, dpi=100)
    plt.close(fig)
