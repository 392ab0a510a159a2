"""``kinetics-sym sweep FILE --out DIR``: run a parameter sweep (local processes or Dask).

Exit status: 0 when every point succeeded, 1 when some points failed (each is recorded in
``DIR/results.csv`` and its ``point.json``), 2 for a bad sweep file or option.
"""
from __future__ import annotations

__all__ = ["register", "run_sweep_command"]


def register(subparsers) -> None:
    """Add the ``sweep`` subcommand."""
    p = subparsers.add_parser(
        "sweep", help="run a parameter sweep (TOML sweep file)",
        description="Run every point of a sweep file and write DIR/results.csv, one directory "
        "per point and the standard figures. A rerun skips finished points.")
    p.add_argument("file", help="sweep file (.toml), e.g. docs/sweeps/quick.toml")
    p.add_argument("--out", help="output directory (default: sweep.out of the file)")
    p.add_argument("--workers", help="local processes, or LocalCluster workers (default: one "
                   "per core)")
    p.add_argument("--scheduler", help="'local' (a dask LocalCluster) or the address of a dask "
                   "scheduler (tcp://host:8786); needs pip install -e \".[dask]\"")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--no-figures", action="store_true", help="do not draw the figures")
    p.set_defaults(func=run_sweep_command)


def run_sweep_command(args) -> int:
    from kinetics_sym.sweep import load_sweep, run_sweep

    workers = None
    if args.workers is not None:
        try:
            workers = int(args.workers)
        except ValueError:
            workers = 0
        if workers < 1:
            raise ValueError(f"--workers={args.workers!r} is out of range; allowed range: "
                             "integers >= 1")
    sweep = load_sweep(args.file)
    out = args.out or sweep.out
    if not out:
        raise ValueError("--out is required (the sweep file sets no sweep.out)")
    res = run_sweep(sweep, out, workers=workers, scheduler=args.scheduler, quiet=args.quiet,
                    figures=not args.no_figures)
    n = len(res["table"])
    print(f"sweep {sweep.name}: {n} points ({res['ran']} run, {res['skipped']} already done, "
          f"{res['failed']} failed) -> {res['out'] / 'results.csv'}")
    if res["failed"]:
        bad = res["table"][res["table"]["status"] != "ok"]
        for _, row in bad.iterrows():
            print(f"  failed: {row['point']}: {row['error']}")
        return 1
    return 0
