"""The Pareto front of error against wall time, and the accuracy/cost figure.

A route dominates another when it is at least as fast *and* at least as accurate, and strictly
better in one of the two. The front is the set of routes no other route dominates: for each
budget of wall time, the most accurate route that fits it.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["pareto_front", "route_summary", "plot_accuracy_cost", "PLOT_ERROR"]

#: the error drawn for each quantity: relative for scales (theta, temperatures, tail exponents,
#: the diagonal relaxation rates nu_eta, nu_tt, nu_rr), absolute for cumulants and the cross
#: rates nu_tr, nu_rt (often near zero, where a relative error means nothing)
PLOT_ERROR = {"theta": "rel_err", "T_st": "rel_err", "theta_st": "rel_err",
              "gamma_w": "rel_err", "gamma_cw": "rel_err", "a20": "abs_err", "a02": "abs_err",
              "a11": "abs_err", "a00_1": "abs_err", "a2_st": "abs_err", "a20_st": "abs_err",
              "a02_st": "abs_err", "a11_st": "abs_err", "a00_1_st": "abs_err",
              "nu_eta": "rel_err", "nu_tt": "rel_err", "nu_rr": "rel_err", "nu_tr": "abs_err",
              "nu_rt": "abs_err"}


def pareto_front(times, errors, rtol: float = 1e-9) -> np.ndarray:
    """Indices of the non-dominated (time, error) pairs, by increasing time.

    Parameters
    ----------
    times, errors : array_like, shape (n,)
        Wall time and error of each candidate; pairs with a NaN or infinite entry never enter
        the front.

    Returns
    -------
    numpy.ndarray of int
        The front: index i is on it when no j has ``times[j] <= times[i]`` and ``errors[j] <=
        errors[i]`` with one of them strict. Ties (equal time and error) keep the first index;
        errors within ``rtol`` (relative) count as equal, so that a slower route to the same
        value (an ODE integration of the evaluator's theory) does not enter the front on
        round-off.

    Examples
    --------
    >>> pareto_front([1.0, 2.0, 3.0, 0.5], [0.1, 0.05, 0.2, 1.0]).tolist()
    [3, 0, 1]
    """
    t = np.asarray(times, dtype=float)
    e = np.asarray(errors, dtype=float)
    if t.shape != e.shape or t.ndim != 1:
        raise ValueError(f"times and errors must be 1-D arrays of one length, got shapes "
                         f"{t.shape} and {e.shape}")
    ok = np.flatnonzero(np.isfinite(t) & np.isfinite(e))
    order = ok[np.lexsort((ok, e[ok], t[ok]))]     # by time, then error, then index
    front, best = [], math.inf
    for i in order:
        if e[i] < best * (1.0 - rtol):
            front.append(int(i))
            best = e[i]
    return np.asarray(front, dtype=int)


def route_summary(df, quantity: str):
    """Per route: median wall time and median error over the points where both exist.

    ``df`` is the study table (``tables/accuracy_cost.csv``); the error is the
    :data:`PLOT_ERROR` column of ``quantity``. Returns a DataFrame (route, points, wall_time_s,
    error, pareto) sorted by wall time, ``pareto`` marking the routes of :func:`pareto_front`.
    Medians over different sets of points are not comparable, so only routes with a value at
    at least half of the points of the best-covered route compete for the front (DSMC N = 1e6
    runs at one point, N = 1e4 x 1 only near beta = -1).
    """
    import pandas as pd

    col = PLOT_ERROR.get(quantity, "rel_err")
    sub = df[(df["quantity"] == quantity) & (df["route"] != "reference")]
    sub = sub[np.isfinite(sub[col].astype(float)) & np.isfinite(sub["wall_time_s"].astype(float))]
    rows = [{"route": r, "points": len(g), "wall_time_s": float(g["wall_time_s"].median()),
             "error": float(g[col].median())} for r, g in sub.groupby("route", sort=False)]
    out = pd.DataFrame(rows, columns=["route", "points", "wall_time_s", "error"])
    out = out.sort_values("wall_time_s", kind="stable").reset_index(drop=True)
    out["pareto"] = False
    if len(out):
        ok = out.index[out["points"] >= 0.5 * out["points"].max()]
        front = pareto_front(out.loc[ok, "wall_time_s"].to_numpy(),
                             out.loc[ok, "error"].to_numpy())
        out.loc[ok[front], "pareto"] = True
    return out


def _style(route: str):
    """(colour, marker) of a route family."""
    fam = route.split()[0]
    colours = {"MA": "tab:blue", "Sonine": "tab:orange", "ODE": "tab:green",
               "derivation": "tab:purple", "DSMC": "tab:red"}
    markers = {"MA": "o", "Sonine": "s", "ODE": "^", "derivation": "D", "DSMC": "v"}
    return colours.get(fam, "tab:gray"), markers.get(fam, "x")


def plot_accuracy_cost(df, path, title: str = "") -> list[str]:
    """Log-log error against wall time, one panel per quantity, with the Pareto front.

    Small faint markers: each route at each point; large markers: the route's medians
    (:func:`route_summary`); the black step line joins the Pareto routes; the dotted line is
    the median reference SEM (errors below it are not resolved). Returns the quantities drawn.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import LogLocator, NullLocator

    quantities = [q for q in PLOT_ERROR if (df["quantity"] == q).any()]
    quantities = [q for q in quantities if len(route_summary(df, q))]
    ncol = min(5, max(1, len(quantities)))
    nrow = max(1, math.ceil(len(quantities) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.4 * ncol, 3.0 * nrow + 0.6), squeeze=False)
    seen = {}
    for ax, q in zip(axes.ravel(), quantities):
        col = PLOT_ERROR[q]
        sub = df[(df["quantity"] == q) & (df["route"] != "reference")]
        for route, g in sub.groupby("route", sort=False):
            c, m = _style(route)
            ax.scatter(g["wall_time_s"], g[col].clip(lower=1e-7), s=8, color=c, marker=m,
                       alpha=0.3, linewidths=0)
        summ = route_summary(df, q)
        for r in summ.itertuples():
            c, m = _style(r.route)
            h = ax.scatter(r.wall_time_s, max(r.error, 1e-7), s=40, color=c, marker=m,
                           edgecolors="k" if r.pareto else "none", linewidths=0.8, zorder=3)
            seen.setdefault(r.route.split()[0], h)
            if r.route.startswith("DSMC"):
                ax.annotate(r.route.split()[1], (r.wall_time_s, max(r.error, 1e-7)),
                            fontsize=6, xytext=(3, 2), textcoords="offset points")
        ref = sub[np.isfinite(sub["ref_sem"].astype(float))]
        if len(ref):   # errors below the reference's own SEM are not resolved
            level = (ref["ref_sem"] / ref["ref"].abs() if col == "rel_err" else ref["ref_sem"])
            ax.axhline(float(level.median()), color="0.5", ls=":", lw=0.8, zorder=1)
        front = summ[summ["pareto"]]
        if len(front) > 1:
            ax.step(front["wall_time_s"], front["error"].clip(lower=1e-7), where="post",
                    color="k", lw=0.8, zorder=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{q} ({'relative' if col == 'rel_err' else 'absolute'} error)",
                     fontsize=9)
        ax.tick_params(labelsize=7)
        # no minor ticks (over ~10 decades they dominate the drawing time); errors also at
        # 2 and 5 times a decade, so that a panel spanning less than a decade is labelled
        ax.xaxis.set_major_locator(LogLocator(numticks=6))
        ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0), numticks=8))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_minor_locator(NullLocator())
        ax.grid(True, which="major", lw=0.3, alpha=0.5)
    for ax in axes.ravel()[len(quantities):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("wall time per evaluation [s]", fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("error against DSMC reference", fontsize=8)
    fig.legend(list(seen.values()), list(seen), loc="lower center", ncol=len(seen),
               fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=9, y=1.0 - 0.15 / (3.0 * nrow + 0.6))
    # fixed margins (tight_layout measures every tick label: seconds for 20 panels)
    height = 3.0 * nrow + 0.6
    fig.subplots_adjust(left=0.06 if ncol > 2 else 0.15, right=0.99, wspace=0.32,
                        hspace=0.45, bottom=0.55 / height + 0.04,
                        top=1.0 - (0.75 if title else 0.4) / height)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return quantities
