"""Stability maps of the HCS over (alpha, beta): which instability dominates, and where.

Built on the registered quantities ``k_perp``, ``k_par``, ``L_c``, ``lambda``, ``mu`` and
``theta_hcs`` (:func:`kinetics_sym.evaluate`, approx ``"ma"``; linearised NSF equations of
:mod:`kinetics_sym.derive.stability`, see docs/transport.md). At every point:

* ``vortex``: the shear mode has the larger critical wave number, k_perp > k_par (the first
  instability met when the system grows is the vortex one);
* ``cluster``: k_par >= k_perp (finite): the longitudinal (clustering) mode comes first;
* ``highly_unstable``: k_par^2 < 0, i.e. lambda* < tau_t mu* (``margin`` < 0): the longitudinal
  modes grow at every wave number (k_par = inf, L_c = 0), Article 8's highly unstable region;
* ``stable``: k_perp = k_par = 0 (no cooling, Pidduck alpha = beta = 1);
* ``undefined``: no HCS (beta = -1, alpha < 1; NaN with the counted warning of the numeric layer).

``margin`` = lambda* - tau_t mu*, tau_t = T_t/T at theta_HCS, is the denominator of
k_par^2 = 4 (d_t - 1)(d_t + d_r) zeta* / (d_t (d_t + 2)^2 (lambda* - tau_t mu*)).

:func:`map_csv` is the byte-reproducible table ``tables/stability_maps.csv`` (a fixed coarse
grid, fixed float format); :func:`plot_maps` draws ``docs/figures/stability_maps_{hd,hs}.png``.
Both are written by ``kinetics-sym stability-maps``.
"""
from __future__ import annotations

import io

import numpy as np

from kinetics_sym.model import check_param, get_dims

__all__ = ["LABELS", "KAPPAS", "ARTICLE8_POINTS", "CSV_ALPHAS", "CSV_BETAS", "tau_t",
           "stability_map", "map_grid", "map_csv", "hur_fraction", "plot_maps"]

#: dominant-instability codes of :func:`stability_map`
LABELS = {-1: "undefined", 0: "stable", 1: "vortex", 2: "cluster", 3: "highly_unstable"}
#: kappa values of the maps: 0.1, uniform-ish, uniform (1/2 disks, 2/5 spheres), kappa_max
KAPPAS = {"HD": (0.1, 0.25, 0.5, 1.0), "HS": (0.1, 0.2, 0.4, 2.0 / 3.0)}
#: Article 8's (alpha, beta, kappa, inside the highly unstable region for HD)
ARTICLE8_POINTS = ((0.2, 0.25, 0.5, True), (0.7, 0.25, 0.5, False))
#: coarse grid of the CSV: alpha = 0, 0.1, ..., 1; beta = -0.9, -0.8, ..., 1 (beta = -1 has no HCS)
CSV_ALPHAS = tuple(round(0.1 * i, 10) for i in range(11))
CSV_BETAS = tuple(round(-0.9 + 0.1 * j, 10) for j in range(20))
_COLUMNS = ("k_perp", "k_par", "L_c", "margin")


def tau_t(dims: str, theta):
    """tau_t = T_t/T = (d_t + d_r)/(d_t + d_r theta) at temperature ratio ``theta``.

    The definition of the mean temperature T = (d_t T_t + d_r T_r)/(d_t + d_r), the same as
    :func:`kinetics_sym.derive.chapman_enskog.temperature_fractions` (a test compares them).
    """
    d = get_dims(dims)
    return (d.d_t + d.d_r) / (d.d_t + d.d_r * np.asarray(theta, dtype=float))


def stability_map(dims: str, alpha, beta, kappa) -> dict:
    """k_perp, k_par, L_c (units of the mean free path), margin and the dominant instability.

    Parameters
    ----------
    dims : {"HD", "HS"}
    alpha, beta : float or array_like
        Coefficients of normal and tangential restitution; broadcast together (e.g. a column
        and a row for a grid). beta = -1 with alpha < 1 has no HCS (``undefined``).
    kappa : float
        Reduced moment of inertia, 0 < kappa <= kappa_max (1 disks, 2/3 spheres).

    Returns
    -------
    dict
        ``k_perp``, ``k_par``, ``L_c``, ``margin`` (lambda* - tau_t mu*; k_par^2 has its sign)
        as float arrays and ``dominant`` as int codes of :data:`LABELS`.
    """
    from kinetics_sym import evaluate

    d = get_dims(dims)
    k = float(check_param("kappa", kappa))
    if k > d.kappa_max:
        raise ValueError(f"kappa={k!r} is not allowed for {d.name}; allowed range: "
                         f"(0, {d.kappa_max:.6g}]")
    a, b = np.broadcast_arrays(np.asarray(alpha, dtype=float), np.asarray(beta, dtype=float))
    par = dict(alpha=a, beta=b, kappa=k)
    out = {name: np.asarray(evaluate(name, d.name, **par), dtype=float)
           for name in ("k_perp", "k_par", "L_c")}
    lam = np.asarray(evaluate("lambda", d.name, **par), dtype=float)
    mu = np.asarray(evaluate("mu", d.name, **par), dtype=float)
    th = np.asarray(evaluate("theta_hcs", d.name, **par), dtype=float)
    out["margin"] = lam - tau_t(d.name, th) * mu
    kp, kl = out["k_perp"], out["k_par"]
    dom = np.where(kp > kl, 1, 2)
    dom = np.where((kp == 0) & (kl == 0), 0, dom)
    dom = np.where(np.isinf(kl), 3, dom)
    dom = np.where(np.isnan(kp) | np.isnan(kl), -1, dom)
    out["dominant"] = dom.astype(int)
    return out


