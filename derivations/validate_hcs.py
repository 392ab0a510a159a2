"""Validate the HCS theory (MA and Sonine theta, Sonine cumulants, tail exponents) against DSMC.

Issue 3, item 6. Two stages:

1. ``--run``: DSMC of the free-cooling homogeneous gas for uniform disks (HD, kappa = 1/2) and
   spheres (HS, kappa = 2/5) at a spread of (alpha, beta), including strongly non-Gaussian points.
   Each point: N particles, several independent replicas, started from a two-temperature
   Maxwellian at the MA theta_HCS (so that theta, which relaxes slowly for beta -> -1, starts near
   its HCS value), run to s = S_MAX collisions per particle (s = accepted collisions / N) and
   averaged over the HCS window s >= S_FROM. The steady means, their replica SEMs and the
   log-binned marginal histograms of c, w and c^2 w^2 (steady window) are stored compactly in
   ``tables/dsmc_runs/hcs_validation_raw.json``.
2. (always) the report: theory values (MA theta; Sonine theta and cumulants when the Sonine
   quantities are registered in the numeric API; tail exponents), ``tables/hcs_dsmc_validation.csv``
   and ``.tex``, ``docs/figures/hcs_validation.png`` and ``docs/figures/tails.png``.

Usage::

    python derivations/validate_hcs.py --run          # DSMC (~3.5 min on one core) + report
    python derivations/validate_hcs.py                # report only, from the stored raw results
    python derivations/validate_hcs.py --run --quick  # tiny smoke run into a temporary directory
"""
from __future__ import annotations

import argparse
import functools
import json
import math
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from kinetics_sym.dsmc import parse_scene, run_scene  # noqa: E402
from kinetics_sym.numeric import evaluate, list_quantities  # noqa: E402

KAPPA = {"HD": 0.5, "HS": 0.4}
#: (alpha, beta): the issue's strongly non-Gaussian points plus a beta scan at alpha = 0.7 and 0.9
POINTS = [(0.9, -0.9), (0.9, 0.0), (0.9, 0.5), (0.7, -0.5), (0.7, 0.0), (0.7, 0.5), (0.7, 0.9),
          (0.5, 0.0), (0.5, -0.8)]
CUMULANTS = {"HD": ("a20", "a02", "a11"), "HS": ("a20", "a02", "a11", "a00_1")}
RAW = ROOT / "tables" / "dsmc_runs" / "hcs_validation_raw.json"
CSV = ROOT / "tables" / "hcs_dsmc_validation.csv"
TEX = ROOT / "tables" / "hcs_dsmc_validation.tex"
FIG = ROOT / "docs" / "figures" / "hcs_validation.png"
FIG_TAILS = ROOT / "docs" / "figures" / "tails.png"
#: run parameters of the stored results (N, replicas, s_max, s_from, batch_prob; ``--workers``)
FULL = {"N": 100000, "replicas": 4, "s_max": 20.0, "s_from": 8.0, "batch_prob": 0.05}
QUICK = {"N": 20000, "replicas": 2, "s_max": 6.0, "s_from": 3.0, "batch_prob": 0.05}


def run_for(beta: float, base: dict) -> dict:
    """Run parameters of one point: longer windows for beta < 0 (slow rotational relaxation).

    The translational-rotational coupling is proportional to 1 + beta, so theta and above all
    a02 relax over s ~ 1/(1 + beta): measured for HD (0.9, -0.9), a02 still grows from 0.09 at
    s = 15 to about 0.6 at s = 150-200 (N = 1e4, s = 300 probe). The window therefore starts at
    s_from = max(S_FROM, 15/(1 + beta)) and lasts max(12, 6/(1 + beta)); N is reduced to keep
    the cost near that of the beta >= 0 points.
    """
    if beta >= 0 or base is QUICK:
        return dict(base)
    s_from = max(base["s_from"], 15.0 / (1.0 + beta))
    s_max = s_from + max(12.0, 6.0 / (1.0 + beta))
    n = int(min(base["N"], max(20000, round(base["N"] * 20.0 / s_max, -4))))
    return dict(base, N=n, s_from=round(s_from, 1), s_max=round(s_max, 1))


