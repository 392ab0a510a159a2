"""``kinetics-sym accuracy``: what accuracy costs in time.

* ``kinetics-sym accuracy --dims HD --alpha A --beta B --kappa K [--dsmc-sizes 1000,10000]
  [--json]``: MA, Sonine and short DSMC runs at one HCS point
  (:func:`kinetics_sym.accuracy.accuracy_table`);
* ``kinetics-sym accuracy --study [--quick] [--out DIR] [--workers N | --scheduler ADDR]``: the
  whole study (:func:`kinetics_sym.accuracy.study.run_study`), writing
  ``tables/accuracy_cost.csv`` and ``docs/figures/accuracy_cost.png`` (``--quick``: into DIR);
  ``--family splitting,flux`` runs some families and merges their rows into the table.
"""
from __future__ import annotations

import json
import math

from kinetics_sym.cli._common import parse_float

__all__ = ["format_table", "register", "run"]


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "accuracy", help="error vs wall time of MA, Sonine and DSMC at one HCS point",
        description="Compare theta_hcs and a20 of MA, Sonine and short DSMC runs with the "
                    "stored long DSMC reference (tables/hcs_dsmc_validation.csv), with the "
                    "wall time of each.")
    p.add_argument("--dims", help="HD (disks) or HS (spheres) (one point; not with --study)")
    p.add_argument("--alpha", metavar="A")
    p.add_argument("--beta", metavar="B")
    p.add_argument("--kappa", metavar="K")
    s = p.add_argument_group("the study (docs/accuracy.md)")
    s.add_argument("--study", action="store_true",
                   help="every route to every homogeneous quantity at the fixed points")
    s.add_argument("--quick", action="store_true",
                   help="with --study: one point a family, disks, N <= 1e4 (the CI check)")
    s.add_argument("--out", help="working directory, reused to resume (default: "
                                 "runs/accuracy or runs/accuracy_quick)")
    s.add_argument("--table", help="CSV to write (default: tables/accuracy_cost.csv; "
                                   "with --quick: OUT/accuracy_cost.csv)")
    s.add_argument("--figure", help="PNG to write (default: docs/figures/accuracy_cost.png; "
                                    "with --quick: OUT/accuracy_cost.png)")
    s.add_argument("--routes", help="comma-separated route groups (default: all): "
                                    "evaluator,ode,derivation,dsmc")
    s.add_argument("--family", help="comma-separated families (default: all): "
                                    "hcs,splitting,drag,flux; a part of them is merged into "
                                    "the existing table (other rows kept byte for byte)")
    s.add_argument("--workers", help="local processes of the DSMC sweeps (default: one a core)")
    s.add_argument("--scheduler", help="'local' (a Dask LocalCluster) or a dask scheduler "
                                       "address (tcp://host:8786)")
    s.add_argument("--derivation-timeout", metavar="SECONDS",
                   help="stop a derivation subprocess after this long (default: 1200)")
    s.add_argument("--quiet", action="store_true", help="no progress output")
    import inspect

    from kinetics_sym.accuracy import accuracy_table

    defaults = {k: v.default for k, v in inspect.signature(accuracy_table).parameters.items()}
    p.add_argument("--dsmc-sizes", default=",".join(map(str, defaults["dsmc_sizes"])),
                   help="comma-separated particle numbers of the DSMC runs "
                        "(default: %(default)s)")
    p.add_argument("--seed", default=str(defaults["seed"]), help="DSMC seed (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="print JSON records")
    p.set_defaults(func=run)


def _sizes(text: str) -> list[int]:
    out = []
    for part in (t.strip() for t in text.split(",")):
        if not part:
            continue
        try:
            out.append(int(float(part)) if float(part).is_integer() else int(part))
        except ValueError:
            raise ValueError(f"--dsmc-sizes entry {part!r} is not an integer; allowed: "
                             "comma-separated integers >= 2, e.g. 1000,10000") from None
    return out


def _fmt(x, spec: str) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return format(x, spec)


def format_table(df) -> str:
    """Plain-text side-by-side table (value ± SEM, |error|, relative error, wall time)."""
    ref = df.attrs.get("reference", {})
    head = (f"{df.attrs.get('dims')} alpha={df.attrs.get('alpha'):g} "
            f"beta={df.attrs.get('beta'):g} kappa={df.attrs.get('kappa'):g}; reference "
            f"theta={ref.get('theta_dsmc', math.nan):.6g}±{ref.get('theta_dsmc_sem', math.nan):.2g}"
            f" a20={ref.get('a20_dsmc', math.nan):.4g}±{ref.get('a20_dsmc_sem', math.nan):.2g}"
            f" ({ref.get('source', '?')}, N={ref.get('N', '?')} x {ref.get('replicas', '?')})")
    cols = ["method", "theta", "|dtheta|", "rel", "a20", "|da20|", "wall time [s]"]
    lines = []
    for r in df.to_dict("records"):
        th = _fmt(r["theta_hcs"], ".5f")
        if not math.isnan(r["theta_sem"]):
            th += f"±{r['theta_sem']:.1g}"
        a = _fmt(r["a20"], ".4f")
        if not math.isnan(r["a20_sem"]):
            a += f"±{r['a20_sem']:.1g}"
        lines.append([r["method"], th, _fmt(r["theta_abs_err"], ".2e"),
                      _fmt(r["theta_rel_err"], ".2%"), a, _fmt(r["a20_abs_err"], ".2e"),
                      f"{r['wall_time_s']:.3g}"])
    widths = [max(len(c), *(len(l[i]) for l in lines)) for i, c in enumerate(cols)]
    out = [head, "  ".join(c.ljust(w) for c, w in zip(cols, widths))]
    out += ["  ".join(v.ljust(w) for v, w in zip(l, widths)).rstrip() for l in lines]
    out += [f"note: {r['method']}: {r['note']}" for r in df.to_dict("records")
            if isinstance(r["theta_hcs"], float) and math.isnan(r["theta_hcs"])]
    return "\n".join(out)


def _clean(v):
    if isinstance(v, float) and math.isnan(v):
        return None
    if hasattr(v, "item"):
        return _clean(v.item())
    if v is not None and not isinstance(v, (str, int, float, bool)):
        return None if str(v) == "<NA>" else str(v)
    return v


def _single_args(args) -> None:
    """--study and the one-point options exclude each other; the one-point mode needs all four."""
    point = [n for n in ("dims", "alpha", "beta", "kappa") if getattr(args, n) is not None]
    study_only = [f"--{n.replace('_', '-')}" for n in ("out", "table", "figure", "routes",
                                                       "family", "workers", "scheduler",
                                                       "derivation_timeout")
                  if getattr(args, n) is not None] + (["--quick"] if args.quick else [])
    if args.study:
        if point:
            raise ValueError(f"--study runs the fixed points of docs/accuracy.md; "
                             f"--{point[0]} is not allowed with it")
        return
    if study_only:
        raise ValueError(f"{study_only[0]} is allowed only with --study")
    missing = [f"--{n}" for n in ("dims", "alpha", "beta", "kappa") if getattr(args, n) is None]
    if missing:
        raise ValueError(f"{', '.join(missing)} required (one point), or --study")


def run_study_cli(args) -> int:
    from kinetics_sym.accuracy.reference import ROOT
    from kinetics_sym.accuracy.study import COLUMNS, run_study

    workers = None
    if args.workers is not None:
        try:
            workers = int(args.workers)
        except ValueError:
            raise ValueError(f"workers={args.workers!r} is not an integer; allowed: "
                             "integers >= 1") from None
    routes = None if args.routes is None else [r.strip() for r in args.routes.split(",")]
    families = None if args.family is None else [f.strip() for f in args.family.split(",")]
    timeout = 1200.0
    if args.derivation_timeout is not None:
        timeout = parse_float("derivation_timeout", args.derivation_timeout)
        if not timeout > 0:
            raise ValueError(f"derivation_timeout={timeout!r} is out of range; allowed: > 0")
    out = args.out or str(ROOT / "runs" / ("accuracy_quick" if args.quick else "accuracy"))
    table = args.table or (f"{out}/accuracy_cost.csv" if args.quick
                           else str(ROOT / "tables" / "accuracy_cost.csv"))
    figure = args.figure or (f"{out}/accuracy_cost.png" if args.quick
                             else str(ROOT / "docs" / "figures" / "accuracy_cost.png"))
    df = run_study(out, quick=args.quick, table=table, figure=figure, routes=routes,
                   workers=workers, scheduler=args.scheduler, quiet=args.quiet or None,
                   derivation_timeout=timeout, families=families)
    if not args.quiet:
        from kinetics_sym.accuracy.pareto import route_summary

        for q in dict.fromkeys(df["quantity"]):
            summ = route_summary(df, q)
            if len(summ):
                front = ", ".join(f"{r.route} ({r.wall_time_s:.2g} s, {r.error:.2g})"
                                  for r in summ[summ["pareto"]].itertuples())
                print(f"{q}: Pareto front: {front}")
        for n in df.attrs.get("notes", []):
            print(f"note: {n}")
    what = (f"merged {len(df)} rows of {', '.join(families)} into" if families else "wrote")
    print(f"{what} {table} ({len(df)} rows, columns: {', '.join(COLUMNS[:4])}, ...) and {figure}")
    return 0


def run(args) -> int:
    from kinetics_sym.accuracy import accuracy_table

    _single_args(args)
    if args.study:
        return run_study_cli(args)
    params = {n: parse_float(n, getattr(args, n)) for n in ("alpha", "beta", "kappa")}
    try:
        seed = int(args.seed)
    except ValueError:
        raise ValueError(f"seed={args.seed!r} is not an integer") from None
    df = accuracy_table(args.dims, dsmc_sizes=_sizes(args.dsmc_sizes), seed=seed, **params)
    if args.json:
        rows = [{k: _clean(v) for k, v in r.items()} for r in df.to_dict("records")]
        meta = {k: (_clean(v) if not isinstance(v, dict) else {kk: _clean(vv) for kk, vv in v.items()})
                for k, v in df.attrs.items()}
        print(json.dumps({"params": meta, "rows": rows}))
    else:
        print(format_table(df))
    return 0