def _fmt(x: float) -> str:
    return "inf" if np.isinf(x) else f"{x:.6g}"


def map_csv() -> str:
    """The text of ``tables/stability_maps.csv``: every (dims, kappa) of :data:`KAPPAS` on the
    coarse grid :data:`CSV_ALPHAS` x :data:`CSV_BETAS` (6 significant digits)."""
    a = np.array(CSV_ALPHAS)[:, None]
    b = np.array(CSV_BETAS)[None, :]
    buf = io.StringIO()
    buf.write("dims,kappa,alpha,beta," + ",".join(_COLUMNS) + ",dominant\n")
    for dims, kappas in KAPPAS.items():
        for k in kappas:
            m = stability_map(dims, a, b, k)
            for i, av in enumerate(CSV_ALPHAS):
                for j, bv in enumerate(CSV_BETAS):
                    row = [dims, f"{k:.6g}", f"{av:g}", f"{bv:g}"]
                    row += [_fmt(float(m[c][i, j])) for c in _COLUMNS]
                    row.append(LABELS[int(m["dominant"][i, j])])
                    buf.write(",".join(row) + "\n")
    return buf.getvalue()


def map_grid(n: int):
    """alpha in [0, 1] (n points), beta in (-1, 1] (n points; beta = -1 has no HCS)."""
    if int(n) != n or n < 5:
        raise ValueError(f"grid={n!r} is not allowed; allowed: an integer >= 5")
    n = int(n)
    return np.linspace(0.0, 1.0, n), np.linspace(-1.0, 1.0, n + 1)[1:]


def hur_fraction(dims: str, kappa: float, n: int = 201) -> dict:
    """Fractions of the (alpha, beta) square (n x n grid) per dominant instability."""
    alphas, betas = map_grid(n)
    dom = stability_map(dims, alphas[:, None], betas[None, :], kappa)["dominant"]
    return {LABELS[c]: float(np.mean(dom == c)) for c in (1, 2, 3)}


def plot_maps(dims: str, path, n: int = 161, kappas=None, quiet: bool | None = None):
    """One panel per kappa over (alpha, beta): colour = dominant instability, the highly
    unstable region hatched and bounded by margin = 0, Article 8's points marked at kappa = 1/2.

    Returns the fractions of each panel per label (n x n grid), keyed by kappa.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from kinetics_sym.progress import progress

    d = get_dims(dims)
    kappas = KAPPAS[d.name] if kappas is None else tuple(kappas)
    alphas, betas = map_grid(n)
    colours = ["#f2f2f2", "#4c72b0", "#dd8452", "#c44e52"]   # stable, vortex, cluster, HUR
    cmap = ListedColormap(colours)
    ncol = len(kappas)
    fig, axes = plt.subplots(1, ncol, figsize=(3.6 * ncol + 0.4, 4.2), sharey=True,
                             squeeze=False, constrained_layout=True)
    fractions = {}
    for ax, k in zip(axes[0], progress(kappas, desc=f"stability maps {d.name}", unit="kappa",
                                       quiet=quiet)):
        m = stability_map(d.name, alphas[:, None], betas[None, :], k)
        dom = m["dominant"].astype(float)
        dom[dom < 0] = np.nan
        ax.pcolormesh(alphas, betas, dom.T, cmap=cmap, vmin=-0.5, vmax=3.5, shading="nearest")
        hur = (m["dominant"] == 3).astype(float)
        if hur.any():
            ax.contourf(alphas, betas, hur.T, levels=[0.5, 1.5], colors="none",
                        hatches=["///"])
            ax.contour(alphas, betas, m["margin"].T, levels=[0.0], colors="k",
                       linewidths=1.2)
        fractions[k] = {LABELS[c]: float(np.mean(m["dominant"] == c)) for c in (1, 2, 3)}
        for a8, b8, k8, inside in ARTICLE8_POINTS:
            if abs(k - k8) < 1e-12:
                ax.plot(a8, b8, marker="*" if inside else "o", ms=12, mfc="white", mec="k",
                        mew=1.2, ls="none")
                ax.annotate(f"({a8:g}, {b8:g})", (a8, b8), xytext=(6, 6),
                            textcoords="offset points", fontsize=9,
                            bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none",
                                      alpha=0.8))
        hur_pc = 100 * fractions[k]["highly_unstable"]
        ax.set_title(rf"{d.name}, $\kappa$ = {k:.3g}  (highly unstable {hur_pc:.1f}%)",
                     fontsize=10)
        ax.set_xlabel(r"$\alpha$")
        ax.set_xlim(0, 1)
        ax.set_ylim(-1, 1)
    axes[0][0].set_ylabel(r"$\beta$")
    handles = [Patch(fc=colours[1], label=r"vortices ($k_\perp > k_\parallel$)"),
               Patch(fc=colours[2], label=r"clusters ($k_\parallel \geq k_\perp$)"),
               Patch(fc=colours[3], hatch="///", label=r"highly unstable ($\lambda^* < "
                                                          r"\tau_t\mu^*$, $k_\parallel=\infty$)")]
    fig.legend(handles=handles, loc="outside lower center", ncol=3, fontsize=9, frameon=False)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return fractions