def point_key(dims: str, alpha: float, beta: float) -> str:
    return f"{dims}_a{alpha:g}_b{beta:g}"


def scene_for(dims: str, alpha: float, beta: float, run: dict, seed: int = 11):
    """The DSMC scene of one validation point (free cooling from a Maxwellian at theta_MA)."""
    kappa = KAPPA[dims]
    theta0 = float(evaluate("theta_hcs", dims, alpha=alpha, beta=beta, kappa=kappa))
    record = ["T", "theta", *CUMULANTS[dims], "hist_c", "hist_w", "hist_cw"]
    return parse_scene({
        "particles": {"dims": dims, "kappa": kappa},
        "collisions": {"alpha": alpha, "beta": beta},
        "initial": {"type": "maxwellian", "T": 1.0, "theta": theta0},
        "run": {"N": run["N"], "collisions_per_particle": run["s_max"], "seed": seed,
                "replicas": run["replicas"], "workers": run.get("workers", 1),
                "batch_prob": run["batch_prob"], "checkpoint_every": 1e9},
        "observables": {"record": record, "every": 0.5, "steady_from": run["s_from"]},
    })


def _round(x, digits=6):
    x = float(x)
    return x if not math.isfinite(x) else float(f"{x:.{digits}g}")


def run_point(dims: str, alpha: float, beta: float, run: dict, workdir: Path, seed: int = 11):
    """Run one point; return the compact record (steady means, SEMs, histograms, timing)."""
    import pandas as pd

    out = workdir / point_key(dims, alpha, beta)
    summary = run_scene(scene_for(dims, alpha, beta, run, seed), out, progress=False)
    hist = pd.read_csv(out / "histograms.csv")
    rec = {"dims": dims, "alpha": alpha, "beta": beta, "kappa": KAPPA[dims], "run": run,
           "steady": {k: {"mean": _round(v["mean"]), "sem": _round(v["sem"])}
                      for k, v in summary["steady"].items()},
           "wall_time_s": round(summary["wall_time_s"], 2),
           "collisions_per_second": round(summary["collisions_per_second"]),
           "bound_violations": summary["bound_violations"],
           "extra_trials": summary.get("extra_trials", 0), "hist": {}}
    for name, g in hist.groupby("quantity"):
        rec["hist"][name] = {"lo": [_round(x) for x in g.bin_lo], "hi": [_round(x) for x in g.bin_hi],
                             "pdf": [_round(x) for x in g.pdf_steady],
                             "sem": [_round(x) for x in g.pdf_steady_sem]}
    return rec


def run_all(run: dict, points=None, raw_path: Path = RAW, workdir: Path | None = None) -> dict:
    """Run every point (resuming from ``raw_path`` if it already holds a point) and store it."""
    points = points or [(d, a, b) for d in ("HD", "HS") for a, b in POINTS]
    raw = json.loads(raw_path.read_text()) if raw_path.is_file() else {}
    raw_path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(workdir or tmp)
        for i, (dims, a, b) in enumerate(points):
            key = point_key(dims, a, b)
            run_ab = run_for(b, run)
            if key in raw and raw[key]["run"] == run_ab:
                continue
            t0 = time.time()
            raw[key] = run_point(dims, a, b, run_ab, work, seed=11 + i)
            raw_path.write_text(json.dumps(raw, indent=1, sort_keys=True) + "\n")
            st = raw[key]["steady"]
            print(f"{key:>16}: theta={st['theta']['mean']:.4f}+-{st['theta']['sem']:.4f} "
                  f"a20={st['a20']['mean']:+.4f} a02={st['a02']['mean']:+.4f} "
                  f"a11={st['a11']['mean']:+.4f}  ({time.time() - t0:.0f} s)", flush=True)
    return raw


# --------------------------------------------------------------------------- theory
def _try(name: str, dims: str, approx: str, **params):
    """Evaluate a registered quantity, NaN if it (or this approximation) is not available."""
    if name not in list_quantities(approx):
        return float("nan")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return float(evaluate(name, dims, approx=approx, **params))
        except (ValueError, NotImplementedError, KeyError):
            return float("nan")


@functools.cache
def sonine_state(dims: str, alpha: float, beta: float) -> dict:
    """Sonine HCS (theta and cumulants) in one solve; NaNs if unavailable or not found."""
    nan = {"theta": float("nan"), **{c: float("nan") for c in CUMULANTS[dims]}}
    if "theta_hcs" not in list_quantities("sonine"):
        return nan
    try:
        from kinetics_sym.numeric import sonine
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            st = sonine.hcs_state(dims, alpha=alpha, beta=beta, kappa=KAPPA[dims])
        return {k: float(st[k]) for k in nan}
    except (ValueError, ImportError, AttributeError, np.linalg.LinAlgError):
        return nan


def theory(dims: str, alpha, beta) -> dict:
    """MA theta, Sonine theta and cumulants (NaN when unavailable) and tail exponents."""
    p = {"alpha": alpha, "beta": beta, "kappa": KAPPA[dims]}
    son = sonine_state(dims, float(alpha), float(beta))
    out = {"theta_ma": _try("theta_hcs", dims, "ma", **p), "theta_sonine": son["theta"]}
    for c in CUMULANTS[dims]:
        out[f"{c}_sonine"] = son[c]
    for g in ("gamma_c", "gamma_w", "gamma_cw"):
        out[f"{g}_ma"] = _try(g, dims, "ma", **p)
        out[f"{g}_sonine"] = _try(g, dims, "sonine", **p)
    for approx in ("ma", "sonine"):   # gain-corrected gamma_w (docs/tails.md)
        out[f"gamma_w_gain_{approx}"] = _try("gamma_w", dims, approx, tail_model="loss_gain", **p)
    return out



# --------------------------------------------------------------------------- measured tails
#: fit windows of the tail slopes: |w| and c^2 w^2 log-log, |c| semi-log of pdf/c^(d_t-1)
SLOPE_WINDOWS = {"hist_w": (2.0, 5.0), "hist_cw": (5.0, 100.0), "hist_c": (2.5, 8.0)}


def _bins(rec, name):
    h = rec["hist"][name]
    x = np.sqrt(np.asarray(h["lo"]) * np.asarray(h["hi"]))
    return x, np.asarray(h["pdf"], dtype=float), np.asarray(h["sem"], dtype=float)


def measured_slopes(rec) -> dict:
    """Least-squares tail exponents of the stored DSMC histograms (NaN with < 4 usable bins).

    gamma_w, gamma_cw: -d log P/d log y; gamma_c: -d log(P_c/c^(d_t-1))/dc.
    """
    d_t = 2 if rec["dims"] == "HD" else 3
    out = {}
    for name, key, logx in (("hist_w", "gamma_w", True), ("hist_cw", "gamma_cw", True),
                            ("hist_c", "gamma_c", False)):
        x, pdf, _ = _bins(rec, name)
        lo, hi = SLOPE_WINDOWS[name]
        m = (x > lo) & (x < hi) & (pdf > 0)
        if m.sum() < 4:
            out[key] = float("nan")
            continue
        yv = np.log(pdf[m]) if logx else np.log(pdf[m] / x[m] ** (d_t - 1))
        out[key] = float(-np.polyfit(np.log(x[m]) if logx else x[m], yv, 1)[0])
    return out


# --------------------------------------------------------------------------- report
def table_rows(raw: dict) -> list[dict]:
    rows = []
    for key in sorted(raw, key=lambda k: (raw[k]["dims"], -raw[k]["alpha"], raw[k]["beta"])):
        rec = raw[key]
        dims, a, b = rec["dims"], rec["alpha"], rec["beta"]
        th = theory(dims, a, b)
        st = rec["steady"]
        row = {"dims": dims, "kappa": rec["kappa"], "alpha": a, "beta": b,
               "N": rec["run"]["N"], "replicas": rec["run"]["replicas"],
               "s_window": f"{rec['run']['s_from']:g}-{rec['run']['s_max']:g}",
               "theta_ma": th["theta_ma"], "theta_sonine": th["theta_sonine"],
               "theta_dsmc": st["theta"]["mean"], "theta_dsmc_sem": st["theta"]["sem"]}
        row["theta_ma_relerr"] = row["theta_ma"] / row["theta_dsmc"] - 1
        row["theta_sonine_relerr"] = row["theta_sonine"] / row["theta_dsmc"] - 1
        for c in ("a20", "a02", "a11", "a00_1"):
            row[f"{c}_sonine"] = th.get(f"{c}_sonine", float("nan"))
            row[f"{c}_dsmc"] = st[c]["mean"] if c in st else float("nan")
            row[f"{c}_dsmc_sem"] = st[c]["sem"] if c in st else float("nan")
        slopes = measured_slopes(rec)
        for g in ("gamma_c", "gamma_w", "gamma_cw"):
            row[f"{g}_ma"] = th[f"{g}_ma"]
            row[f"{g}_sonine"] = th[f"{g}_sonine"]
            row[f"{g}_dsmc_fit"] = slopes[g]
        row["gamma_w_gain"] = th["gamma_w_gain_ma"]          # MA rates, tail_model="loss_gain"
        row["gamma_w_gain_sonine"] = th["gamma_w_gain_sonine"]
        rows.append(row)
    return rows


def _fmt(x, digits=5):
    if isinstance(x, str):
        return x
    if isinstance(x, (int, np.integer)):
        return str(x)
    return "nan" if not math.isfinite(x) else f"{x:.{digits}g}"


def write_tables(rows, csv_path=CSV, tex_path=TEX):
    cols = list(rows[0])
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    csv_path.write_text(",".join(cols) + "\n" + "".join(
        ",".join(_fmt(r[c], 6) for c in cols) + "\n" for r in rows))

    def pm(r, c):
        m, e = r[f"{c}_dsmc"], r[f"{c}_dsmc_sem"]
        return "--" if not math.isfinite(m) else f"${m:.4f}\\pm{e:.4f}$"

    def num(x, d=4):
        return "--" if not math.isfinite(x) else f"{x:.{d}f}"

    lines = [r"% Generated by derivations/validate_hcs.py -- DO NOT EDIT.",
             r"\begin{tabular}{lrrrrrllll}", r"\hline",
             (r"dims & $\alpha$ & $\beta$ & $\theta^{\rm MA}$ & $\theta^{\rm SA}$ & "
             r"$\theta^{\rm DSMC}$ & $a_{20}$ SA / DSMC & $a_{02}$ SA / DSMC & "
             r"$a_{11}$ SA / DSMC & $a_{00}^{(1)}$ SA / DSMC \\"), r"\hline"]
    for r in rows:
        cells = [r["dims"], f"{r['alpha']:g}", f"{r['beta']:g}", num(r["theta_ma"]),
                 num(r["theta_sonine"]), pm(r, "theta")]
        for c in ("a20", "a02", "a11", "a00_1"):
            cells.append("--" if not math.isfinite(r[f"{c}_dsmc"]) else
                         f"{num(r[f'{c}_sonine'])} / {pm(r, c)}")
        lines.append(" & ".join(cells) + r" \\")
    lines += [r"\hline", r"\end{tabular}"]
    tex_path.write_text("\n".join(lines) + "\n")


def _curve(name, dims, approx, alpha, betas):
    if approx == "sonine":
        key = "theta" if name == "theta_hcs" else name[:-4]
        return np.array([sonine_state(dims, float(alpha), float(b))[key] for b in betas])
    return np.array([_try(name, dims, approx, alpha=alpha, beta=float(b), kappa=KAPPA[dims])
                     for b in betas])


def plot_validation(raw, path=FIG):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    betas = np.linspace(-0.95, 1.0, 27)   # one Sonine HCS solve per point: keep it coarse
    alphas = {0.9: "C0", 0.7: "C1", 0.5: "C2"}
    fig, axes = plt.subplots(2, 4, figsize=(15, 7), constrained_layout=True)
    for i, dims in enumerate(("HD", "HS")):
        for j, q in enumerate(("theta", "a20", "a02", "a11")):
            ax = axes[i, j]
            for a, col in alphas.items():
                pts = [r for r in raw.values() if r["dims"] == dims and r["alpha"] == a]
                bb = [r["beta"] for r in pts]
                scale = np.ones(len(pts))
                if q == "theta":   # theta / theta_MA: the 1-15% differences are visible
                    ax.axhline(1.0, color="k", lw=0.8, ls="--")
                    ma = _curve("theta_hcs", dims, "ma", a, betas)
                    son = _curve("theta_hcs", dims, "sonine", a, betas) / ma
                    scale = np.array([_try("theta_hcs", dims, "ma", alpha=a, beta=b,
                                           kappa=KAPPA[dims]) for b in bb])
                else:
                    son = _curve(f"{q}_hcs", dims, "sonine", a, betas)
                if np.isfinite(son).any():
                    ax.plot(betas, son, "-", color=col, lw=1.3, label=f"Sonine, alpha={a}")
                ax.errorbar(bb, np.array([r["steady"][q]["mean"] for r in pts]) / scale,
                            yerr=np.array([r["steady"][q]["sem"] for r in pts]) / scale,
                            fmt="o", color=col, ms=4, capsize=2, label=f"DSMC, alpha={a}")
            ax.set_xlabel("beta")
            ax.set_title(f"{dims} (kappa={KAPPA[dims]:g}): " +
                         ("theta_DSMC / theta_MA" if q == "theta" else q))
            if i == 0 and j == 0:
                ax.legend(fontsize=7)
    fig.suptitle("HCS: theory (MA dashed, Sonine solid where available) vs DSMC "
                 "(replica SEM error bars)")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


TAIL_POINTS = (("HD", 0.5, 0.0), ("HD", 0.9, 0.0), ("HD", 0.7, -0.5), ("HS", 0.5, 0.0))


def plot_tails(raw, path=FIG_TAILS):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8), constrained_layout=True)
    for n, (dims, a, b) in enumerate(TAIL_POINTS):
        key = point_key(dims, a, b)
        if key not in raw:
            continue
        rec, col = raw[key], f"C{n}"
        d_t = 2 if dims == "HD" else 3
        th = theory(dims, a, b)
        fit = measured_slopes(rec)
        label = f"{dims} ({a:g},{b:g})"
        for ax, name, g in ((axes[0], "hist_c", "gamma_c"), (axes[1], "hist_w", "gamma_w"),
                            (axes[2], "hist_cw", "gamma_cw")):
            x, pdf, _ = _bins(rec, name)
            m = pdf > 0
            yv = pdf / x ** (d_t - 1) if name == "hist_c" else pdf
            gain = f", gain {th['gamma_w_gain_ma']:.2f}" if g == "gamma_w" else ""
            ax.plot(x[m], yv[m], ".", color=col, ms=4,
                    label=f"{label}: fit {fit[g]:.2f}, theory {th[g + '_ma']:.2f}{gain}")
            lo, hi = SLOPE_WINDOWS[name]
            sel = m & (x > lo) & (x < hi)
            if sel.sum():
                x0, y0 = x[sel][0], yv[sel][0]
                xs = np.linspace(x0, min(x[m].max(), hi * 1.5), 20) if name == "hist_c" else \
                    np.geomspace(x0, min(x[m].max(), hi * 1.5), 20)
                ys = y0 * (np.exp(-th[g + "_ma"] * (xs - x0)) if name == "hist_c"
                           else (xs / x0) ** (-th[g + "_ma"]))
                ax.plot(xs, ys, "-", color=col, lw=1)
                if g == "gamma_w":   # gain-corrected slope (tail_model="loss_gain"), dashed
                    ax.plot(xs, y0 * (xs / x0) ** (-th["gamma_w_gain_ma"]), "--", color=col, lw=1)
    axes[0].set(yscale="log", xlabel="c", ylabel="P_c(c) / c^(d_t-1)",
                title="translational: exp(-gamma_c c) (lines: MA theory)")
    axes[1].set(xscale="log", yscale="log", xlabel="w", ylabel="P_w(w)", xlim=(0.3, 9),
                title="rotational: w^-gamma_w (dashed: gain-corrected)")
    from matplotlib.ticker import NullFormatter
    axes[1].xaxis.set_minor_formatter(NullFormatter())
    axes[2].set(xscale="log", yscale="log", xlabel="x = c^2 w^2", ylabel="P_cw(x)",
                xlim=(0.05, 250), title="joint: x^-gamma_cw")
    for ax in axes:
        ax.legend(fontsize=7)
    fig.suptitle("HCS marginal tails: log-binned DSMC histograms (steady window) and predicted "
                 "slopes (loss-term dominance, MA HCS rates)")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(raw: dict, quick: bool = False) -> list[dict]:
    rows = table_rows(raw)
    if quick:
        tmp = Path(tempfile.mkdtemp())
        write_tables(rows, tmp / "v.csv", tmp / "v.tex")
        plot_validation(raw, tmp / "v.png")
        plot_tails(raw, tmp / "t.png")
        print(f"quick report in {tmp}")
    else:
        write_tables(rows)
        plot_validation(raw)
        plot_tails(raw)
        print(f"wrote {CSV.relative_to(ROOT)}, {TEX.relative_to(ROOT)}, "
              f"{FIG.relative_to(ROOT)}, {FIG_TAILS.relative_to(ROOT)}")
    sonine = any(math.isfinite(r["theta_sonine"]) for r in rows)
    for r in rows:
        print(f"{r['dims']} ({r['alpha']:g},{r['beta']:+g}): theta DSMC {r['theta_dsmc']:.4f}"
              f"+-{r['theta_dsmc_sem']:.4f}  MA {r['theta_ma']:.4f} ({100 * r['theta_ma_relerr']:+.1f}%)"
              + (f"  SA {r['theta_sonine']:.4f} ({100 * r['theta_sonine_relerr']:+.1f}%)"
                 if sonine else "")
              + f"  gamma_w MA {r['gamma_w_ma']:.2f} fit {r['gamma_w_dsmc_fit']:.2f}")
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--run", action="store_true", help="run the DSMC points (else: report)")
    parser.add_argument("--quick", action="store_true", help="tiny smoke run (temporary output)")
    parser.add_argument("--workers", type=int, default=1, help="processes per point (replicas)")
    args = parser.parse_args(argv)
    run = dict(QUICK if args.quick else FULL, workers=args.workers)
    raw_path = RAW
    if args.quick:
        raw_path = Path(tempfile.mkdtemp()) / "raw.json"
    if args.run:
        raw = run_all(run, raw_path=raw_path)
    else:
        raw = json.loads(raw_path.read_text())
    if "report" in globals():
        globals()["report"](raw, quick=args.quick)
    return 0


if __name__ == "__main__":
    sys.exit(main())
